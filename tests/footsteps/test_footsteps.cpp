// Footstep plan files and the checks a plan passes before it runs (footsteps/).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "footstep_check.hpp"
#include "footstep_file.hpp"
#include "straight_line.hpp"
#include "support/test_util.hpp"
#include "wbc/error.hpp"

namespace wbc::test {
namespace {

using ::testing::HasSubstr;

const std::string kRoot = WBC_TEST_SOURCE_DIR;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string plan_file(const std::string& name, const std::string& body) {
  const auto p = temp_dir("footsteps") / (name + ".xml");
  write_file(p, body);
  return p.string();
}

std::string load_error(const std::string& body) {
  const std::string path = plan_file("bad", body);
  try {
    load_footstep_file(path, 0.7, 0.14);
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    return msg.rfind(path, 0) == 0 ? "FILE" + msg.substr(path.size()) : msg;
  }
  return "no error";
}

TEST(FootstepFile, ReadsStepsWithTheirDefaults) {
  const std::string path = plan_file("ok", R"(<footsteps>
  <step foot="left" x="0.3" y="0.09"/>
  <step foot="right" x="0.6" y="-0.09" z="0.05" yaw_deg="10" step_time="0.9" double_support_time="0.2"/>
</footsteps>)");
  const auto plan = load_footstep_file(path, 0.7, 0.14);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].foot, 0);
  EXPECT_EQ(plan[0].pos, Eigen::Vector3d(0.3, 0.09, 0));
  EXPECT_EQ(plan[0].yaw, 0);
  EXPECT_EQ(plan[0].step_time, 0.7);
  EXPECT_EQ(plan[0].double_support_time, 0.14);
  EXPECT_EQ(plan[0].line, 2);
  EXPECT_EQ(plan[1].foot, 1);
  EXPECT_EQ(plan[1].pos, Eigen::Vector3d(0.6, -0.09, 0.05));
  EXPECT_NEAR(plan[1].yaw, 10 * kDeg, 1e-15);
  EXPECT_EQ(plan[1].step_time, 0.9);
  EXPECT_EQ(plan[1].double_support_time, 0.2);
  EXPECT_EQ(plan[1].line, 3);
}

TEST(FootstepFile, EveryMistakeIsOneLineNamingFileAndLine) {
  EXPECT_EQ(load_error("<footsteps>\n<step foot=\"left\" x=\"1\" y=\"0\">\n</footsteps>"),
            "FILE:2: malformed XML: mismatched element (XMLElement name=step)");
  EXPECT_EQ(load_error("<plan>\n</plan>"), "FILE:1: root element must be <footsteps>");
  EXPECT_EQ(load_error("<footsteps>\n</footsteps>"), "FILE:1: <footsteps> has no <step>");
  EXPECT_EQ(load_error("<footsteps>\n  <stp foot=\"left\" x=\"1\" y=\"0\"/>\n</footsteps>"),
            "FILE:2: unknown element <stp> (allowed: step)");
  EXPECT_EQ(load_error("<footsteps>\n  <step x=\"1\" y=\"0\"/>\n</footsteps>"),
            "FILE:2: <step> needs attribute 'foot' (left or right)");
  EXPECT_EQ(load_error("<footsteps>\n  <step foot=\"middle\" x=\"1\" y=\"0\"/>\n</footsteps>"),
            "FILE:2: <step> foot must be left or right, got 'middle'");
  EXPECT_EQ(load_error("<footsteps>\n\n  <step foot=\"left\" y=\"0\"/>\n</footsteps>"), "FILE:3: <step> needs attribute 'x'");
  EXPECT_EQ(load_error("<footsteps>\n  <step foot=\"left\" x=\"1\" y=\"0\" yaw=\"3\"/>\n</footsteps>"),
            "FILE:2: <step> has no attribute 'yaw' (attributes: foot, x, y, z, yaw_deg, step_time, double_support_time)");
  EXPECT_EQ(load_error("<footsteps>\n  <step foot=\"left\" x=\"1m\" y=\"0\"/>\n</footsteps>"),
            "FILE:2: <step> x expects a number, got '1m'");
  EXPECT_EQ(load_error("<footsteps>\n  <step foot=\"left\" x=\"1\" y=\"0\" step_time=\"0.1\"/>\n</footsteps>"),
            "FILE:2: <step> step_time = 0.1 is out of range [0.2, 5] s");
  EXPECT_EQ(load_error("<footsteps>\n  <step foot=\"left\" x=\"1\" y=\"0\" step_time=\"0.4\" double_support_time=\"0.5\"/>\n</footsteps>"),
            "FILE:2: <step> double_support_time (0.5 s) must be shorter than its step_time (0.4 s)");
  {  // the planner's double support against a step's own step_time
    const std::string path = plan_file("ds", "<footsteps>\n  <step foot=\"left\" x=\"1\" y=\"0\" step_time=\"0.3\"/>\n</footsteps>");
    try {
      load_footstep_file(path, 0.7, 0.35);
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), path + ":2: <step> double_support_time (0.35 s) must be shorter than its "
                                              "step_time (0.3 s) (double_support_time is the planner's)");
    }
  }
  EXPECT_THAT(load_error("<footsteps>\n  <step foot=\"left\" x=\"nan\" y=\"0\"/>\n</footsteps>"),
              HasSubstr("FILE:2: <step> x expects a number"));
  try {
    load_footstep_file("/nonexistent/plan.xml", 0.7, 0.14);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "footstep file '/nonexistent/plan.xml' not found");
  }
}

