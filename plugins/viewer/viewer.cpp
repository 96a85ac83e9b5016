#include "viewer.hpp"

#include <GLFW/glfw3.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>

#include "log_replay.hpp"
#include "log_view.hpp"
#include "wbc/error.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/summary.hpp"

namespace wbc::plugins {

using Clock = std::chrono::steady_clock;

struct Viewer::Shared {
  std::mutex m;
  std::condition_variable cv;
  RobotState latest;           // the newest state, copied by update()
  CentroidalReference plan;    // and the plan's CoM / ZMP and support, when connected
  Support support;
  bool opened = false, failed = false;
  std::string error;           // why the window did not open
  bool paused = false, step = false, closed = false, quit = false;
  double pace = 1.0;           // simulated per wall second; 0: as fast as it goes
  std::vector<render::LogReplay::Footstep> footsteps;  // the plan's, for the window to take
  bool new_footsteps = false;
  std::atomic<long> frames{0};
  render::LogReplay live;      // a one-row log: what the window draws
};

namespace {

thread_local std::string t_glfw_error;
void on_glfw_error(int, const char* text) { t_glfw_error = text ? text : "unknown GLFW error"; }

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto* s = static_cast<Viewer::Shared*>(glfwGetWindowUserPointer(w));
  std::lock_guard<std::mutex> lock(s->m);
  switch (key) {
    case GLFW_KEY_SPACE: s->paused = !s->paused; break;
    case GLFW_KEY_PERIOD:
    case GLFW_KEY_RIGHT: s->step = true; break;
    case GLFW_KEY_S: s->pace = 0.25; break;
    case GLFW_KEY_R: s->pace = 1.0; break;
    case GLFW_KEY_F: s->pace = 0.0; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    default: return;
  }
  s->cv.notify_all();
}

}  // namespace

Viewer::Viewer() = default;
Viewer::~Viewer() { stop(); }

void Viewer::declare(Interface& io) {
  io.doc("A live window on the run (wbc_host --viewer): pause, single-step, slow motion");
  io.input("state", state_).doc("the simulator's state");
  io.input("footstep_plan", footsteps_).optional().doc("the plan's footsteps: footprints (wbc_host --viewer wires the planner's)");
  io.input("com_ref", com_ref_).optional().doc("the planned CoM and ZMP (the planner's)");
  io.input("support", support_).optional().doc("the plan's support phase (the planner's)");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml").doc("robot MJCF (the simulator's)");
  io.param("scene", scene_file_, "configs/scenes/flat.xml").doc("scene file (the simulator's)");
  io.param_family("scene.", scene_overrides_).doc("the simulator's scene overrides");
  io.param("width", width_, 960).range(64, 4096).doc("window width, pixels");
  io.param("height", height_, 720).range(64, 4096).doc("window height, pixels");
  io.param("pace", pace_, 1.0).range(0, 100).doc("simulated seconds per wall second at start; 0: unpaced");
  io.param("fps", fps_, 30.0).range(1, 240).doc("window frames per second");
}

void Viewer::configure() {
  stop();
  shared_ = std::make_unique<Shared>();
  shared_->pace = pace_;
  render::LogReplay& live = shared_->live;
  live.graph = "live";
  live.robot = load_robot_parameter(robot_file_);
  live.scene = load_scene_parameter(scene_file_, scene_overrides_);
  live.time = {0.0};
  live.qpos = {live.robot.q_stand};
  live.ground = {{}};
  live.contact = {{false, false}};
  live.plan = {{}};
  live.support = {{true, true}};
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
    throw RunError("--viewer: no display (DISPLAY is not set): over ssh use -X, headless xvfb-run, or wbc_render a --log");
  thread_ = std::thread([this] { render_loop(); });
  std::unique_lock<std::mutex> lock(shared_->m);
  shared_->cv.wait(lock, [&] { return shared_->opened || shared_->failed; });
  if (shared_->failed) {
    lock.unlock();
    thread_.join();
    throw RunError("--viewer: " + shared_->error);
  }
}

void Viewer::render_loop() {
  Shared& s = *shared_;
  auto fail = [&](const std::string& why) {
    std::lock_guard<std::mutex> lock(s.m);
    s.failed = true;
    s.error = why;
    s.cv.notify_all();
  };
  // The window must not take the loop's core: this thread runs at the lowest priority, and Mesa's
  // software rasteriser (llvmpipe) draws on it alone instead of spawning a thread per core.
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 19);
  ::setenv("LP_NUM_THREADS", "1", 0);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) return fail("cannot open the display '" + std::string(std::getenv("DISPLAY")) + "' (" + t_glfw_error + ")");
  GLFWwindow* window = glfwCreateWindow(width_, height_, "wbc_host --viewer", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return fail("cannot open a window (" + t_glfw_error + ")");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  glfwSetWindowUserPointer(window, &s);
  glfwSetKeyCallback(window, on_key);
  {
    render::RenderOptions o;
    o.width = width_;
    o.height = height_;
    std::unique_ptr<render::LogView> view;
    try {
      view = std::make_unique<render::LogView>(s.live, o);
    } catch (const std::exception& e) {
      glfwDestroyWindow(window);
      glfwTerminate();
      return fail(e.what());
    }
    {
      std::lock_guard<std::mutex> lock(s.m);
      s.opened = true;
      s.cv.notify_all();
    }
    const auto frame = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps_));
    auto next = Clock::now();
    for (;;) {
      glfwPollEvents();
      RobotState st;
      {
        std::lock_guard<std::mutex> lock(s.m);
        if (glfwWindowShouldClose(window)) s.closed = true;
        if (s.closed || s.quit) {
          s.cv.notify_all();
          break;
        }
        st = s.latest;
        s.live.plan[0] = {s.plan.com[0], s.plan.com[1], s.plan.zmp[0], s.plan.zmp[1]};
        s.live.support[0] = s.support.in_support;
        if (s.new_footsteps) {
          s.live.footsteps = s.footsteps;
          s.new_footsteps = false;
        }
        s.live.backend = s.paused ? "paused" : s.pace == 0 ? "fast" : s.pace == 1 ? "real time" : "x0.25";
      }
      state_to_configuration(s.live.robot, st, s.live.qpos[0], nullptr);
      for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 3; ++i) {
          s.live.ground[0][6 * k + i] = st.ground_wrench[k].force[i];
          s.live.ground[0][6 * k + 3 + i] = st.ground_wrench[k].torque[i];
        }
      s.live.contact[0] = st.foot_contact;
      s.live.time[0] = st.time;
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      view->draw_window(st.time, w, h);
      glfwSwapBuffers(window);
      s.frames.fetch_add(1, std::memory_order_relaxed);
      next += frame;
      const auto now = Clock::now();
      if (next < now) next = now;
      std::this_thread::sleep_until(next);
    }
  }
  glfwDestroyWindow(window);
  glfwTerminate();
}

