// The contact estimator alone (the real plugin, its state wired by hand): a foot hanging still
// has no contact wrench although its F/T reads its weight; a ground force under the sole comes
// back as itself at the sole centre; the contact flag needs `confirm_ticks` samples over the
// thresholds and as many under them to end; the centre of pressure is where the force acts, kept on
// the sole.
#include <gtest/gtest.h>

#include "support/component_harness.hpp"
#include "support/standing_state.hpp"
#include "wbc/data_path.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/robot_state.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

struct Estimator : ComponentHarness {
  RobotState state;
  Model model = build_model(load_robot_description(find_data_file("configs/robots/humanoid28.xml")));
  Data data{model};
  Estimator() : ComponentHarness("ContactEstimator", WBC_TEST_PLUGIN_DIR) {
    wire("state", &state);
    const RobotDescription& r = model.description;
    state = test::standing_state(r);
    forward_kinematics(model, data, r.q_stand);
    component->configure();
    component->start();
  }
  // The F/T reading (sensor frame, the foot's push on the leg) of foot k hanging still with a
  // ground force f (world) applied at the sole centre, or `at` (world) from it.
  void hang(int k, const Eigen::Vector3d& f, const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
    const RobotDescription& r = model.description;
    const FootDesc& foot = r.feet[k];
    const FrameRef ft = model.frame(r.sites[foot.ft_site].name), sole = model.frame(r.sites[foot.sole_site].name);
    const FrameRef com{foot.body, r.bodies[foot.body].com, Eigen::Matrix3d::Identity()};
    const Eigen::Vector3d s = frame_position(model, data, ft), c = frame_position(model, data, com),
                          p = frame_position(model, data, sole);
    const Eigen::Vector3d weight = r.bodies[foot.body].mass * model.gravity;
    // The leg holds the foot against its weight and f: the foot pushes on the leg with both.
    const Eigen::Vector3d F = weight + f, T = (c - s).cross(weight) + (p + at - s).cross(f);
    const Eigen::Matrix3d Rs = frame_rotation(model, data, ft);
    const Eigen::Vector3d Fs = Rs.transpose() * F, Ts = Rs.transpose() * T;
    for (int i = 0; i < 3; ++i) {
      state.foot_wrench[k].force[i] = Fs[i];
      state.foot_wrench[k].torque[i] = Ts[i];
    }
  }
  const ContactWrenches& out() const { return output<ContactWrenches>("contact"); }
};

}  // namespace

TEST(ContactEstimator, AHangingFootHasNoContactWrench) {
  Estimator e;
  for (int k = 0; k < 2; ++k) e.hang(k, Eigen::Vector3d::Zero());
  // The raw sensor reads the foot's weight (about 9 N) and its torque about the sensor.
  EXPECT_LT(e.state.foot_wrench[0].force[2], -8.0);
  for (int i = 0; i < 5; ++i) e.tick();
  ASSERT_TRUE(e.out().valid);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(e.out().foot[k].force[i], 0, 1e-9) << k << i;
      EXPECT_NEAR(e.out().foot[k].torque[i], 0, 1e-9) << k << i;
    }
    EXPECT_FALSE(e.out().foot[k].contact);
  }
}

TEST(ContactEstimator, AGroundForceUnderTheSoleComesBackAtTheSoleCentre) {
  Estimator e;
  e.hang(0, Eigen::Vector3d::Zero());
  e.hang(1, Eigen::Vector3d(5, -3, 100));
  e.tick();
  const FootContactEstimate& r = e.out().foot[1];
  // The sole is level at the stand keyframe: the sole frame is world-aligned but for its yaw.
  EXPECT_NEAR(r.force[2], 100, 1e-6);
  EXPECT_NEAR(std::hypot(r.force[0], r.force[1]), std::hypot(5, 3), 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.torque[i], 0, 1e-6) << i;
  EXPECT_FALSE(r.contact);  // one sample over the threshold is not yet a contact
  e.tick();
  EXPECT_TRUE(e.out().foot[1].contact);
  EXPECT_FALSE(e.out().foot[0].contact);
  // One sample under the threshold does not end it; two do.
  e.hang(1, Eigen::Vector3d::Zero());
  e.tick();
  EXPECT_TRUE(e.out().foot[1].contact);
  e.tick();
  EXPECT_FALSE(e.out().foot[1].contact);
}

TEST(ContactEstimator, ATorqueAboutTheSoleIsAContactToo) {
  Estimator e;
  // A pitch torque alone (the sensor frame is level at the stand keyframe), first under the
  // 3 N m threshold, then over it.
  e.hang(0, Eigen::Vector3d::Zero());
  e.hang(1, Eigen::Vector3d::Zero());
  e.state.foot_wrench[1].torque[1] += -2.5;
  for (int i = 0; i < 3; ++i) e.tick();
  EXPECT_FALSE(e.out().foot[1].contact);
  e.state.foot_wrench[1].torque[1] += -1.5;  // 4 N m
  for (int i = 0; i < 3; ++i) e.tick();
  EXPECT_TRUE(e.out().foot[1].contact);
  EXPECT_NEAR(std::fabs(e.out().foot[1].torque[1]), 4.0, 1e-6);
}

TEST(ContactEstimator, TheCentreOfPressureIsWhereTheGroundPushesKeptOnTheSole) {
  Estimator e;
  e.hang(0, Eigen::Vector3d::Zero());
  // 200 N up at 5 cm ahead of and 3 cm right of the sole centre (the footprint: the sole
  // corners' box, ±0.10 m along x and ±0.05 m across from the sole centre).
  e.hang(1, Eigen::Vector3d(0, 0, 200), Eigen::Vector3d(0.05, -0.03, 0));
  e.tick();
  const FootContactEstimate& r = e.out().foot[1];
  ASSERT_TRUE(r.cop_valid);
  EXPECT_NEAR(r.cop[0], 0.05, 1e-9);
  EXPECT_NEAR(r.cop[1], -0.03, 1e-9);
  EXPECT_NEAR(r.cop_inside(), 0.02, 1e-9);  // 2 cm from the right edge
  // Per border: back 15 cm, front 5, right 2, left 8.
  EXPECT_NEAR(r.cop_gap_lo[0], 0.15, 1e-9);
  EXPECT_NEAR(r.cop_gap_hi[0], 0.05, 1e-9);
  EXPECT_NEAR(r.cop_gap_lo[1], 0.02, 1e-9);
  EXPECT_NEAR(r.cop_gap_hi[1], 0.08, 1e-9);
  EXPECT_FALSE(e.out().foot[0].cop_valid);  // no force: no centre of pressure
  // Beyond the toe (a torque the sole cannot take from the ground alone): kept on its border.
  e.hang(1, Eigen::Vector3d(0, 0, 200), Eigen::Vector3d(0.2, 0.0, 0));
  e.tick();
  EXPECT_NEAR(e.out().foot[1].cop[0], 0.10, 1e-9);
  EXPECT_NEAR(e.out().foot[1].cop_inside(), -0.10, 1e-9);
  // Under the force threshold (10 N) there is none.
  e.hang(1, Eigen::Vector3d(0, 0, 8), Eigen::Vector3d(0.05, 0, 0));
  e.tick();
  EXPECT_FALSE(e.out().foot[1].cop_valid);
}
