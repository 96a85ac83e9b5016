// The Fast DDS link: converters, and the simulator and controller as two real wbc_host processes
// (lockstep, bit-identical to in-process, faults). Each test has its own DDS domain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <optional>
#include <thread>
#include <tuple>

#include "dds_link.hpp"
#include "message_convert.hpp"
#include "support/process.hpp"
#include "support/standing_state.hpp"
#include "support/test_util.hpp"
#include "support/walk_log.hpp"
#include "wbc/model/robot_description.hpp"

using namespace wbc;
using namespace wbc::dds;
using namespace wbc::test;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;

RobotState sample_state(int nj) {
  RobotState s;
  s.step = 4321;
  s.time = 4.321;
  s.base_pos = {0.1, -0.2, 0.83};
  s.base_quat = {0.99, 0.01, -0.02, 0.1};
  s.base_linvel = {0.5, 0.01, -0.02};
  s.base_angvel = {0.03, -0.04, 0.05};
  s.nj = nj;
  for (int j = 0; j < nj; ++j) {
    s.q[j] = 0.01 * j - 0.1;
    s.qd[j] = -0.3 + 0.02 * j;
    s.tau[j] = 10.0 - j;
  }
  s.foot_wrench[0].force = {1, 2, 300};
  s.foot_wrench[1].torque = {-4, 5, -6};
  s.foot_contact = {true, false};
  return s;
}

bool same(const RobotState& a, const RobotState& b) {
  bool eq = a.step == b.step && a.time == b.time && a.base_pos == b.base_pos && a.base_quat == b.base_quat &&
            a.base_linvel == b.base_linvel && a.base_angvel == b.base_angvel && a.nj == b.nj &&
            a.foot_contact == b.foot_contact;
  for (int j = 0; j < a.nj; ++j) eq = eq && a.q[j] == b.q[j] && a.qd[j] == b.qd[j] && a.tau[j] == b.tau[j];
  for (int k = 0; k < 2; ++k)
    eq = eq && a.foot_wrench[k].force == b.foot_wrench[k].force && a.foot_wrench[k].torque == b.foot_wrench[k].torque;
  return eq;
}

}  // namespace

TEST(DdsConvert, RobotStateBothWays) {
  const RobotState s = sample_state(22);
  msg::RobotState m;
  to_message(s, m);
  EXPECT_EQ(m.step(), 4321u);
  EXPECT_EQ(m.q().size(), 22u);
  EXPECT_EQ(m.base_pose().orientation().z(), 0.1);
  EXPECT_EQ(m.foot_wrench()[0].force().v()[2], 300.0);
  RobotState back;
  ASSERT_EQ(from_message(m, 22, back), SampleCheck::Ok);
  EXPECT_TRUE(same(s, back));
  // Any joint count up to kMaxJoints when none is expected yet.
  RobotState any;
  EXPECT_EQ(from_message(m, -1, any), SampleCheck::Ok);
  EXPECT_EQ(any.nj, 22);
}

TEST(DdsConvert, JointCommandBothWays) {
  JointCommand c;
  c.step = 77;
  c.nj = 22;
  for (int j = 0; j < 22; ++j) c.tau[j] = 0.5 * j - 3;
  msg::JointCommand m;
  to_message(c, m);
  EXPECT_EQ(m.tau().size(), 22u);
  JointCommand back;
  ASSERT_EQ(from_message(m, 22, back), SampleCheck::Ok);
  EXPECT_EQ(back.step, 77u);
  EXPECT_EQ(back.nj, 22);
  for (int j = 0; j < 22; ++j) EXPECT_EQ(back.tau[j], c.tau[j]);
}

TEST(DdsConvert, MalformedSamplesAreRejectedAndLeaveTheTargetAlone) {
  msg::RobotState m;
  to_message(sample_state(22), m);
  const RobotState untouched = sample_state(5);
  auto check = [&](msg::RobotState bad, SampleCheck expected, const char* what) {
    RobotState out = untouched;
    EXPECT_EQ(from_message(bad, 22, out), expected) << what;
    EXPECT_TRUE(same(out, untouched)) << what;
  };
  msg::RobotState bad = m;
  bad.q().pop_back();
  check(bad, SampleCheck::WrongJointCount, "short q");
  bad = m;
  bad.qd().push_back(0);
  check(bad, SampleCheck::WrongJointCount, "long qd");
  bad = m;
  bad.q().resize(40);
  bad.qd().resize(40);
  bad.tau().resize(40);
  RobotState out;
  EXPECT_EQ(from_message(bad, -1, out), SampleCheck::WrongJointCount) << "more than kMaxJoints";
  for (int field = 0; field < 6; ++field) {
    bad = m;
    const double nan = std::nan("");
    if (field == 0) bad.time(nan);
    if (field == 1) bad.base_pose().orientation().x(nan);
    if (field == 2) bad.base_twist().angular().v()[1] = INFINITY;
    if (field == 3) bad.q()[7] = nan;
    if (field == 4) bad.tau()[21] = -INFINITY;
    if (field == 5) bad.foot_wrench()[1].torque().v()[0] = nan;
    check(bad, SampleCheck::NotFinite, "non-finite field");
  }
  msg::JointCommand c;
  c.tau(std::vector<double>(22, 1.0));
  JointCommand cout;
  c.tau()[3] = std::nan("");
  EXPECT_EQ(from_message(c, 22, cout), SampleCheck::NotFinite);
  c.tau(std::vector<double>(21, 1.0));
  EXPECT_EQ(from_message(c, 22, cout), SampleCheck::WrongJointCount);
  EXPECT_EQ(cout.nj, 0);
}

TEST(DdsSettings, ValidatedOnce) {
  DdsSettings s;
  EXPECT_EQ(s.check(), "");
  s.domain = 233;
  EXPECT_THAT(s.check(), HasSubstr("domain 233 is out of range"));
  s.domain = 0;
  s.history = 0;
  EXPECT_THAT(s.check(), HasSubstr("history 0"));
  Transport t;
  EXPECT_TRUE(parse_transport("udp", t));
  EXPECT_EQ(t, Transport::Udp);
  EXPECT_FALSE(parse_transport("tcp", t));
}