// The robot's standing feet (sole centres of configs/robots/humanoid28.xml's keyframe).
void standing(Footstep start[2]) {
  start[0].pos = {0.03, 0.09, 0};
  start[1].pos = {0.03, -0.09, 0};
}

std::string check_error(const std::vector<Footstep>& plan) {
  Footstep start[2];
  standing(start);
  try {
    check_footsteps(plan, start, FootstepLimits{}, "plan.xml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

Footstep step(int foot, double x, double y, double z = 0, double yaw_deg = 0, int line = 0) {
  Footstep s;
  s.foot = foot;
  s.pos = {x, y, z};
  s.yaw = yaw_deg * kDeg;
  s.line = line;
  return s;
}

TEST(FootstepCheck, EachRuleNamesTheStepItsFootAndItsLine) {
  EXPECT_EQ(check_error({step(0, 0.3, 0.09, 0, 0, 4), step(1, 0.6, -0.09, 0, 0, 5)}), "no error");
  EXPECT_EQ(check_error({step(0, 0.3, 0.09, 0, 0, 4), step(0, 0.6, 0.09, 0, 0, 5)}),
            "plan.xml:5: step 2 (left): the left foot steps twice in a row without the right foot");
  EXPECT_EQ(check_error({step(1, 0.03, -0.09, 0, -50, 7)}),
            "plan.xml:7: step 1 (right): the foot turns 50° in one step (limit 45°)");
  EXPECT_EQ(check_error({step(0, 0.0, 0.09, 0, 40, 2), step(1, 0.03, -0.12, 0, -10, 3)}),
            "plan.xml:3: step 2 (right): the feet would be 50° apart in yaw (limit 45°)");
  EXPECT_EQ(check_error({step(0, 0.3, 0.09, 0.25, 0, 9)}),
            "plan.xml:9: step 1 (left): the foot would be 25 cm above the right foot (limit 20 cm)");
  EXPECT_EQ(check_error({step(0, 0.3, 0.09, -0.21, 0, 9)}),
            "plan.xml:9: step 1 (left): the foot would be 21 cm below the right foot (limit 20 cm)");
  EXPECT_EQ(check_error({step(0, 0.7, 0.09, 0, 0, 3)}),
            "plan.xml:3: step 1 (left): beyond the leg's reach: 69.4 cm from the right foot (limit 60 cm)");
  EXPECT_EQ(check_error({step(0, 0.3, -0.2, 0, 0, 3)}),
            "plan.xml:3: step 1 (left): the feet cross: the left foot lands 11 cm to the right of the right foot");
  EXPECT_EQ(check_error({step(1, 0.3, 0.2, 0, 0, 3)}),
            "plan.xml:3: step 1 (right): the feet cross: the right foot lands 11 cm to the left of the left foot");
  EXPECT_EQ(check_error({step(0, 0.03, -0.02, 0, 0, 6)}),
            "plan.xml:6: step 1 (left): the footprints overlap (at least 1 cm needed)");
  EXPECT_EQ(check_error({step(0, 0.03, 0.015, 0, 0, 6)}),
            "plan.xml:6: step 1 (left): the footprints are 0.5 cm apart (at least 1 cm needed)");
  // A foot turned in, its toe towards the other foot's: beside it but their corners collide.
  EXPECT_EQ(check_error({step(0, 0.03, 0.06, 0, 0, 6)}), "no error");
  EXPECT_EQ(check_error({step(0, 0.03, 0.06, 0, -40, 6)}),
            "plan.xml:6: step 1 (left): the footprints overlap (at least 1 cm needed)");
  // Yaws wrap: 350° after 0° is a 10° turn.
  EXPECT_EQ(check_error({step(1, 0.3, -0.09, 0, 350, 2), step(0, 0.5, 0.09, 0, -10, 3)}), "no error");
  // The checks follow the plan: the second step is checked against where the first put its foot.
  EXPECT_EQ(check_error({step(0, 0.5, 0.09, 0, 0, 2), step(1, 1.2, -0.09, 0, 0, 3)}),
            "plan.xml:3: step 2 (right): beyond the leg's reach: 72.3 cm from the left foot (limit 60 cm)");
}

TEST(FootstepCheck, FootprintGapIsTheSeparationOfTheSoles) {
  FootstepLimits l;  // 0.2 x 0.1 m soles
  EXPECT_NEAR(footprint_gap(step(0, 0, 0.09), step(1, 0, -0.09), l), 0.08, 1e-12);
  EXPECT_NEAR(footprint_gap(step(0, 0.3, 0), step(1, 0, 0), l), 0.1, 1e-12);
  EXPECT_NEAR(footprint_gap(step(0, 0, 0.05), step(1, 0, 0), l), -0.05, 1e-12);
  // Turned 90°, the first sole is 0.1 wide along x: 0.3 − 0.05 − 0.1 apart.
  EXPECT_NEAR(footprint_gap(step(0, 0.3, 0, 0, 90), step(1, 0, 0), l), 0.15, 1e-12);
}

TEST(FootstepCheck, TheShippedPlansPass) {
  Footstep start[2];
  standing(start);
  for (const char* name : {"turn90", "square", "side_steps", "backwards", "curve", "stairs"}) {
    const std::string path = kRoot + "/configs/footsteps/" + name + ".xml";
    const auto plan = load_footstep_file(path, 0.7, 0.14);
    EXPECT_NO_THROW(check_footsteps(plan, start, FootstepLimits{}, path)) << name;
  }
}

TEST(StraightLine, StepsAlongXClosingBesideTheOtherFoot) {
  Footstep start[2];
  standing(start);
  start[0].yaw = 0.01;
  const auto plan = straight_line_footsteps(start, 4, 0.3, 1, 0.0, 0.8, 0.1);
  ASSERT_EQ(plan.size(), 4u);
  const double x[] = {0.33, 0.63, 0.93, 0.93};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(plan[k].foot, (1 + k) % 2) << k;
    EXPECT_NEAR(plan[k].pos.x(), x[k], 1e-12) << k;
    EXPECT_EQ(plan[k].pos.y(), plan[k].foot == 0 ? 0.09 : -0.09) << k;
    EXPECT_EQ(plan[k].yaw, plan[k].foot == 0 ? 0.01 : 0.0) << k;  // each foot keeps its yaw
    EXPECT_EQ(plan[k].step_time, 0.8);
    EXPECT_EQ(plan[k].double_support_time, 0.1);
  }
  EXPECT_NO_THROW(check_footsteps(plan, start, FootstepLimits{}, "line"));
}

}  // namespace
}  // namespace wbc::test
