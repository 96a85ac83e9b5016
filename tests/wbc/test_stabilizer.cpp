// The DCM stabiliser (plugins/dcm_stabilizer, configs/graphs/walk_stabilized.xml; issue #17): its
// support polygon, a nominal walk it leaves on its plan, a push it steps out of, the paper's box
// with it in the graph, and the push sweep of tools/sweep.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/test_util.hpp"
#include "support/walk_log.hpp"
#include "wbc/model/support_polygon.hpp"

namespace wbc::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kRoot = WBC_TEST_SOURCE_DIR;
const std::string kHost = WBC_TEST_HOST;

TEST(SupportPolygon, HullOfTwoSolesAndTheNearestPointOfIt) {
  // Two 0.2 x 0.1 soles 0.18 m apart, the right one 0.3 m ahead: an inner corner of each is not
  // on the hull; a point inside stays, one outside goes to the nearest edge point.
  const Eigen::Vector2d pts[8] = {{0.1, 0.14}, {-0.1, 0.14}, {-0.1, 0.04}, {0.1, 0.04},
                                  {0.4, -0.04}, {0.2, -0.04}, {0.2, -0.14}, {0.4, -0.14}};
  const SupportPolygon h = convex_hull(pts, 8);
  EXPECT_EQ(h.n, 6);
  const Eigen::Vector2d inside(0.15, 0.0);
  EXPECT_EQ(clamp_to_polygon(h, inside), inside);
  const Eigen::Vector2d left = clamp_to_polygon(h, Eigen::Vector2d(0.0, 0.5));
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), 0.14, 1e-12);
  const Eigen::Vector2d corner = clamp_to_polygon(h, Eigen::Vector2d(1.0, -1.0));
  EXPECT_NEAR(corner.x(), 0.4, 1e-12);
  EXPECT_NEAR(corner.y(), -0.14, 1e-12);
  // One sole: its rectangle.
  const SupportPolygon one = convex_hull(pts, 4);
  EXPECT_EQ(one.n, 4);
  EXPECT_NEAR(clamp_to_polygon(one, Eigen::Vector2d(0.0, 0.0)).y(), 0.04, 1e-12);
}

TEST(Stabilized, ANominalWalkStaysOnItsPlanAndThePaperBoxStillHolds) {
  for (const char* extra : {"", "--set sim.scene=configs/scenes/step_obstacle.xml --set sim.scene.obstacle.height=0.04"}) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "stabilized_nominal", extra, false);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << extra;
    EXPECT_EQ(summary_number(g.summary, "steps_completed"), summary_number(g.summary, "steps_planned")) << extra;
    if (*extra == '\0') {
      EXPECT_LE(summary_number(g.summary, "position_max_m"), 0.01);  // footprints within 1 cm of the plan
      EXPECT_EQ(summary_number(g.summary, "step_adjustments"), 0);
    }
  }
}

TEST(Stabilized, APushToTheSideOfTheSwingFootMovesItsFootstep) {
  // 14 N·s to the left (0.1 s on the pelvis) early in the left foot's swing (step 2, t = 2.54 s):
  // the swing reference goes out to the left while the predicted DCM error says so, the feet
  // never come nearer than min_width, and the walk goes on. (Not a margin: at this cell the
  // paper's controller survives up to ~17 N·s and the stabilised one ~18; README "DCM
  // stabiliser".)
  const std::string push = "--set sim.push.force=0,140,0 --set sim.push.start=2.54 --set sim.push.duration=0.1";
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "push_stabilized", push, true);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_GE(summary_number(g.summary, "step_adjustments"), 1);
  EXPECT_GT(summary_number(g.summary, "step_adjustment_max_m"), 0.01);
  EXPECT_LE(summary_number(g.summary, "step_adjustment_max_m"), 0.25);  // max_adjustment
  // The foot lands where the stabiliser moved its footstep: the planner's re-anchor, checking the
  // landed sole against the moved footstep once the move has come (a tick after the swing ends),
  // leaves the plan alone (checked against the unmoved one, a 14 cm move to the side is off the sole).
  EXPECT_EQ(summary_number(g.summary, "footstep_reanchors"), 0);
  const Columns out = read_csv((g.log / "stabilizer.swing_ref.csv").string());
  const Columns plan = read_csv((g.log / "planner.swing_ref.csv").string());
  double most = 0;
  for (size_t i = 0; i < out.at("time").size(); ++i)
    if (out.at("foot")[i] == 0 && out.at("time")[i] < 2.96) most = std::max(most, out.at("y")[i] - plan.at("y")[i]);
  EXPECT_GT(most, 0.01);  // to the left, the push's side
  const Columns st = read_csv((g.log / "tasks.status.csv").string());
  for (size_t i = 0; i < st.at("time").size(); ++i)
    ASSERT_GT(st.at("left_y")[i] - st.at("right_y")[i], 0.13) << st.at("time")[i];
}