TEST(DdsSettings, BadParametersAreOneLineErrors) {
  // graph, --set, what the error must say
  const std::vector<std::array<std::string, 3>> cases = {
      {"dist_sim.xml", "dds.transport=tcp", "dds.transport"},
      {"dist_controller.xml", "dds.domain=400", "dds.domain"},
      {"dist_controller.xml", "dds.cpu=1000", "parameter 'dds.cpu': CPU 1000 is not one this process may run on ("},
      {"dist_sim.xml", "dds.io_cpu=1000", "dds.io_cpu"},
      {"dist_sim.xml", "dds.resend_ms=50", "parameter 'dds.resend_ms': must be shorter than dds.timeout_ms (50 ms)"},
      {"dist_sim.xml", "dds.wait=poll", "dds.wait"},
  };
  for (const auto& [graph, set, says] : cases) {
    RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/" + graph + " --quiet --set " + set);
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_THAT(r.err, HasSubstr(says)) << set;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// ---------------------------------------------------------------- two real processes

namespace {

struct Pair {
  std::filesystem::path dir;
  std::unique_ptr<Process> sim, ctrl;
  std::string sim_summary() const { return read_file(dir / "sim.json"); }
  std::string ctrl_summary() const { return read_file(dir / "ctrl.json"); }
  std::string sim_log() const { return read_file(dir / "sim.txt"); }
  std::string ctrl_log() const { return read_file(dir / "ctrl.txt"); }
  // The simulator's logged trajectory (when started with --log DIR/log).
  std::string trajectory() const { return read_file(dir / "log" / "sim.state.csv"); }
  // Both processes ran to their end and exited 0.
  ::testing::AssertionResult ended_cleanly() {
    if (int c = sim->wait(120s); c != 0) return ::testing::AssertionFailure() << "simulator exit " << c << "\n" << sim_log();
    if (int c = ctrl->wait(10s); c != 0) return ::testing::AssertionFailure() << "controller exit " << c << "\n" << ctrl_log();
    return ::testing::AssertionSuccess();
  }
};

// The in-process reference run of walk_impedance.xml, logged.
GraphRun in_process(const std::string& name, const std::string& args) {
  return run_graph(kRoot, kHost, "configs/graphs/walk_impedance.xml", name, args, true);
}
std::string trajectory(const GraphRun& in) { return read_file(in.log / "sim.state.csv"); }

// --quiet unless the args ask for --progress (the host's progress lines tell a test where the run is).
std::string host_cmd(const std::string& graph, std::string args) {
  const auto at = args.find("--progress");
  if (at != std::string::npos) args.erase(at, 10);
  else args += " --quiet";
  return kHost + " configs/graphs/" + graph + " " + args;
}

// Kills `victim` and returns the seconds until `survivor_log` says `text` (NAN if never in 10 s).
double notice_after_kill(Process& victim, const std::filesystem::path& survivor_log, const std::string& text);

// Waits until the file holds `text`; false after `timeout`.
bool wait_for_text(const std::filesystem::path& file, const std::string& text, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (read_file(file).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

std::unique_ptr<Process> start_sim(const std::filesystem::path& dir, int domain, const std::string& args) {
  return std::make_unique<Process>(host_cmd("dist_sim.xml", "--set dds.domain=" + std::to_string(domain) +
                                                                " --summary " + (dir / "sim.json").string() + " " + args),
                                   dir / "sim.txt", kRoot);
}

std::unique_ptr<Process> start_ctrl(const std::filesystem::path& dir, int domain, const std::string& args,
                                    const std::string& name = "ctrl") {
  return std::make_unique<Process>(
      host_cmd("dist_controller.xml", "--set dds.domain=" + std::to_string(domain) + " --summary " +
                                          (dir / (name + ".json")).string() + " " + args),
      dir / (name + ".txt"), kRoot);
}

// A fake controller's end: its summary (one key, fake_controller) to the simulator.
void say_goodbye(DdsLink& link) {
  msg::ControllerStatus bye;
  bye.summary_keys().push_back("fake_controller");
  bye.summary_values().push_back("true");
  link.write_summary(bye);
  link.flush(1s);
}

// The robot standing as its description says: the state a fake simulator sends.
RobotState standing_state() {
  return wbc::test::standing_state(load_robot_description(kRoot + "/configs/robots/humanoid28.xml"));
}

// Starts the simulator and, at real time, the controller; returns once the controller's first
// progress line (2 s after its start) says the walk is under way.
// Returns once the controller's first progress line is out (2 s of wall time after its start);
// the simulated time that line reports goes to *progress_sim_s. The simulated time is behind the
// wall clock by the time the two processes took to find each other, so it can be under 2 s.
::testing::AssertionResult start_walking_at_real_time(Pair& p, int domain, const std::string& sim_args,
                                                      const std::string& ctrl_args, double* progress_sim_s = nullptr) {
  p.sim = start_sim(p.dir, domain, sim_args);
  p.ctrl = start_ctrl(p.dir, domain, "--realtime --progress " + ctrl_args);
  const std::string mark = "[wbc_host] sim ";
  if (!wait_for_text(p.dir / "ctrl.txt", mark, 60s))
    return ::testing::AssertionFailure() << "no progress line from the controller\n" << p.ctrl_log();
  if (progress_sim_s) {
    const std::string log = read_file(p.dir / "ctrl.txt");
    *progress_sim_s = std::strtod(log.c_str() + log.find(mark) + mark.size(), nullptr);
  }
  return ::testing::AssertionSuccess();
}

// Pauses a walking pair with wbc_simctl; returns once the simulator says so and 300 ms more have
// passed (well into the pause: the controller's timeout is 50 ms).
::testing::AssertionResult pause_with_simctl(Pair& p, int domain) {
  RunResult r = run_command(std::string(WBC_TEST_SIMCTL) + " pause --domain " + std::to_string(domain));
  if (r.exit_code != 0) return ::testing::AssertionFailure() << "wbc_simctl pause: " << r.err;
  if (!wait_for_text(p.dir / "sim.txt", "[dds] paused at t=", 10s))
    return ::testing::AssertionFailure() << "the simulator did not pause\n" << p.sim_log();
  std::this_thread::sleep_for(300ms);
  return ::testing::AssertionSuccess();
}

double notice_after_kill(Process& victim, const std::filesystem::path& survivor_log, const std::string& text) {
  victim.kill(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  if (!wait_for_text(survivor_log, text, 10s)) return NAN;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
}

}  // namespace

TEST(Distributed, SameTrajectoryAsInProcessBitForBit) {
  // The 4 cm obstacle scenario with the paper's controller, in one process and split over two.
  const std::string scene = "--set sim.scene=configs/scenes/step_obstacle.xml";
  GraphRun in = in_process("dds_inproc", scene);
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  Pair p{temp_dir("dds_bitexact")};
  p.sim = start_sim(p.dir, 41, scene + " --set dds.transport=shm --log " + (p.dir / "log").string());
  p.ctrl = start_ctrl(p.dir, 41, "--set dds.transport=shm");
  ASSERT_TRUE(p.ended_cleanly());
  const std::string a = trajectory(in), b = p.trajectory();
  ASSERT_GT(a.size(), 1000000u);
  EXPECT_TRUE(a == b) << "the distributed trajectory differs from the in-process one";
  const std::string s = p.sim_summary();
  EXPECT_THAT(s, HasSubstr("\"success\": true"));
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"plan done\""));
  // The controller's keys arrive in the simulator's summary, as in-process.
  for (const char* key : {"\"steps_completed\": 6", "\"impedance_contacts_detected\"", "\"qp\"",
                          "\"controller_component_update_us\""})
    EXPECT_THAT(s, HasSubstr(key));
  // control_tick_us is the controller's tick (measured in its process), not this process's zero.
  const auto at = s.find("\"control_tick_us\": {\"median\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::strtod(s.c_str() + at + 30, nullptr), 5.0);
  EXPECT_EQ(s.find("\"control_tick_us\""), s.rfind("\"control_tick_us\""));
  EXPECT_EQ(summary_number(s, "ticks"), summary_number(in.summary, "ticks"));
  EXPECT_THAT(p.ctrl_summary(), HasSubstr("\"side\": \"controller\""));
  // The simulator process's log carries its world: wbc_render replays it as an in-process log.
  RunResult still = run_command(std::string(WBC_TEST_RENDER) + " " + (p.dir / "log").string() + " --still t=2.2 -o " +
                                (p.dir / "still.png").string());
  EXPECT_EQ(still.exit_code, 0) << still.err;
  EXPECT_GT(std::filesystem::file_size(p.dir / "still.png"), 10000u);
  // The simulator waited for the controller to start and configure, less than its wall time.
  EXPECT_GT(summary_number(s, "join_wait_s"), 0.0);
  EXPECT_LT(summary_number(s, "join_wait_s"), summary_number(s, "wall_time_s"));
}

TEST(Distributed, UdpLoopbackWithoutSharedMemory) {
  // The default transport, what two machines use (README "Across machines"): UDPv4 only.
  GraphRun in = in_process("dds_udp_inproc", "--set planner.steps=2");
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  Pair p{temp_dir("dds_udp")};
  p.sim = start_sim(p.dir, 42, "--log " + (p.dir / "log").string());
  p.ctrl = start_ctrl(p.dir, 42, "--set planner.steps=2");
  ASSERT_TRUE(p.ended_cleanly());
  EXPECT_TRUE(trajectory(in) == p.trajectory());
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"transport\": \"udp\""));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
}

// Two "machines": the simulator and the controller in two network namespaces joined by a veth
// pair, UDP only (README "Across machines"). Needs root and iproute2; skipped otherwise.
TEST(Distributed, TwoNetworkNamespacesOverVeth) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
  const std::string id = std::to_string(::getpid() % 100000);
  const std::string a = "wbc_a" + id, b = "wbc_b" + id, va = "wbcva" + id, vb = "wbcvb" + id;
  const std::string setup = "ip netns add " + a + " && ip netns add " + b + " && ip link add " + va +
                            " type veth peer name " + vb + " && ip link set " + va + " netns " + a +
                            " && ip link set " + vb + " netns " + b + " && ip -n " + a + " addr add 10.77.0.1/24 dev " +
                            va + " && ip -n " + b + " addr add 10.77.0.2/24 dev " + vb + " && ip -n " + a +
                            " link set " + va + " up && ip -n " + b + " link set " + vb + " up && ip -n " + a +
                            " link set lo up && ip -n " + b + " link set lo up";
  struct Cleanup {
    std::string a, b;
    ~Cleanup() { std::system(("ip netns del " + a + " 2>/dev/null; ip netns del " + b + " 2>/dev/null").c_str()); }
  } cleanup{a, b};
  RunResult r = run_command(setup);
  if (r.exit_code != 0) GTEST_SKIP() << "ip netns / veth not available here: " << r.err;
  GraphRun in = in_process("dds_netns_inproc", "--set planner.steps=2");
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  Pair p{temp_dir("dds_netns")};
  const std::string udp = " --set dds.domain=50 --set dds.transport=udp";
  p.sim = std::make_unique<Process>("ip netns exec " + a + " " +
                                        host_cmd("dist_sim.xml", udp + " --summary " + (p.dir / "sim.json").string() +
                                                                     " --log " + (p.dir / "log").string()),
                                    p.dir / "sim.txt", kRoot);
  p.ctrl = std::make_unique<Process>("ip netns exec " + b + " " + host_cmd("dist_controller.xml", udp + " --set planner.steps=2"),
                                     p.dir / "ctrl.txt", kRoot);
  ASSERT_TRUE(p.ended_cleanly());
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
  EXPECT_TRUE(trajectory(in) == p.trajectory());
}

TEST(Distributed, EitherProcessMayStartFirst) {
  for (bool controller_first : {true, false}) {
    Pair p{temp_dir(controller_first ? "dds_ctrl_first" : "dds_sim_first")};
    const int domain = controller_first ? 43 : 44;
    if (controller_first) p.ctrl = start_ctrl(p.dir, domain, "--set planner.steps=1");
    else p.sim = start_sim(p.dir, domain, "");
    std::this_thread::sleep_for(700ms);
    if (controller_first) p.sim = start_sim(p.dir, domain, "");
    else p.ctrl = start_ctrl(p.dir, domain, "--set planner.steps=1");
    ASSERT_TRUE(p.ended_cleanly());
    EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true")) << controller_first;
  }
}

// wbc_simctl pauses and resumes a distributed run: nothing times out, and since a pause only
// holds time, the trajectory is still bit-identical to in-process.
TEST(Distributed, PauseAndResumeKeepTheTrajectory) {
  GraphRun in = in_process("dds_pause_inproc", "--set planner.steps=2");
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  Pair p{temp_dir("dds_pause")};
  ASSERT_TRUE(start_walking_at_real_time(p, 39, "--log " + (p.dir / "log").string(), "--set planner.steps=2"));
  const std::string simctl = WBC_TEST_SIMCTL;
  RunResult r = run_command(simctl + " pause --domain 39");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(500ms);  // ten times the controller's timeout
  r = run_command(simctl + " resume --domain 39");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(p.ended_cleanly());
  EXPECT_THAT(p.sim_log(), HasSubstr("[dds] paused at t="));
  EXPECT_THAT(p.sim_log(), HasSubstr("[dds] resumed at t="));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"pauses\": 1"));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
  EXPECT_TRUE(trajectory(in) == p.trajectory());
  // Bad usage is a one-line error, exit 2; nobody listening is exit 1.
  r = run_command(simctl + " stop");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown command 'stop'"));
  r = run_command(simctl + " pause --domain 500");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Distributed, StabilisedWalkPushedSameTrajectoryAsInProcess) {
  // walk_stabilized.xml pushed to the side (the stabiliser moves a footstep and the planner re-makes
  // its ZMP reference through it) in one process, and split: dist_sim.xml with the same push,
  // dist_controller_stabilized.xml. The same trajectory, bit for bit.
  const std::string push = "--set sim.push.force=0,160,0 --set sim.push.start=2.54 --set sim.push.duration=0.1";
  GraphRun in = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "dds_stab_inproc", push, true);
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  EXPECT_GE(summary_number(in.summary, "footstep_moves"), 1);  // the push moved a footstep
  Pair p{temp_dir("dds_stab")};
  p.sim = start_sim(p.dir, 64, push + " --log " + (p.dir / "log").string());
  p.ctrl = std::make_unique<Process>(host_cmd("dist_controller_stabilized.xml", "--set dds.domain=64 --summary " +
                                                                                   (p.dir / "ctrl.json").string()),
                                     p.dir / "ctrl.txt", kRoot);
  ASSERT_TRUE(p.ended_cleanly());
  const std::string a = trajectory(in), b = p.trajectory();
  ASSERT_GT(a.size(), 1000000u);
  EXPECT_TRUE(a == b) << "the distributed trajectory differs from the in-process one";
  EXPECT_EQ(summary_number(p.sim_summary(), "footstep_moves"), summary_number(in.summary, "footstep_moves"));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
}

