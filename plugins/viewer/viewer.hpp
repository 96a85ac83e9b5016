#pragma once
// A live window on a run (wbc_host --viewer): the simulator's state drawn as wbc_render draws a
// log (MuJoCo's renderer, the same overlays), in a GLFW window on its own thread. update() only
// copies the state (no allocation, no GL) — and, on the user's keys, paces the run: real time,
// a quarter of it, as fast as it goes, paused, a tick at a time.
//   space: pause / resume   . : one tick (paused)   s: x0.25   r: real time   f: fast   Esc: close

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "wbc/component.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class Viewer : public Component {
 public:
  Viewer();
  ~Viewer() override;
  void declare(Interface& io) override;
  void configure() override;  // opens the window: a one-line ParamError without a display
  void start() override;      // takes the plan's footsteps, when connected
  void update(const Tick& tick) override;  // and again whenever they change
  void stop() override;
  void summarize(Summary& s) const override;

 private:
  void render_loop();
  void set_held(const Tick& tick, bool on);  // Tick::hold, counting the pauses
  void take_footsteps();
  long footsteps_seen_ = -1;  // the plan's revision the window has
  long long footstep_updates_ = 0;
  Input<RobotState> state_;
  Input<FootstepPlan> footsteps_;
  Input<CentroidalReference> com_ref_;
  Input<Support> support_;
  std::string robot_file_, scene_file_;
  std::map<std::string, std::string> scene_overrides_;
  int width_ = 960, height_ = 720;
  double pace_ = 1.0, fps_ = 30;

  std::thread thread_;
  std::chrono::steady_clock::time_point wall0_{};
  double sim0_ = -1, last_pace_ = -1;
  bool holding_ = false;  // the run is held (paused by the user)
  long long holds_ = 0;

 public:
  struct Shared;  // the latest state and the keys' effects, between the loop and the window

 private:
  std::unique_ptr<Shared> shared_;
};

}  // namespace wbc::plugins