TEST(Stabilized, AClosingStepBesideAPushedFootKeepsClearOfIt) {
  // Pushes toward the stance side late in step 2 (the push sweep's 270° at phase 0.9, 20 N·s, and
  // 315° at 0.75, 27 N·s; margins 26 and 29 N·s): the stabiliser moves the next footsteps, and a
  // later footstep of the plan lies nearer than min_width to where the other foot landed. It goes
  // min_width beside that foot (the plan's own width is taken beside the other foot's planned
  // footstep, not its moved one). Before, it landed where planned: the soles' centres 9.4 and
  // 11.5 cm apart in double support (the feet are 12 cm wide), which neither simulator stops.
  for (const char* push : {"--set sim.push.force=0,-200,0 --set sim.push.start=3.03",
                           "--set sim.push.force=190.919,-190.919,0 --set sim.push.start=2.925"}) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "push_closing",
                           std::string(push) + " --set sim.push.duration=0.1", true);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    EXPECT_THAT(g.summary, HasSubstr("\"success\": true")) << push;
    EXPECT_GE(summary_number(g.summary, "step_adjustments"), 1) << push;
    EXPECT_GT(summary_number(g.summary, "leg_clearance_min_m"), 0.01) << push;
    const Columns st = read_csv((g.log / "tasks.status.csv").string());
    const Columns sup = read_csv((g.log / "planner.support.csv").string());
    double nearest = 1;
    for (size_t i = 0; i < st.at("time").size(); ++i)
      if (sup.at("left_support")[i] > 0.5 && sup.at("right_support")[i] > 0.5)
        nearest = std::min(nearest, std::hypot(st.at("left_x")[i] - st.at("right_x")[i], st.at("left_y")[i] - st.at("right_y")[i]));
    EXPECT_GE(nearest, 0.13) << push;  // min_width 0.14, less the swing's tracking
  }
}

TEST(Stabilized, AHardPushIsRidOutWithoutQpFallbacks) {
  // 30 N·s backwards as the left foot lifts off (step 2, t = 2.435 s: the push sweep's 180°, phase
  // 0.05 cell). Catching it, joints race toward their stops faster than their torques can brake
  // within tasks.limit_horizon: 35 infeasible QPs, each a TaskTorque fallback, before the
  // joint-limit bounds were relaxable. Now those QPs are solved with the bounds dropped (qp.relax).
  const std::string push = "--set sim.push.force=-300,0,0 --set sim.push.start=2.435 --set sim.push.duration=0.1";
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "push_hard", push, false);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_EQ(summary_number(g.summary, "qp_fallbacks"), 0) << g.summary;
  EXPECT_GE(summary_number(g.summary, "relaxed_bounds"), 1) << g.summary;
}

