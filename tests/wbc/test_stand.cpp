// The whole-body QP standing in MuJoCo (configs/graphs/stand.xml) through the real host: 20 s of
// standing, a 2 cm lateral CoM sine at 0.5 Hz tracked to < 5 mm RMS, 50 N pushes along x and y,
// the safe fallback when the QP fails, qp.record, and no allocation in a controller tick.
#include <atomic>
#include <functional>
#include <cstdlib>
#include <new>

#include "executor/executor.hpp"
#include "qp_record.hpp"
#include "support/test_util.hpp"

#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "goldfarb_idnani.hpp"

#include "support/counting_new.hpp"
#include "support/small_tmpfs.hpp"
#include "support/walk_log.hpp"

using namespace wbc;
using namespace wbc::test;
using ::testing::HasSubstr;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;

using HostRun = GraphRun;

HostRun run_stand(const std::string& name, const std::string& args) {
  return run_graph(kRoot, kHost, "configs/graphs/stand.xml", "stand_" + name, args, false);
}

// A graph from the source tree built and configured in-process (plugins from the build), for
// ticking it by hand; `edit` changes the spec first (as --set does).
struct InProcessGraph {
  TypeRegistry reg;
  PluginLoader loader{reg};
  Graph g;
  explicit InProcessGraph(const std::string& file, const std::function<void(GraphSpec&)>& edit = {})
      : g(build(file, edit)) {}

 private:
  Graph build(const std::string& file, const std::function<void(GraphSpec&)>& edit) {
    loader.load_dir(WBC_TEST_PLUGIN_DIR, true);
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(kRoot);
    GraphSpec spec = load_graph_file(file);
    if (edit) edit(spec);
    Graph built = build_graph(spec, reg);
    configure_graph(built);
    std::filesystem::current_path(cwd);
    return built;
  }
};

// An edit for InProcessGraph: parameters of one component set, as --set NAME.PARAM=VALUE does.
std::function<void(GraphSpec&)> set_params(const std::string& component,
                                           std::vector<std::pair<std::string, std::string>> params) {
  return [component, params](GraphSpec& spec) {
    for (auto& c : spec.components)
      if (c.name == component)
        for (const auto& [name, value] : params) c.params[name].value = value;
  };
}

// A component's summary entry after ticking, as text ("" when it has none).
std::string summary_entry(const InProcessGraph& w, const std::string& component, const std::string& key) {
  Summary sum;
  for (const auto& inst : w.g.instances)
    if (inst->name == component) inst->component->summarize(sum);
  const std::string* v = sum.raw(key);
  return v ? *v : "";
}

// Allocations in `ticks` steps after `warmup` steps.
long long allocations_while_ticking(Executor& ex, int warmup, int ticks) {
  for (int i = 0; i < warmup; ++i) ex.step();
  g_allocs = 0;
  g_count_allocs = true;
  for (int i = 0; i < ticks; ++i) ex.step();
  g_count_allocs = false;
  return g_allocs.load();
}

// Allocations in `ticks` steps after `warmup` steps of a fresh run of `w`, which must not end in
// them; the run is stopped after, its components (and summaries) kept.
long long allocations_in_run(InProcessGraph& w, int warmup, int ticks) {
  Executor ex(w.g, ExecutorOptions{});
  ex.start();
  const long long n = allocations_while_ticking(ex, warmup, ticks);
  EXPECT_EQ(ex.stop_reason(), nullptr);
  ex.stop();
  return n;
}

TEST(Stand, TwentySecondsOnFlatGround) {
  HostRun h = run_stand("20s", "");
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  EXPECT_THAT(h.summary, HasSubstr("\"fell\": false"));
  EXPECT_EQ(summary_number(h.summary, "sim_time_s"), 20.0);
  EXPECT_THAT(h.summary, HasSubstr("\"qp\": {\"solves\": 20000, \"failures\": 0,"));
  EXPECT_LT(summary_number(h.summary, "max_base_tilt_deg"), 1.0);
}