TEST(Distributed, WalkCtlSteersTheControllerOverDds) {
  // dist_controller_command.xml: the robot stands until wbc_walkctl's first command to walk, walks
  // and turns by the commands sent over PREFIX/walk_command, stops and stands at --stop, walks
  // again, and the run ends after --end.
  Pair p{temp_dir("dds_walkctl")};
  p.sim = start_sim(p.dir, 63, "");
  p.ctrl = std::make_unique<Process>(host_cmd("dist_controller_command.xml", "--set dds.domain=63 --realtime --progress --summary " +
                                                                              (p.dir / "ctrl.json").string()),
                                     p.dir / "ctrl.txt", kRoot);
  ASSERT_TRUE(wait_for_text(p.dir / "ctrl.txt", "[wbc_host] sim ", 60s)) << p.ctrl_log();
  const std::string walkctl = WBC_TEST_WALKCTL;
  RunResult r = run_command(walkctl + " --vx 0.2 --domain 63");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(3s);
  r = run_command(walkctl + " --vx 0.1 --yaw-rate 0.3 --domain 63");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(2s);
  r = run_command(walkctl + " --stop --domain 63");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(4s);  // the feet close and the robot stands; the run goes on
  ASSERT_TRUE(p.ctrl->running()) << p.ctrl_log();
  r = run_command(walkctl + " --vx 0.15 --domain 63");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(3s);
  r = run_command(walkctl + " --end --domain 63");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(p.ended_cleanly());
  const std::string s = p.sim_summary();
  EXPECT_THAT(s, HasSubstr("\"success\": true"));
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_EQ(summary_number(p.ctrl_summary(), "walk_restarts"), 1);
  EXPECT_GT(summary_number(s, "steps_completed"), 3);
  EXPECT_EQ(summary_number(s, "steps_completed"), summary_number(s, "steps_planned"));
  EXPECT_GT(summary_number(s, "base_final_pos", 0), 0.3);    // walked
  EXPECT_GT(summary_number(s, "base_final_yaw_deg"), 10.0);  // and turned left
  // Bad usage: one line, exit 2.
  r = run_command(walkctl + " --vx fast");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("wbc_walkctl: --vx expects a number, got 'fast'"));
  r = run_command(walkctl + " --stop --vx 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--stop takes no --vx, --vy or --yaw-rate"));
  r = run_command(walkctl + " --stop --end");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--stop and --end exclude each other"));
  r = run_command(walkctl + " --vx 0.1 --domain 500");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(DistributedFaults, ControllerKilledMidWalkSimulatorEntersSafeMode) {
  Pair p{temp_dir("dds_kill_ctrl")};
  // Killed at the host's first progress line (2 s of wall time after its start): mid-walk, the
  // six steps are walked from 1.0 s to 5.2 s of simulated time.
  double progress_sim = 0;
  ASSERT_TRUE(start_walking_at_real_time(p, 45, "", "", &progress_sim));
  const double took = notice_after_kill(*p.ctrl, p.dir / "sim.txt", "[dds] controller lost at t=");
  ASSERT_FALSE(std::isnan(took)) << p.sim_log();
  ASSERT_EQ(p.sim->wait(10s), 0) << p.sim_log();
  EXPECT_THAT(p.sim_log(), HasSubstr("within 50 ms; safe mode (joint PD hold"));
  const std::string s = p.sim_summary();
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"controller lost\""));
  EXPECT_THAT(s, HasSubstr("\"peer_losses\": 1"));
  EXPECT_THAT(s, HasSubstr("\"safe_mode_ticks\": 1"));
  const double lost_at = summary_number(s, "first_loss_s");
  // Lost after the moment the progress line reported and within the 50 ms timeout, the test's
  // polling and a loaded machine's delay of it; and while walking. The controller's tick count
  // (the progress line) runs up to a few ticks ahead of the state times the simulator stamps
  // (CI: a loss at 2.008 s after a progress line at 2.010 s): 10 ms of slack below.
  EXPECT_GE(lost_at, progress_sim - 0.01);
  EXPECT_LT(lost_at, progress_sim + 0.5);
  EXPECT_GT(lost_at, 1.0);
  EXPECT_LT(lost_at, 5.2);
  // Noticed within the timeout (50 ms) and the test's 10 ms polling, with room for a loaded machine.
  std::printf("the simulator said so %.3f s after the controller was killed\n", took);
  EXPECT_LT(took, 0.5);
}

