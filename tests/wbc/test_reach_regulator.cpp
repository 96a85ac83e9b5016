// The reach regulator alone, ticked by hand: a support knee near straight lowers the CoM
// reference smoothly, knees bent again bring it back, a walk whose knees stay bent is passed
// through bit for bit, and bad parameters are refused.
#include <cmath>
#include <cstring>

#include "support/component_harness.hpp"
#include "support/counting_new.hpp"
#include "support/standing_state.hpp"
#include "support/test_util.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/parameter.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;

struct ReachRig : ComponentHarness {
  RobotDescription robot = load_robot_description(kRoot + "/configs/robots/humanoid28.xml");
  RobotState state;
  Support support;  // valid: the plan's support phases
  CentroidalReference plan;
  int knee[2] = {robot.joint_id("left_knee"), robot.joint_id("right_knee")};
  explicit ReachRig(std::initializer_list<std::pair<const char*, const char*>> set = {})
      : ComponentHarness("ReachRegulator", WBC_TEST_PLUGIN_DIR) {
    EXPECT_EQ(ComponentHarness::set("robot", kRoot + "/configs/robots/humanoid28.xml"), "");
    for (const auto& [name, value] : set) EXPECT_EQ(ComponentHarness::set(name, value), "");
    state = standing_state(robot);
    support.valid = true;
    plan.valid = true;
    plan.com = {0.1, 0.02, 0.87};
    plan.com_vel = {0.3, -0.05, 0.01};
    plan.com_acc = {0.5, 0.2, -0.1};
    wire("state", &state);
    wire("support", &support);
    wire("plan_com", &plan);
    component->configure();
    component->start();
  }
  // Both feet in support, the left knee bent `bend` from straight (the trailing leg), the right 0.3.
  void double_support(double bend) {
    support.phase = SupportPhase::Double;
    support.in_support = {true, true};
    state.q[knee[0]] = robot.joints[knee[0]].lower + bend;
    state.q[knee[1]] = robot.joints[knee[1]].lower + 0.3;
  }
  const CentroidalReference& out() const { return output<CentroidalReference>("com_ref"); }
  double lowering() const { return plan.com[2] - out().com[2]; }
};

bool same_bits(const CentroidalReference& a, const CentroidalReference& b) {
  return a.valid == b.valid && std::memcmp(a.com.data(), b.com.data(), sizeof a.com) == 0 &&
         std::memcmp(a.com_vel.data(), b.com_vel.data(), sizeof a.com_vel) == 0 &&
         std::memcmp(a.com_acc.data(), b.com_acc.data(), sizeof a.com_acc) == 0 && a.heading == b.heading;
}

}  // namespace

TEST(ReachRegulator, BentSupportKneesPassThePlanThroughBitForBit) {
  ReachRig rig;
  for (int i = 0; i < 3000; ++i) {
    rig.double_support(0.12 + 0.3 * (1 + std::sin(0.01 * i)));  // never below knee_min (0.12)
    rig.tick();
    ASSERT_TRUE(same_bits(rig.out(), rig.plan)) << i;
  }
}