TEST(Stand, TracksALateralCoMSine) {
  auto log = temp_dir("stand_sine_log");
  HostRun h = run_stand("sine", "--duration 10 --set ref.amplitude=0.02 --set ref.frequency=0.5 --log " + log.string());
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  EXPECT_THAT(h.summary, HasSubstr("\"fell\": false"));
  Columns c = read_csv((log / "tasks.status.csv").string());
  ASSERT_EQ(c["time"].size(), 10000u);
  double sq = 0, ymin = 1, ymax = -1;
  for (size_t i = 0; i < c["time"].size(); ++i) {
    const double ex = c["com_x"][i] - c["ref_x"][i], ey = c["com_y"][i] - c["ref_y"][i],
                 ez = c["com_z"][i] - c["ref_z"][i];
    sq += ex * ex + ey * ey + ez * ez;
    ymin = std::min(ymin, c["com_y"][i]);
    ymax = std::max(ymax, c["com_y"][i]);
  }
  const double rms = std::sqrt(sq / c["time"].size());
  std::printf("CoM tracking RMS error over 10 s: %.3f mm; CoM y from %.4f to %.4f m\n", 1e3 * rms, ymin, ymax);
  EXPECT_LT(rms, 0.005);
  EXPECT_NEAR(ymax - ymin, 0.04, 0.002);  // the CoM really moves 2 x 2 cm
  std::filesystem::remove_all(log);
}

TEST(Stand, Survives50NPushAlongX) {
  HostRun h = run_stand("push_x", "--duration 5 --set sim.push.force=50,0,0 --set sim.push.start=2 --set sim.push.duration=0.1");
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  EXPECT_THAT(h.summary, HasSubstr("\"fell\": false"));
  EXPECT_THAT(h.summary, HasSubstr("\"failures\": 0,"));
}

TEST(Stand, Survives50NPushAlongY) {
  HostRun h = run_stand("push_y", "--duration 5 --set sim.push.force=0,50,0 --set sim.push.start=2 --set sim.push.duration=0.1");
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  EXPECT_THAT(h.summary, HasSubstr("\"fell\": false"));
}

TEST(Stand, FailedQpUsesTheFallbackAndNoNanReachesTheSimulator) {
  // Without the equality fast path one iteration is never enough: every solve ends at the
  // iteration limit.
  HostRun h = run_stand("fail", "--duration 0.3 --set qp.fast_path=false --set qp.max_iterations=1");
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  EXPECT_THAT(h.summary, HasSubstr("\"qp\": {\"solves\": 300, \"failures\": 300,"));
  EXPECT_THAT(h.summary, HasSubstr("\"first_failure\": {\"step\": 0, \"status\": \"iteration limit\"}"));
  EXPECT_EQ(summary_number(h.summary, "qp_fallbacks"), 300);
  EXPECT_EQ(summary_number(h.summary, "rejected_commands"), 0);  // the simulator saw finite torques
}

TEST(Stand, RecordWritesEveryQp) {
  auto dir = temp_dir("stand_record");
  HostRun h = run_stand("record", "--duration 0.05 --set qp.record=" + (dir / "qp.txt").string());
  ASSERT_EQ(h.r.exit_code, 0) << h.r.err;
  auto qps = read_qp_records((dir / "qp.txt").string());
  ASSERT_EQ(qps.size(), 50u);
  EXPECT_EQ(qps[0].problem.n(), 28 + 32);
  EXPECT_EQ(qps[0].problem.b.size(), 18);
  EXPECT_EQ(qps[0].problem.d.size(), 2 * 22 + 4);  // torque limits, each support foot's smallest and largest normal force
  EXPECT_EQ(qps[7].problem.step, 7u);
  // Re-solving a recorded problem gives the recorded solution, bit for bit (same solver, cold).
  GoldfarbIdnani s;
  s.resize(qps[0].problem.n(), static_cast<int>(qps[0].problem.b.size()), static_cast<int>(qps[0].problem.d.size()));
  Eigen::VectorXd x(60);
  ASSERT_EQ(s.solve(qps[0].problem, x, false), QpStatus::Optimal);
  EXPECT_EQ(x, qps[0].solution.x);
  std::filesystem::remove_all(dir);
}

TEST(Stand, RecordOnAFullDiskIsExitOneNamingTheFile) {
  SmallTmpfs fs_;
  if (!fs_.mount("qp_record", 256)) GTEST_SKIP() << "needs root to mount a tmpfs";
  const std::string file = (fs_.dir / "qp.txt").string();
  HostRun h = run_stand("record_full", "--duration 0.5 --set qp.record=" + file);
  EXPECT_EQ(h.r.exit_code, 1);
  EXPECT_THAT(h.r.err, HasSubstr("qp.record " + file + ": cannot write: No space left on device"));
  EXPECT_THAT(h.summary, HasSubstr("\"error\": \"component 'qp'"));
}

