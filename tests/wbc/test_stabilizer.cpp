// The DCM stabiliser (plugins/dcm_stabilizer, configs/graphs/walk_stabilized.xml; issue #17): its
// support polygon, a nominal walk it leaves on its plan, a push it steps out of, the paper's box
// with it in the graph, and the push sweep of tools/sweep.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/test_util.hpp"
#include "support/walk_log.hpp"
#include "support_polygon.hpp"

namespace wbc::test {
namespace {

using ::testing::HasSubstr;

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

TEST(Stabilized, ThePushSweepReportsMarginsPerDirectionAndPhase) {
  const auto out = temp_dir("push_sweep");
  RunResult r = run_command("cd " + kRoot + " && /usr/bin/python3 tools/sweep.py --pushes --controllers stabilized "
                            "--push-directions 0,90 --push-phases 0.2 --push-max-impulse 40 --push-resolution 10 --jobs 2 "
                            "--out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_file(out / "push_margins.md");
  EXPECT_THAT(md, HasSubstr("**stabilized / mujoco**: worst"));
  EXPECT_THAT(md, HasSubstr("| 90 | "));
  EXPECT_TRUE(std::filesystem::exists(out / "push_margins.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "push_sweep.csv"));
}

}  // namespace
}  // namespace wbc::test
