// The legs' clearance (wbc/model/leg_clearance.hpp) against an independent computation: the
// segment distance against dense sampling, and the legs' shapes placed by MuJoCo's own kinematics
// of the robot file, their distance sampled.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>

#include "wbc/model/leg_clearance.hpp"

using namespace wbc;

namespace {

const std::string kRobot = WBC_TEST_CONFIG_DIR "/robots/humanoid28.xml";

double sampled_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector3d p = p0 + (p1 - p0) * (double(i) / n);
    for (int j = 0; j <= n; ++j) best = std::min(best, (p - (q0 + (q1 - q0) * (double(j) / n))).norm());
  }
  return best;
}

TEST(LegClearance, SegmentDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto point = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  for (int k = 0; k < 300; ++k) {
    Eigen::Vector3d p0 = point(), p1 = point(), q0 = point(), q1 = point();
    if (k % 5 == 1) q1 = q0 + (p1 - p0) * 0.7;  // parallel
    if (k % 5 == 2) p1 = p0;                    // a point and a segment
    if (k % 5 == 3) q1 = q0;
    if (k % 5 == 4) q0 = p0 + (p1 - p0) * 0.3 + Eigen::Vector3d(0, 0, 0.01), q1 = q0 + Eigen::Vector3d(0.2, 0.5, 0);
    const double ours = segment_distance(p0, p1, q0, q1);
    const double ref = sampled_distance(p0, p1, q0, q1, 600);
    // Sampling finds a distance no smaller than the true one, and within half a step of it.
    EXPECT_LE(ours, ref + 1e-12) << k;
    EXPECT_GE(ours, ref - 0.006) << k;
  }
  EXPECT_DOUBLE_EQ(segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}), 0.0);  // crossing
  EXPECT_DOUBLE_EQ(segment_distance({0, 0, 0}, {1, 0, 0}, {2, 0, 1}, {3, 0, 1}), std::sqrt(2.0));
}

class LegClearanceVsMujoco : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000];
    mj = mj_loadXML(kRobot.c_str(), nullptr, err, sizeof err);
    ASSERT_NE(mj, nullptr) << err;
    md = mj_makeData(mj);
    desc = load_robot_description(kRobot);
    model = build_model(desc);
  }
  void TearDown() override {
    mj_deleteData(md);
    mj_deleteModel(mj);
  }
  // The legs' capsules and boxes as MuJoCo places them, and their least distance by sampling.
  double reference(const Eigen::VectorXd& q) {
    for (int i = 0; i < mj->nq; ++i) md->qpos[i] = q[i];
    mj_kinematics(mj, md);
    struct Seg {
      Eigen::Vector3d a, b;
      double r;
    };
    std::vector<Seg> leg[2];
    for (int g = 0; g < mj->ngeom; ++g) {
      const int t = mj->geom_type[g];
      if (t != mjGEOM_CAPSULE && t != mjGEOM_BOX) continue;
      int side = -1;  // below which hip
      for (int b = mj->geom_bodyid[g]; b > 0; b = mj->body_parentid[b]) {
        const char* name = mj_id2name(mj, mjOBJ_BODY, b);
        if (std::string(name) == "left_hip_yaw_link") side = 0;
        if (std::string(name) == "right_hip_yaw_link") side = 1;
      }
      if (side < 0) continue;
      const Eigen::Vector3d c(md->geom_xpos[3 * g], md->geom_xpos[3 * g + 1], md->geom_xpos[3 * g + 2]);
      Eigen::Matrix3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = md->geom_xmat[9 * g + i];
      const double* s = mj->geom_size + 3 * g;
      if (t == mjGEOM_CAPSULE) {
        leg[side].push_back({c - R.col(2) * s[1], c + R.col(2) * s[1], s[0]});
      } else {
        int i = 0;
        for (int k = 1; k < 3; ++k)
          if (s[k] > s[i]) i = k;
        const double r = std::max(s[(i + 1) % 3], s[(i + 2) % 3]), half = std::max(s[i] - r, 0.0);
        leg[side].push_back({c - R.col(i) * half, c + R.col(i) * half, r});
      }
    }
    EXPECT_EQ(leg[0].size(), 4u);  // thigh, shank, foot, sole plate
    EXPECT_EQ(leg[1].size(), 4u);
    double best = 1e300;
    for (const Seg& l : leg[0])
      for (const Seg& r : leg[1]) best = std::min(best, sampled_distance(l.a, l.b, r.a, r.b, 400) - l.r - r.r);
    return best;
  }
  double ours(const Eigen::VectorXd& q) {
    Data d(model);
    forward_kinematics(model, d, q);
    return leg_clearance(d, leg_shapes(model));
  }
  mjModel* mj = nullptr;
  mjData* md = nullptr;
  RobotDescription desc;
  Model model;
};

TEST_F(LegClearanceVsMujoco, StandingCrossedAndRandomLegs) {
  const LegShapes shapes = leg_shapes(model);
  ASSERT_EQ(shapes.leg[0].size(), 4u);
  ASSERT_EQ(shapes.leg[1].size(), 4u);
  Eigen::VectorXd q = desc.q_stand;
  const double stand = ours(q);
  EXPECT_NEAR(stand, reference(q), 1e-3);
  EXPECT_GT(stand, 0.04);  // the feet 0.18 m apart, 0.12 m wide
  // Legs crossed: each hip rolled toward the other leg as far as it goes.
  q[desc.joints[desc.joint_id("left_hip_roll")].qadr] = -0.5;
  q[desc.joints[desc.joint_id("right_hip_roll")].qadr] = 0.5;
  EXPECT_NEAR(ours(q), reference(q), 1e-3);
  EXPECT_LT(ours(q), 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 20; ++k) {
    q = desc.q_stand;
    for (const auto& j : desc.joints) q[j.qadr] = j.lower + u(rng) * (j.upper - j.lower);
    EXPECT_NEAR(ours(q), reference(q), 1e-3) << k;
  }
}

}  // namespace