TEST(Walk, NoAllocationWhileWalking) {
  // Through lift-offs, single and double support, touchdowns: walk_impedance (which includes
  // walk_qp_only) from the first swing to the third step.
  InProcessGraph w("configs/graphs/walk_impedance.xml");
  EXPECT_EQ(allocations_in_run(w, 900, 2000), 0) << "allocations in 2000 walking ticks, t = 0.9 ... 2.9 s";
}

TEST(Walk, NoAllocationWhileSeekingTheGround) {
  // walk_touchdown.xml over a 3 cm pit: the right foot's late contact (watched, sought, found;
  // the plan waits, the CoM goes down) from t = 2.0 to 3.0 s.
  InProcessGraph w("configs/graphs/walk_touchdown.xml",
                   set_params("sim", {{"scene", "configs/scenes/step_down.xml"}, {"scene.ground_z", "-0.03"}}));
  EXPECT_EQ(allocations_in_run(w, 2000, 1000), 0) << "allocations in 1000 ticks around a late contact";
  EXPECT_EQ(summary_entry(w, "planner", "late_contacts"), "1");  // the pit's late contact happened in those ticks
}

TEST(Walk, NoAllocationWhileATrippedFootIsLiftedOverAKerb) {
  // walk_impedance.xml over configs/scenes/kerb.xml: the left foot trips on the kerb at about
  // t = 2.5 s, is held, lifted and catches up (the compensator's trip reflex), t = 2.3 ... 3.1 s.
  InProcessGraph w("configs/graphs/walk_impedance.xml", set_params("sim", {{"scene", "configs/scenes/kerb.xml"}}));
  EXPECT_EQ(allocations_in_run(w, 2300, 800), 0) << "allocations in 800 ticks around a trip";
  EXPECT_EQ(summary_entry(w, "impedance", "impedance_trips"), "1");  // the trip happened in those ticks
}

TEST(Walk, NoAllocationWhileTheSwingKneeIsBent) {
  // Stride 0.45 m: the right foot lifts off at t = 1.70 s with its knee nearly straight and the
  // task set's swing-knee task bends it (swing_knee.hpp), t = 1.6 ... 2.4 s; in the double
  // support after it the trailing knee nears straight and the reach regulator lowers the CoM
  // (the planner's own lowering for reach off: with it the knees keep their bend).
  InProcessGraph w("configs/graphs/walk_impedance.xml", set_params("planner", {{"stride", "0.45"}, {"max_com_reach", "0"}}));
  EXPECT_EQ(allocations_in_run(w, 1600, 800), 0) << "allocations in 800 ticks of a bent swing knee";
  const std::string acted = summary_entry(w, "tasks", "swing_knee_ticks");
  ASSERT_FALSE(acted.empty());
  EXPECT_GT(std::stoll(acted), 0);  // it acted in those ticks
  EXPECT_GT(summary_number(summary_entry(w, "reach", "reach"), "engaged_ticks"), 0);  // and so did the regulator
  // Stride 0.5 m with the planner's lowering (chosen at start, before the loop): the CoM goes
  // down over the initial double support and walks there.
  InProcessGraph low("configs/graphs/walk_impedance.xml", set_params("planner", {{"stride", "0.5"}}));
  EXPECT_EQ(allocations_in_run(low, 500, 1500), 0) << "allocations in 1500 ticks of a lowered walk";
  EXPECT_FALSE(summary_entry(low, "planner", "com_lowered_m").empty());
}

TEST(Walk, NoAllocationWhileALandingIsRelaxed) {
  // walk_impedance.xml on the 5 cm box tilted 20° about x: the right foot lands on its edge at
  // t = 2.11 s and is held; the held foot's damping asks more than the robot gives, and the QP
  // is solved on its relaxed rows (qp.relax), t = 2.0 ... 2.3 s.
  InProcessGraph w("configs/graphs/walk_impedance.xml",
                   set_params("sim", {{"scene", "configs/scenes/step_obstacle.xml"}, {"scene.obstacle.height", "0.05"},
                                      {"scene.obstacle.tilt_x_deg", "20"}}));
  EXPECT_EQ(allocations_in_run(w, 2000, 300), 0) << "allocations in 300 ticks around a relaxed landing";
  const std::string qp = summary_entry(w, "qp", "qp");
  EXPECT_EQ(summary_number(qp, "failures"), 0) << qp;
  EXPECT_GE(summary_number(qp, "first_relaxed_step"), 2000) << qp;  // a relaxed QP in those ticks
  EXPECT_LT(summary_number(qp, "first_relaxed_step"), 2300) << qp;
}