TEST(DistributedFaults, RestartedControllerRejoinsAndTheRunGoesOn) {
  Pair p{temp_dir("dds_rejoin")};
  // Killed in its initial double support (5 s), the PD hold keeps the robot standing.
  ASSERT_TRUE(start_walking_at_real_time(p, 46, "--set dds.on_loss=hold", "--set planner.initial_double_support=5"));
  p.ctrl->kill(SIGKILL);
  EXPECT_EQ(p.ctrl->wait(5s), -SIGKILL);
  std::this_thread::sleep_for(500ms);
  auto second = start_ctrl(p.dir, 46, "", "ctrl2");
  ASSERT_EQ(p.sim->wait(120s), 0) << p.sim_log();
  ASSERT_EQ(second->wait(10s), 0) << read_file(p.dir / "ctrl2.txt");
  EXPECT_THAT(p.sim_log(), HasSubstr("waiting for a controller"));
  EXPECT_THAT(p.sim_log(), HasSubstr("[dds] controller re-joined at t="));
  const std::string s = p.sim_summary();
  EXPECT_THAT(s, HasSubstr("\"rejoins\": 1"));
  EXPECT_THAT(s, HasSubstr("\"peer_losses\": 1"));
  EXPECT_GT(summary_number(s, "safe_mode_ticks"), 100);  // about 0.5 s of real time at 1 kHz
  // The second controller walked its whole plan from where the robot stood.
  EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_THAT(s, HasSubstr("\"success\": true"));
}