TEST(ReachRegulator, ANearlyStraightSupportKneeLowersTheCoMSmoothlyAndKneesBentAgainBringItBack) {
  ReachRig rig;
  const double dt = 1e-3;
  double z_prev = rig.out().com[2], vz_prev = 0;
  // 0.4 s of double support with the trailing knee 0.03 rad from straight: the lowering grows at
  // lower_rate × 0.75.
  double max_jump = 0, max_vz_err = 0, max_az_err = 0;
  auto tick_and_check = [&](int i) {
    rig.tick();
    const CentroidalReference& o = rig.out();
    EXPECT_EQ(o.com[0], rig.plan.com[0]);  // only the height changes
    EXPECT_EQ(o.com_vel[1], rig.plan.com_vel[1]);
    if (i > 0) {
      // The height, its rate and acceleration are one consistent trajectory: the tick's change of
      // the lowering is its rate × dt, the change of the rate its acceleration × dt.
      const double rate = o.com_vel[2] - rig.plan.com_vel[2], acc = o.com_acc[2] - rig.plan.com_acc[2];
      max_vz_err = std::max(max_vz_err, std::fabs((o.com[2] - z_prev) / dt - rate));
      max_az_err = std::max(max_az_err, std::fabs((rate - vz_prev) / dt - acc));
      max_jump = std::max(max_jump, std::fabs(o.com[2] - z_prev));
    }
    z_prev = o.com[2];
    vz_prev = o.com_vel[2] - rig.plan.com_vel[2];
  };
  int i = 0;
  for (; i < 400; ++i) {
    rig.double_support(0.03);
    tick_and_check(i);
  }
  const double after_push = rig.lowering();
  // 1.0 m/s × 0.75 × 0.4 s = 30 cm asked, limited to max_lowering (6 cm, reached at 0.08 s), the
  // height following through the 10 rad/s filter: 1 − (1 + ω t) e^(−ω t) of it 0.32 s later, 5.2 cm.
  EXPECT_GT(after_push, 0.050);
  EXPECT_LT(after_push, 0.055);
  // The knee bends to 0.2 rad (between knee_min and knee_release): the lowering stays.
  for (; i < 3000; ++i) {
    rig.double_support(0.2);
    tick_and_check(i);
  }
  EXPECT_NEAR(rig.lowering(), 0.06, 1e-3) << "held at max_lowering";
  // Bent more than knee_release (0.25): after release_time (1.5 s) it goes back at raise_rate.
  for (; i < 4400; ++i) {
    rig.double_support(0.4);
    tick_and_check(i);
  }
  EXPECT_NEAR(rig.lowering(), 0.06, 1e-3) << "not before release_time";
  for (; i < 12000; ++i) {
    rig.double_support(0.4);
    tick_and_check(i);
  }
  EXPECT_LT(rig.lowering(), 1e-4) << "back at the plan's height after 6 s at 0.01 m/s";
  EXPECT_GE(rig.lowering(), 0.0);
  // The plan's vertical rate and acceleration are carried with the lowering's own.
  EXPECT_LT(max_vz_err, 1e-9);
  EXPECT_LT(max_az_err, 1e-6);
  // No step in the height: no faster than the critically damped filter answering a step of the
  // whole max_lowering at once, max_lowering ω / e (0.22 m/s), the fastest any lower_rate gives.
  EXPECT_LT(max_jump, 0.06 * 10.0 / std::exp(1.0) * dt) << "no step in the height";
}

TEST(ReachRegulator, OnlyDoubleSupportIsWatchedAndNothingIsAllocated) {
  // In single support a straight knee is the stance leg letting the swing foot reach down (a step
  // down, a foot seeking the ground): lowering the CoM there folds the trunk, it does not bend a
  // straight knee. The reach a long stride lacks shows in double support, in the trailing leg.
  ReachRig rig;
  rig.support.phase = SupportPhase::RightSupport;
  rig.support.in_support = {false, true};
  rig.state.q[rig.knee[0]] = rig.robot.joints[rig.knee[0]].lower + 0.3;  // swing knee
  rig.state.q[rig.knee[1]] = rig.robot.joints[rig.knee[1]].lower;        // stance knee straight
  g_allocs = 0;
  g_count_allocs = true;
  for (int i = 0; i < 500; ++i) rig.tick();
  const bool passed = same_bits(rig.out(), rig.plan);
  rig.support.phase = SupportPhase::Double;
  rig.support.in_support = {true, true};  // double support: the straight right knee is watched now
  for (int i = 0; i < 500; ++i) rig.tick();
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_TRUE(passed);
  EXPECT_GT(rig.lowering(), 0.01);
  // ds_only=false watches single support too.
  ReachRig all({{"ds_only", "false"}});
  all.support.phase = SupportPhase::RightSupport;
  all.support.in_support = {false, true};
  all.state.q[all.knee[1]] = all.robot.joints[all.knee[1]].lower;
  for (int i = 0; i < 500; ++i) all.tick();
  EXPECT_GT(all.lowering(), 0.01);
}

TEST(ReachRegulator, BadParametersAreRefusedWithTheirName) {
  const auto refused = [](std::initializer_list<std::pair<const char*, const char*>> set, const char* param,
                          const char* message) {
    try {
      ReachRig rig(set);
      ADD_FAILURE() << "no error for " << param;
    } catch (const ParamError& e) {
      EXPECT_EQ(e.param(), param);
      EXPECT_STREQ(e.what(), message);
    }
  };
  refused({{"knees", "left_knee,right_kne"}}, "knees",
          "'right_kne' is not a joint of the robot with a lower limit (expected LEFT,RIGHT)");
  refused({{"knee_min", "0.3"}, {"knee_release", "0.2"}}, "knee_release", "must be larger than knee_min (0.3 rad)");
}