TEST(Stabilized, AMovedFootstepRestartsThePlanFromTheMeasuredCom) {
  // When the stabiliser's move reaches the planner (at the swing's end), the LIPM plan starts
  // again from the measured CoM (planner.replan_from_state): its CoM and velocity at that tick are
  // the measured ones, which the stabiliser's com_ref carries in x and y. Without it the plan goes
  // on from its own state and, with the ZMP reference re-made through the moved footstep, leads the
  // robot's DCM by centimetres (the stabiliser then chases the plan's jump, not the push).
  const std::string push = "--set sim.push.force=0,210,0 --set sim.push.start=2.68 --set sim.push.duration=0.1";
  double gap[2] = {0, 0};
  for (int replan = 1; replan >= 0; --replan) {
    GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "replan_" + std::to_string(replan),
                           push + " --set planner.replan_from_state=" + (replan ? "true" : "false"), true);
    ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
    const Columns adj = read_csv((g.log / "stabilizer.step_adjustment.csv").string());
    const Columns plan = read_csv((g.log / "planner.com_ref.csv").string());
    const Columns meas = read_csv((g.log / "stabilizer.com_ref.csv").string());
    size_t move = 0;  // the first tick the planner sees a move (the adjustment is wired with delay 1)
    for (size_t i = 1; i + 1 < adj.at("time").size() && move == 0; ++i)
      if (std::hypot(adj.at("dx")[i], adj.at("dy")[i]) > 1e-3 &&
          (adj.at("dx")[i] != adj.at("dx")[i - 1] || adj.at("dy")[i] != adj.at("dy")[i - 1]))
        move = i + 1;
    ASSERT_GT(move, 0u) << "no footstep moved";
    ASSERT_NEAR(plan.at("time")[move], meas.at("time")[move], 1e-9);
    const double w = std::sqrt(9.81 / summary_number(g.summary, "lipm_com_height_m"));
    for (const char* axis : {"x", "y"}) {
      const std::string c = std::string("com_") + axis, v = std::string("vel_") + axis;
      const double dcm_gap = std::fabs(plan.at(c)[move] + plan.at(v)[move] / w - meas.at(c)[move] - meas.at(v)[move] / w);
      gap[replan] = std::max(gap[replan], dcm_gap);
      if (replan) {
        EXPECT_NEAR(plan.at(c)[move], meas.at(c)[move], 1e-9) << axis;
        EXPECT_NEAR(plan.at(v)[move], meas.at(v)[move], 1e-9) << axis;
      }
    }
    if (replan) {
      EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
    }
  }
  EXPECT_GT(gap[0], 0.02) << "without the restart the plan's DCM should be off the measured one";
  std::printf("plan DCM - measured DCM at the move: %.2g m with the restart, %.3f m without\n", gap[1], gap[0]);
}