TEST(DistributedFaults, SimulatorKilledControllerStopsCommanding) {
  Pair p{temp_dir("dds_kill_sim")};
  ASSERT_TRUE(start_walking_at_real_time(p, 47, "", ""));
  const double took = notice_after_kill(*p.sim, p.dir / "ctrl.txt", "simulator lost: no state after step");
  ASSERT_FALSE(std::isnan(took)) << p.ctrl_log();
  std::printf("the controller said so %.3f s after the simulator was killed\n", took);
  EXPECT_LT(took, 0.5);
  EXPECT_EQ(p.ctrl->wait(10s), 1) << p.ctrl_log();
  EXPECT_THAT(p.ctrl_log(), HasSubstr("simulator lost: no state after step"));
  EXPECT_THAT(p.ctrl_log(), HasSubstr("commands stopped"));
  EXPECT_THAT(p.ctrl_summary(), HasSubstr("\"simulator_lost\": true"));
}

// A controller written against the raw link (the real Fast DDS, in this test process) that sends
// a wrong-size, a NaN, a future and a stale command before each good one (from the second state
// on): the simulator applies only the good ones (the applied torques it logs) and counts the rest.
TEST(DistributedFaults, MalformedCommandsAreRejectedAndCounted) {
  Pair p{temp_dir("dds_bad_commands")};
  p.sim = start_sim(p.dir, 48, "--set dds.history=16 --duration 0.2 --log " + (p.dir / "log").string());
  DdsSettings s;
  s.domain = 48;
  s.history = 16;
  DdsLink link(s, Side::Controller);
  msg::RobotState st;
  msg::SimControl end;
  int answered = 0;
  long long last = -1;
  msg::JointCommand answer;
  auto good = [](int j) { return 0.5 + 0.25 * j; };
  for (;;) {
    if (link.take(end, 0ns)) break;
    if (!link.take(st, 20ms)) continue;
    const long long k = static_cast<long long>(st.step());
    // A state written again (the simulator re-sends after dds.resend_ms when no answer came):
    // the good answer again, as the real controller does.
    if (k == last) link.write(answer);
    if (k <= last) continue;
    if (last < 0) ASSERT_TRUE(link.wait_for_peers(1, 30s));
    last = k;
    const int nj = static_cast<int>(st.q().size());
    msg::JointCommand c;
    // From the second state on (the first exchange has gone round: both sides have matched, no
    // sample is lost), the four bad ones before the good one.
    if (k > 0) {
      c.step(st.step());
      c.tau(std::vector<double>(nj - 1, 1.0));
      link.write(c);
      c.tau(std::vector<double>(nj, 1.0));
      c.tau()[2] = std::nan("");
      link.write(c);
      c.tau(std::vector<double>(nj, 1e6));
      c.step(st.step() + 1);
      link.write(c);
      c.step(st.step() - 1);
      link.write(c);
    }
    c.tau(std::vector<double>(nj, 0.0));
    for (int j = 0; j < nj; ++j) c.tau()[j] = good(j);
    c.step(st.step());
    link.write(c);
    answer = c;
    ++answered;
  }
  say_goodbye(link);
  ASSERT_EQ(p.sim->wait(30s), 0) << p.sim_log();
  EXPECT_EQ(answered, 200);  // --duration 0.2: ticks 0..199
  const std::string sum = p.sim_summary();
  EXPECT_THAT(sum, HasSubstr("\"commands_rejected\": {\"wrong_joint_count\": 199, \"not_finite\": 199, "
                             "\"stale\": 199, \"future\": 199}"));
  EXPECT_THAT(sum, HasSubstr("\"fake_controller\": true"));
  // Every applied torque (ticks 1..199) is the good command's, clamped to the limits.
  const Columns log = read_csv((p.dir / "log" / "sim.state.csv").string());
  ASSERT_EQ(log.at("tau0").size(), 200u);
  for (size_t r = 1; r < 200; ++r)  // row 0, tick 0: nothing applied yet
    for (int j = 0; j < 4; ++j) ASSERT_EQ(log.at("tau" + std::to_string(j))[r], good(j)) << "row " << r;
}

// A simulator written against the raw link that sends, before each good state, one of the wrong
// size, one with NaN and a stale one: the real controller configures on the first state, answers
// every good state once, with its step, and counts the rest.
TEST(DistributedFaults, MalformedStatesAreRejectedAndCounted) {
  Pair p{temp_dir("dds_bad_states")};
  p.ctrl = start_ctrl(p.dir, 49, "--set dds.history=16");
  DdsSettings s;
  s.domain = 49;
  s.history = 16;
  DdsLink link(s, Side::Simulator);
  RobotState rs = standing_state();
  msg::RobotState m;
  msg::JointCommand c;
  const int steps = 50;
  // As the real simulator joins: the first state once the controller's reader matched, written
  // again every 5 ms until it is answered (best-effort: the very first may reach a reader that
  // has not matched us yet). The controller answers state k at its tick k + 1, so this waits for
  // the answer to state 0 there; answers to the state written again are skipped.
  auto answer_to = [&](int k) {
    for (;;) {
      if (!link.take(c, 30s)) return false;
      if (c.step() >= static_cast<unsigned long long>(k)) return true;
    }
  };
  const auto until = std::chrono::steady_clock::now() + 30s;
  ASSERT_TRUE(link.wait_for_peers(1, 30s));
  for (int k = 0; k <= steps; ++k) {
    rs.step = k;
    rs.time = k * 0.001;
    if (k > 0) {
      to_message(rs, m);
      m.q().pop_back();
      link.write(m);
      to_message(rs, m);
      m.qd()[3] = std::nan("");
      link.write(m);
      to_message(rs, m);
      m.step(k - 1);
      link.write(m);
    }
    to_message(rs, m);
    link.write(m);
    if (k == 0) {
      // The first state, until it has gone round (its answer comes at the controller's tick 1).
      while (!link.take(c, 5ms)) {
        ASSERT_LT(std::chrono::steady_clock::now(), until) << "no answer to state 0\n" << p.ctrl_log();
        link.write(m);
      }
      ASSERT_EQ(c.step(), 0u);
      continue;
    }
    if (k == 1) continue;  // state 1 is answered at tick 2, after the answer to 0 already came
    ASSERT_TRUE(answer_to(k - 1)) << "no answer to state " << k - 1 << "\n" << p.ctrl_log();
    EXPECT_EQ(c.step(), static_cast<unsigned long long>(k - 1));
    ASSERT_EQ(static_cast<int>(c.tau().size()), rs.nj);
    for (double t : c.tau()) ASSERT_TRUE(std::isfinite(t));
  }
  // The answer to the last state: the controller has taken everything sent before it.
  ASSERT_TRUE(answer_to(steps)) << p.ctrl_log();
  EXPECT_EQ(c.step(), static_cast<unsigned long long>(steps));
  msg::SimControl end;
  end.command(msg::SIM_END);
  link.write(end);
  link.flush(1s);
  ASSERT_EQ(p.ctrl->wait(30s), 0) << p.ctrl_log();
  const std::string sum = p.ctrl_summary();
  EXPECT_THAT(sum, HasSubstr("\"stop_reason\": \"simulator ended\""));
  EXPECT_THAT(sum, HasSubstr("\"states_rejected\": {\"wrong_joint_count\": 50, \"not_finite\": 50, \"stale\": 50}"));
}