TEST(Walk, NoAllocationWhileAFootIsHeldOnItsEdge) {
  // walk_impedance.xml on the 5 cm box tilted 10° about x: the right foot, held, turns away on its
  // heel-left corner (t = 2.143 s) and is held on it, rolling onto the box (impedance.edge_rate) with
  // its corner's contact rows and narrow pyramids in the task set, until 2.299 s; t = 2.0 ... 2.4 s.
  InProcessGraph w("configs/graphs/walk_impedance.xml",
                   set_params("sim", {{"scene", "configs/scenes/step_obstacle.xml"}, {"scene.obstacle.height", "0.05"},
                                      {"scene.obstacle.tilt_x_deg", "10"}}));
  EXPECT_EQ(allocations_in_run(w, 2000, 400), 0) << "allocations in 400 ticks around a foot held on its edge";
  EXPECT_EQ(summary_entry(w, "impedance", "impedance_edge_holds"), "1");  // it was, in those ticks
}

TEST(Walk, NoAllocationWhileTurningOnAPlanOrWalkingByCommands) {
  // turn90.xml's turning swings and heading; walk_command.xml's footsteps made online at every
  // step start (command sampled, footsteps and ZMP reference made again), through the turn (t = 5
  // ... 7 s) and the stop (t = 10.5 ... 13 s: the closing steps); a walk after a stop; a stabilised push.
  InProcessGraph turn("configs/graphs/walk_impedance.xml", set_params("planner", {{"footsteps", "configs/footsteps/turn90.xml"}}));
  Executor ex(turn.g, ExecutorOptions{});
  ex.start();
  EXPECT_EQ(allocations_while_ticking(ex, 900, 2000), 0) << "allocations in 2000 ticks of turn90";
  ex.stop();
  InProcessGraph command("configs/graphs/walk_command.xml");
  Executor ec(command.g, ExecutorOptions{});
  ec.start();
  EXPECT_EQ(allocations_while_ticking(ec, 5000, 2000), 0) << "allocations in 2000 ticks of the command walk's turn";
  EXPECT_EQ(allocations_while_ticking(ec, 3500, 2500), 0) << "allocations in 2500 ticks of the command walk's stop";
  EXPECT_EQ(ec.stop_reason(), nullptr);
  ec.stop();
  // Walking again after a stop (tests/fixtures/commands/restart.xml: the walk at t = 7 s, the
  // first footstep at 8.74 s): a new run of footsteps and the ZMP reference made again.
  InProcessGraph restart("configs/graphs/walk_command.xml",
                         set_params("commands", {{"file", "tests/fixtures/commands/restart.xml"}}));
  Executor er(restart.g, ExecutorOptions{});
  er.start();
  EXPECT_EQ(allocations_while_ticking(er, 6500, 3000), 0) << "allocations in 3000 ticks around the walk after a stop";
  EXPECT_EQ(er.stop_reason(), nullptr);
  er.stop();
  // The DCM stabiliser moving a footstep after a side push (t = 2.54 s) and the planner re-making
  // its ZMP reference through it.
  InProcessGraph pushed("configs/graphs/walk_stabilized.xml",
                        set_params("sim", {{"push.force", "0,160,0"}, {"push.start", "2.54"}, {"push.duration", "0.1"}}));
  Executor es(pushed.g, ExecutorOptions{});
  es.start();
  EXPECT_EQ(allocations_while_ticking(es, 2400, 2000), 0) << "allocations in 2000 ticks of a stabilised push";
  es.stop();
}

TEST(Stand, NoAllocationInAControllerTick) {
  InProcessGraph w("configs/graphs/stand.xml");
  Executor ex(w.g, ExecutorOptions{});
  ex.start();
  EXPECT_EQ(allocations_while_ticking(ex, 50, 500), 0) << "allocations in 500 ticks of stand.xml (simulator included)";
  ex.stop();
}

}  // namespace