TEST(Stabilized, ThePushSweepReportsMarginsPerDirectionAndPhase) {
  const auto out = temp_dir("push_sweep");
  RunResult r = run_command("cd " + kRoot + " && /usr/bin/python3 tools/sweep.py --pushes --controllers stabilized "
                            "--push-directions 0,90 --push-phases 0.2 --push-max-impulse 40 --push-resolution 10 --jobs 2 "
                            "--out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_file(out / "push_margins.md");
  EXPECT_THAT(md, HasSubstr("**stabilized / mujoco**: worst"));
  EXPECT_THAT(md, HasSubstr("| 90 | "));
  // Survivors whose legs went through each other (the simulators let them) are counted apart.
  EXPECT_THAT(md, ::testing::ContainsRegex("Survived with the legs overlapping \\(`leg_clearance_min_m` < 0\\): "
                                           "[0-9]+ of the [1-9][0-9]* surviving runs"));
  EXPECT_THAT(read_file(out / "push_sweep.csv"), HasSubstr("leg_clearance_min_m"));
  EXPECT_TRUE(std::filesystem::exists(out / "push_margins.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "push_sweep.csv"));
}

}  // namespace
TEST(Stabilized, TheZmpStaysInTheSupportPolygonWhileTheStepCanTakeTheRest) {
  // stabilizer.clamp_zmp=while_stepping (the default): while the swing foot's move, within its
  // limits, can carry the rest of the DCM error, the CoM acceleration comes from the ZMP clamped to
  // the support polygon; otherwise (or with "never") from the unclamped one, and the QP turns the
  // excess into angular momentum (the body rolls over the stance foot's edge).
  auto zmp_off_sole = [](const GraphRun& g, double t0, double t1) {  // the largest |y| of ZMP − right sole
    const Columns ref = read_csv((g.log / "stabilizer.com_ref.csv").string());
    const Columns sup = read_csv((g.log / "planner.support.csv").string());
    const double w2 = 9.81 / summary_number(g.summary, "lipm_com_height_m");
    double most = 0;
    for (size_t i = 0; i < ref.at("time").size(); ++i) {
      const double t = ref.at("time")[i];
      if (t < t0 || t > t1) continue;
      EXPECT_EQ(sup.at("left_support")[i], 0) << t;  // the left foot swings, the right one stands
      most = std::max(most, std::fabs(ref.at("com_y")[i] - ref.at("acc_y")[i] / w2 + 0.09));
    }
    return most;
  };
  // 12 N·s to the left in the left foot's swing (step 2, t = 2.68 s): the move stays within its
  // limits; over the swing after the push, before the freeze, the commanded ZMP c − c̈/ω² is on
  // the right sole (within its half width, 5 cm) with the clamp, off it without.
  const std::string small = "--set sim.push.force=0,120,0 --set sim.push.start=2.68 --set sim.push.duration=0.1";
  GraphRun g = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "clamp_small", small, true);
  ASSERT_EQ(g.r.exit_code, 0) << g.r.err;
  EXPECT_THAT(g.summary, HasSubstr("\"success\": true"));
  EXPECT_LE(zmp_off_sole(g, 2.69, 2.90), 0.05);
  GraphRun n = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "clamp_small_never",
                         small + " --set stabilizer.clamp_zmp=never", true);
  ASSERT_EQ(n.r.exit_code, 0) << n.r.err;
  EXPECT_GT(zmp_off_sole(n, 2.69, 2.90), 0.06);
  // 23 N·s early in the same swing (t = 2.435 s): the robot steps out of it with the clamp and falls
  // without (the margins at this cell: ~26 and ~20 N·s; README "DCM stabiliser").
  const std::string big = "--set sim.push.force=0,230,0 --set sim.push.start=2.435 --set sim.push.duration=0.1";
  GraphRun b = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "clamp_big", big, false);
  ASSERT_EQ(b.r.exit_code, 0) << b.r.err;
  EXPECT_THAT(b.summary, HasSubstr("\"success\": true"));
  GraphRun bn = run_graph(kRoot, kHost, "configs/graphs/walk_stabilized.xml", "clamp_big_never",
                          big + " --set stabilizer.clamp_zmp=never", false);
  ASSERT_EQ(bn.r.exit_code, 0) << bn.r.err;
  EXPECT_THAT(bn.summary, HasSubstr("\"fell\": true"));
  std::printf("ZMP off the stance sole at 12 N·s: %.3f m with the clamp, %.3f m without\n", zmp_off_sole(g, 2.69, 2.90),
              zmp_off_sole(n, 2.69, 2.90));
}

TEST(Stabilized, APushSweepWhoseRunsCrashSaysSoRatherThanFalls) {
  // A trial that did not run (here a build whose wbc_host dies of SIGSEGV) is no fall: the cell
  // says "run error" (not "falls unpushed" or a margin from half a bisection) and the sweep exits 1.
  const auto dir = temp_dir("push_crash");
  write_file(dir / "wbc_host", "#!/bin/sh\n[ \"$1\" = --version ] && exec " + kHost + " --version\nkill -SEGV $$\n");
  std::filesystem::permissions(dir / "wbc_host", std::filesystem::perms::owner_all);
  RunResult r = run_command("cd " + kRoot + " && /usr/bin/python3 tools/sweep.py --pushes --controllers stabilized "
                            "--push-directions 0,90 --push-phases 0.2 --jobs 2 --host " + (dir / "wbc_host").string() +
                            " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string md = read_file(dir / "out" / "push_margins.md");
  EXPECT_THAT(md, HasSubstr("| 0 | run error |"));
  EXPECT_THAT(md, HasSubstr("| 90 | run error |"));
  EXPECT_THAT(md, Not(HasSubstr("falls unpushed")));
  EXPECT_THAT(r.err, HasSubstr("crashed: SIGSEGV"));
}

}  // namespace wbc::test