// Best-effort samples can be lost. A controller (the raw link in this process) that ignores the
// first copy of every tenth state: the simulator writes it again after dds.resend_ms, the run
// goes on without a peer loss, and only good commands are applied.
TEST(DistributedFaults, LostStatesAreWrittenAgain) {
  Pair p{temp_dir("dds_lost_states")};
  p.sim = start_sim(p.dir, 51, "--duration 0.2 --log " + (p.dir / "log").string());
  DdsSettings s;
  s.domain = 51;
  DdsLink link(s, Side::Controller);
  msg::RobotState st;
  msg::SimControl end;
  long long last = -1;
  std::set<long long> ignored;
  int seen_again = 0;
  for (;;) {
    if (link.take(end, 0ns)) break;
    if (!link.take(st, 20ms)) continue;
    const long long k = static_cast<long long>(st.step());
    msg::JointCommand c;
    c.step(st.step());
    c.tau(std::vector<double>(st.q().size(), 2.0));
    if (k == last) link.write(c);  // written again: our answer was lost (or late); again
    if (k <= last) continue;
    if (last < 0) ASSERT_TRUE(link.wait_for_peers(1, 30s));
    if (k % 10 == 5) {
      if (ignored.insert(k).second) continue;  // the first copy: as if lost
      ++seen_again;
    }
    last = k;
    link.write(c);
  }
  say_goodbye(link);
  ASSERT_EQ(p.sim->wait(30s), 0) << p.sim_log();
  EXPECT_EQ(seen_again, 20);  // states 5, 15, ..., 195 of ticks 0..199
  const std::string sum = p.sim_summary();
  EXPECT_GE(summary_number(sum, "states_resent"), 20);
  EXPECT_THAT(sum, HasSubstr("\"peer_losses\": 0"));
  EXPECT_THAT(sum, HasSubstr("\"stop_reason\": null"));  // --duration reached
  EXPECT_EQ(summary_number(sum, "ticks"), 200);
  EXPECT_THAT(sum, HasSubstr("\"fake_controller\": true"));
  // Every tick got its command: the applied torques of ticks 1..199 are all the good 2.0.
  const Columns log = read_csv((p.dir / "log" / "sim.state.csv").string());
  ASSERT_EQ(log.at("tau0").size(), 200u);
  for (const auto& [name, column] : log)
    if (name.rfind("tau", 0) == 0)
      for (size_t r = 1; r < column.size(); ++r) ASSERT_EQ(column[r], 2.0) << name << " row " << r;
}

// The other way: a simulator (the raw link) that writes some states twice, as the real one does
// when a command is lost; the real controller answers each second copy with the same command again.
TEST(DistributedFaults, LostCommandsAreAnsweredAgain) {
  Pair p{temp_dir("dds_lost_commands")};
  p.ctrl = start_ctrl(p.dir, 52, "");
  DdsSettings s;
  s.domain = 52;
  DdsLink link(s, Side::Simulator);
  RobotState rs = standing_state();
  msg::RobotState m;
  msg::JointCommand c, first;
  const auto until = std::chrono::steady_clock::now() + 30s;
  ASSERT_TRUE(link.wait_for_peers(1, 30s));
  // Lockstep as the real simulator does it: state k out, wait for the command of step k (state 0
  // written again every 5 ms until answered, as while joining).
  auto answer = [&](unsigned long long k, bool resend) {
    for (;;) {
      if (!link.take(c, resend ? 5ms : 10s)) {
        if (!resend || std::chrono::steady_clock::now() > until) return false;
        link.write(m);
        continue;
      }
      if (c.step() == k) return true;
    }
  };
  int again = 0;
  for (unsigned long long k = 0; k <= 60; ++k) {
    rs.step = k;
    rs.time = 0.001 * static_cast<double>(k);
    to_message(rs, m);
    link.write(m);
    ASSERT_TRUE(answer(k, k == 0)) << "no command for step " << k << "\n" << p.ctrl_log();
    if (k % 10 == 5) {
      first = c;
      link.write(m);  // the same state again: "your command was lost"
      ASSERT_TRUE(answer(k, false)) << "no second command for step " << k << "\n" << p.ctrl_log();
      EXPECT_TRUE(c == first) << "step " << k;
      ++again;
    }
  }
  msg::SimControl end;
  end.command(msg::SIM_END);
  link.write(end);
  link.flush(1s);
  ASSERT_EQ(p.ctrl->wait(30s), 0) << p.ctrl_log();
  EXPECT_EQ(again, 6);
  const std::string sum = p.ctrl_summary();
  EXPECT_GE(summary_number(sum, "commands_resent"), 6);
  EXPECT_GE(summary_number(sum, "states_repeated"), 6);
  EXPECT_THAT(sum, HasSubstr("\"stale\": 0"));
}