void Viewer::start() {
  std::lock_guard<std::mutex> lock(shared_->m);
  shared_->live.has_plan = com_ref_.connected();
  shared_->live.has_support = support_.connected();
  if (!footsteps_.connected()) return;
  shared_->footsteps.reserve(footsteps_->steps.capacity());
  footsteps_seen_ = -1;
  footstep_updates_ = 0;
  take_footsteps();
}

// With the lock held: the plan's footsteps for the window, when they changed.
void Viewer::take_footsteps() {
  if (footsteps_->revision == footsteps_seen_) return;
  footsteps_seen_ = footsteps_->revision;
  shared_->footsteps.clear();
  for (const auto& f : footsteps_->steps) shared_->footsteps.push_back({f.foot, f.pos[0], f.pos[1], f.pos[2], f.yaw});
  shared_->new_footsteps = true;
  ++footstep_updates_;
}

void Viewer::update(const Tick& tick) {
  Shared& s = *shared_;
  std::unique_lock<std::mutex> lock(s.m);
  s.latest = *state_;  // fixed-size copies
  if (com_ref_.connected()) s.plan = *com_ref_;
  if (support_.connected()) s.support = *support_;
  if (footsteps_.connected()) take_footsteps();  // an online plan's footsteps as they are made
  if (s.closed) {
    lock.unlock();
    if (holding_) set_held(tick, false);
    tick.request_stop("viewer closed");
    return;
  }
  // Paused: the run is held (a distributed simulator tells its controller, which then waits
  // without a timeout); wait for a key (a single step lets this tick through, still held), the
  // window's close or a signal.
  if (s.paused && !s.step && !holding_) {
    lock.unlock();
    set_held(tick, true);
    lock.lock();
  }
  const bool waited = s.paused;
  while (s.paused && !s.step && !s.closed && !s.quit && !interrupted())
    s.cv.wait_for(lock, std::chrono::milliseconds(20));
  s.step = false;
  const double pace = s.pace;
  const bool resumed = holding_ && !s.paused;
  lock.unlock();
  if (resumed) set_held(tick, false);
  // Re-anchor the pacing at each change and after a pause (else the run would race to catch up
  // the paused time).
  if (pace != last_pace_ || sim0_ < 0 || waited) {
    last_pace_ = pace;
    sim0_ = tick.time;
    wall0_ = Clock::now();
    return;
  }
  if (pace <= 0) return;
  const auto target = wall0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((tick.time - sim0_) / pace));
  while (!interrupted()) {
    const auto now = Clock::now();
    if (now >= target) break;
    std::this_thread::sleep_for(std::min<Clock::duration>(target - now, std::chrono::milliseconds(20)));
  }
}

void Viewer::set_held(const Tick& tick, bool on) {
  holding_ = on;
  holds_ += on;
  tick.hold(on);
}

void Viewer::stop() {
  if (!shared_) return;
  {
    std::lock_guard<std::mutex> lock(shared_->m);
    shared_->quit = true;
    shared_->cv.notify_all();
  }
  if (thread_.joinable()) thread_.join();
}

void Viewer::summarize(Summary& s) const {
  s.set("viewer_frames", shared_ ? static_cast<long long>(shared_->frames.load()) : 0LL);
  s.set("viewer_pauses", holds_);
  if (footsteps_.connected()) s.set("viewer_footstep_updates", footstep_updates_);
}

}  // namespace wbc::plugins