// A controller whose final command is lost still ends the run: its summary (reliable) says it ended.
TEST(DistributedFaults, ControllerSummaryWithoutFinalCommandEndsTheRun) {
  Pair p{temp_dir("dds_summary_end")};
  p.sim = start_sim(p.dir, 53, "");
  DdsSettings s;
  s.domain = 53;
  DdsLink link(s, Side::Controller);
  msg::RobotState st;
  long long last = -1;
  while (last < 100) {
    ASSERT_TRUE(link.take(st, 10s)) << p.sim_log();
    msg::JointCommand c;
    c.step(st.step());
    c.tau(std::vector<double>(st.q().size(), 0.0));
    if (static_cast<long long>(st.step()) == last) link.write(c);  // written again: answer again
    if (static_cast<long long>(st.step()) <= last) continue;
    if (last < 0) ASSERT_TRUE(link.wait_for_peers(1, 30s));
    last = static_cast<long long>(st.step());
    link.write(c);
  }
  msg::ControllerStatus bye;
  bye.summary_keys() = {"stop_reason", "fake_controller"};
  bye.summary_values() = {"\"plan done\"", "true"};
  link.write_summary(bye);
  link.flush(1s);
  ASSERT_EQ(p.sim->wait(30s), 0) << p.sim_log();
  EXPECT_THAT(p.sim_log(), HasSubstr("the controller ended (its summary came instead of its final command)"));
  const std::string sum = p.sim_summary();
  EXPECT_THAT(sum, HasSubstr("\"stop_reason\": \"plan done\""));
  EXPECT_THAT(sum, HasSubstr("\"peer_losses\": 0"));
  EXPECT_THAT(sum, HasSubstr("\"fake_controller\": true"));
  EXPECT_EQ(summary_number(sum, "ticks"), 102);  // ticks 0..101: the state of 101 went unanswered
}

namespace {

// The CPUs each thread of process `pid` may run on ("0", "1", "0-1" ...), by thread id.
std::map<int, std::string> thread_cpus(pid_t pid) {
  std::map<int, std::string> out;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
    std::istringstream in(read_file(t.path() / "status"));
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("Cpus_allowed_list:", 0) == 0) out[std::stoi(t.path().filename())] = line.substr(line.find_first_not_of(" \t", 18));
  }
  return out;
}

}  // namespace

// The fast lockstep of the README (dds.wait=spin, each process's tick thread on its own CPU and
// its Fast DDS threads on the other's): the same trajectory as in-process, threads where asked.
TEST(Distributed, SpinningAndPinnedSameTrajectory) {
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  if (!CPU_ISSET(0, &set) || !CPU_ISSET(1, &set)) GTEST_SKIP() << "needs CPUs 0 and 1";
  GraphRun in = in_process("dds_spin_inproc", "--set planner.steps=1");
  ASSERT_EQ(in.r.exit_code, 0) << in.r.err;
  Pair p{temp_dir("dds_spin")};
  const std::string fast = " --set dds.transport=shm --set dds.wait=spin";
  ASSERT_TRUE(start_walking_at_real_time(p, 54, fast + " --set dds.cpu=0 --set dds.io_cpu=1 --log " + (p.dir / "log").string(),
                                         fast + " --set dds.cpu=1 --set dds.io_cpu=0 --set planner.steps=1"));
  const auto sim_threads = thread_cpus(p.sim->pid()), ctrl_threads = thread_cpus(p.ctrl->pid());
  ASSERT_TRUE(p.ended_cleanly());
  EXPECT_TRUE(trajectory(in) == p.trajectory());
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"success\": true"));
  // The tick thread (the process's first) where dds.cpu says, Fast DDS's threads on dds.io_cpu.
  for (const auto& [threads, pid, cpu, io] : {std::tuple{sim_threads, p.sim->pid(), "0", "1"},
                                              std::tuple{ctrl_threads, p.ctrl->pid(), "1", "0"}}) {
    ASSERT_TRUE(threads.count(pid)) << "process " << pid << " already gone";
    EXPECT_EQ(threads.at(pid), cpu);
    int on_io = 0;
    for (const auto& [tid, cpus] : threads) on_io += cpus == io;
    EXPECT_GE(on_io, 3) << "Fast DDS's receive and event threads";
  }
}

TEST(DistributedFaults, SigintWhileWaitingForThePeerStopsPromptlyWithASummary) {
  // Either process alone, waiting for the other (dds.wait_s 30 s): SIGINT ends it at once, exit 0,
  // its summary written with stop_reason "interrupted" (it used to wait out the 30 s, then exit
  // without a summary).
  for (bool controller : {true, false}) {
    Pair p{temp_dir(controller ? "dds_sigint_ctrl" : "dds_sigint_sim")};
    auto& proc = controller ? p.ctrl : p.sim;
    proc = controller ? start_ctrl(p.dir, 70, "--quiet") : start_sim(p.dir, 71, "--quiet");
    std::this_thread::sleep_for(1500ms);  // past start-up, into the wait
    ASSERT_TRUE(proc->running()) << (controller ? p.ctrl_log() : p.sim_log());
    const auto sent = std::chrono::steady_clock::now();
    proc->kill(SIGINT);
    EXPECT_EQ(proc->wait(5s), 0) << (controller ? p.ctrl_log() : p.sim_log());
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    std::printf("%s: stopped %.3f s after SIGINT\n", controller ? "controller" : "simulator", took);
    EXPECT_LT(took, 0.5);  // 0.1 s expected (every wait looks at the flag at least every 20 ms); room for load
    const std::string s = controller ? p.ctrl_summary() : p.sim_summary();
    EXPECT_THAT(s, HasSubstr("\"stop_reason\": \"interrupted\""));
    EXPECT_THAT(s, HasSubstr("\"error\": null"));
  }
}

TEST(DistributedFaults, SigintWhilePausedEndsBothProcesses) {
  // A run paused by wbc_simctl: SIGINT (Ctrl-C) to the simulator ends it with its summary, and the
  // controller with it (the simulator's end message). The pause's wait used to look only for a
  // resume: both processes then stayed paused for ever.
  Pair p{temp_dir("dds_sigint_paused")};
  ASSERT_TRUE(start_walking_at_real_time(p, 88, "", "--set planner.steps=20"));
  ASSERT_TRUE(pause_with_simctl(p, 88));
  ASSERT_TRUE(p.sim->running() && p.ctrl->running()) << p.sim_log() << p.ctrl_log();
  const auto sent = std::chrono::steady_clock::now();
  p.sim->kill(SIGINT);
  EXPECT_EQ(p.sim->wait(5s), 0) << p.sim_log();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_LT(took, 0.5) << "the pause looks at the interrupt every 20 ms";
  EXPECT_EQ(p.ctrl->wait(10s), 0) << p.ctrl_log();
  EXPECT_THAT(p.sim_log(), HasSubstr("[dds] interrupted while paused at t="));
  EXPECT_THAT(p.sim_summary(), HasSubstr("\"stop_reason\": \"interrupted\""));
  EXPECT_THAT(p.ctrl_summary(), HasSubstr("\"stop_reason\": \"simulator ended\""));
}

TEST(DistributedFaults, ThePauseOfAToolIsAnnouncedByTheSimulatorToo) {
  // wbc_simctl's SIM_PAUSE reaches the controller on the tool's own new writer, whose samples the
  // controller's reader takes only once it has discovered it: on a loaded CI machine that came
  // after dds.timeout_ms and the controller declared the paused simulator lost. The simulator
  // therefore announces the pause and the resume itself, over the link matched since the join.
  // Here a controller written against the raw link answers every state and reads the control
  // topic: the simulator's announcements carry the step it holds back (a tool's carry none).
  Pair p{temp_dir("dds_pause_announced")};
  p.sim = start_sim(p.dir, 87, "--duration 60 --set dds.wait_s=90");
  DdsSettings s;
  s.domain = 87;
  // The simulator writes a state again every dds.resend_ms until it is answered; this link
  // answers such a state again, as the controller does (it once skipped it: a first answer
  // written before its writer had matched the simulator's reader was lost and the run stalled at
  // its first step for the 40 s, "0 runs, 0 rejoins" in fresh-clone CI on 2026-12-25). Besides,
  // a link whose writer has not matched within 10 s of the first state is made anew (at most
  // twice), and how often is printed; so is one that has taken no state 10 s after it was made.
  std::optional<DdsLink> link(std::in_place, s, Side::Controller);
  auto link_made = std::chrono::steady_clock::now();
  int rejoins = 0;
  const auto rejoin = [&] {
    if (++rejoins > 2) return false;
    link.reset();
    link.emplace(s, Side::Controller);
    link_made = std::chrono::steady_clock::now();
    return true;
  };
  msg::RobotState st;
  msg::SimControl ctl;
  msg::JointCommand c;
  long long last = -1;
  std::thread tool;
  struct Joined {  // a failed assertion returns with the tool still running
    std::thread& t;
    ~Joined() {
      if (t.joinable()) t.join();
    }
  } joined{tool};
  // The tool in its own thread; one that gave up (its 10 s discovery, on a loaded machine) is run
  // again, at most three times, its error kept for the failure message.
  std::atomic<bool> tool_done{false};
  std::atomic<int> tool_exit{0};
  std::string tool_err;
  const char* tool_what = nullptr;
  int tool_runs = 0;
  const auto simctl = [&](const char* what) {
    if (tool.joinable()) tool.join();
    tool_what = what;
    tool_done = false;
    ++tool_runs;
    tool = std::thread([&, what] {
      RunResult r = run_command(std::string(WBC_TEST_SIMCTL) + " " + what + " --domain 87");
      tool_err = r.err;
      tool_exit = r.exit_code;
      tool_done = true;
    });
  };
  const auto tool_said = [&] {
    return tool_done ? "exit " + std::to_string(tool_exit) + ": " + tool_err : std::string("still running");
  };
  // Answers states until the simulator announces `want` (SIM_PAUSE or SIM_RESUME with a step).
  const auto until = [&](int want, unsigned long long& step) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < 40s) {
      while (link->take(ctl, 0ns))
        if (ctl.command() == want && ctl.step() > 0) {
          step = ctl.step();
          return true;
        }
      if (tool_done && tool_exit != 0 && tool_runs < 3) simctl(tool_what);
      if (!link->take(st, 20ms)) {
        if (last < 0 && std::chrono::steady_clock::now() - link_made > 10s && !rejoin()) return false;
        continue;
      }
      const long long k = static_cast<long long>(st.step());
      if (k < last) continue;
      if (k == last) {  // written again (dds.resend_ms): its answer was lost, answered again
        link->write(c);
        continue;
      }
      if (last < 0 && !link->wait_for_peers(1, 10s)) {
        if (!rejoin()) return false;
        continue;
      }
      last = k;
      c.step(st.step());
      c.tau(std::vector<double>(st.q().size(), 0.0));
      link->write(c);
      if (k == 100 && !tool.joinable()) simctl("pause");
      // At about real time: the tool takes its time to discover both peers on a loaded machine,
      // and the run must still be going when its pause comes.
      std::this_thread::sleep_for(1ms);
    }
    return false;
  };
  unsigned long long paused = 0, resumed = 0;
  ASSERT_TRUE(until(msg::SIM_PAUSE, paused)) << "wbc_simctl pause (" << tool_runs << " runs, " << rejoins
                                             << " rejoins): " << tool_said() << p.sim_log();
  std::printf("joined after %d rejoins of the raw link\n", rejoins);
  EXPECT_EQ(paused, static_cast<unsigned long long>(last) + 1) << "it holds back the state after the last one sent";
  EXPECT_THAT(ctl.reason(), HasSubstr("paused by a tool"));
  tool.join();
  tool_runs = 0;
  simctl("resume");
  ASSERT_TRUE(until(msg::SIM_RESUME, resumed)) << "wbc_simctl resume (" << tool_runs << " runs): " << tool_said() << p.sim_log();
  EXPECT_EQ(resumed, paused);
  tool.join();
  say_goodbye(*link);
  p.sim->kill(SIGINT);
  EXPECT_EQ(p.sim->wait(10s), 0) << p.sim_log();
  EXPECT_THAT(p.sim_log(), HasSubstr("[dds] resumed at t="));
}

TEST(DistributedFaults, SimulatorKilledWhilePausedIsLostToo) {
  // A paused simulator is not timed out; killed while paused, its command reader unmatches when
  // its participant's lease runs out (Fast DDS's default, 20 s) and the controller ends as on a
  // loss, with a message that says so. It used to wait for ever.
  Pair p{temp_dir("dds_kill_paused")};
  ASSERT_TRUE(start_walking_at_real_time(p, 89, "", "--set planner.steps=20"));
  ASSERT_TRUE(pause_with_simctl(p, 89));
  const auto killed = std::chrono::steady_clock::now();
  p.sim->kill(SIGKILL);
  EXPECT_EQ(p.ctrl->wait(40s), 1) << p.ctrl_log();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("the paused controller said so %.1f s after the simulator was killed\n", took);
  EXPECT_LT(took, 30.0);
  EXPECT_THAT(p.ctrl_log(), HasSubstr("simulator lost while paused after step"));
  EXPECT_THAT(p.ctrl_summary(), HasSubstr("\"simulator_lost\": true"));
}

TEST(DistributedFaults, WaitSIsTheBudgetOfTheWholeJoin) {
  // dds.wait_s = 1 gave up after 2.2 s: each of the join's waits (a reader's match, the first
  // answer) had the whole budget. Now it is one budget, and the message names it.
  for (bool controller : {true, false}) {
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = run_command("cd " + kRoot + " && " + kHost + " configs/graphs/" +
                              (controller ? "dist_controller.xml" : "dist_sim.xml") +
                              " --quiet --set dds.wait_s=1 --set dds.domain=" + (controller ? "72" : "73"));
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("within dds.wait_s = 1 s")) << r.err;
    std::printf("%s alone, dds.wait_s = 1: gave up after %.2f s\n", controller ? "controller" : "simulator", took);
    EXPECT_LT(took, 1.8);  // 1 s and the process's start and end
  }
}
