// The controller's dynamics against MuJoCo's on 200 random states of humanoid28: M, bias,
// Jacobians and their drifts for both soles and the torso, CoM and its Jacobian, the centroidal
// momentum, and Ȧ_G v through the momentum balance of a robot in flight.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <random>

#include "wbc/model/model.hpp"

using namespace wbc;

namespace {

const std::string kRobot = WBC_TEST_CONFIG_DIR "/robots/humanoid28.xml";
constexpr double kRelTol = 1e-9;

double rel_err(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) {
  return (ours - ref).norm() / std::max(1.0, ref.norm());
}

class DynamicsVsMujoco : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char err[1000];
    mj = mj_loadXML(kRobot.c_str(), nullptr, err, sizeof err);
    ASSERT_NE(mj, nullptr) << err;
    desc = new RobotDescription(load_robot_description(kRobot));
    model = new Model(build_model(*desc));
  }
  static void TearDownTestSuite() {
    mj_deleteModel(mj);
    delete model;
    delete desc;
  }
  // A random state: base anywhere (well above any ground), any orientation, joints within
  // limits, velocities up to 2 m/s, 3 rad/s base, 5 rad/s joints.
  void random_state(std::mt19937_64& rng, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    std::uniform_real_distribution<double> u(-1, 1);
    q.resize(model->nq);
    v.resize(model->nv);
    q.head<3>() << 2 * u(rng), 2 * u(rng), 1 + u(rng);
    Eigen::Quaterniond quat(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    for (const auto& j : desc->joints) {
      double t = 0.5 * (u(rng) + 1);
      q[j.qadr] = j.lower + t * (j.upper - j.lower);
    }
    for (int k = 0; k < 3; ++k) v[k] = 2 * u(rng);
    for (int k = 3; k < 6; ++k) v[k] = 3 * u(rng);
    for (int k = 6; k < model->nv; ++k) v[k] = 5 * u(rng);
  }
  static mjModel* mj;
  static RobotDescription* desc;
  static Model* model;
};
mjModel* DynamicsVsMujoco::mj = nullptr;
RobotDescription* DynamicsVsMujoco::desc = nullptr;
Model* DynamicsVsMujoco::model = nullptr;

TEST_F(DynamicsVsMujoco, DescriptionMatchesThePaper) {
  EXPECT_EQ(model->nq, 29);
  EXPECT_EQ(model->nv, 28);
  EXPECT_EQ(desc->joints.size(), 22u);
  EXPECT_NEAR(desc->total_mass, 57.0, 1e-9);
  auto subtree_mass = [&](const std::string& root) {
    int r = desc->body_id(root);
    double s = 0;
    for (size_t b = 0; b < desc->bodies.size(); ++b) {
      int k = static_cast<int>(b);
      while (k > 0 && k != r) k = desc->bodies[k].parent;
      if (k == r) s += desc->bodies[b].mass;
    }
    return s;
  };
  EXPECT_NEAR(subtree_mass("left_hip_yaw_link"), 10.0, 1e-9);
  EXPECT_NEAR(subtree_mass("right_hip_yaw_link"), 10.0, 1e-9);
  EXPECT_NEAR(subtree_mass("left_shoulder_pitch_link"), 6.0, 1e-9);
  EXPECT_NEAR(subtree_mass("right_shoulder_pitch_link"), 6.0, 1e-9);
  for (const auto& f : desc->feet) EXPECT_EQ(f.contacts.size(), 4u);
  Data d(*model);
  forward_kinematics(*model, d, desc->q_stand);
  EXPECT_GT(d.com.z(), 0.75);
  EXPECT_LT(d.com.z(), 0.95);
  for (const auto& f : desc->feet)  // soles on the ground in the standing keyframe
    for (const auto& c : f.contacts)
      EXPECT_NEAR((d.x[f.body] + d.R[f.body] * c).z(), 0.0, 2e-4);
  // The backends' settings the file declares as <custom><numeric>, by name, as written.
  const NumericDesc* bullet = desc->numeric("bullet_contact");
  ASSERT_NE(bullet, nullptr);
  EXPECT_EQ(bullet->data, (std::vector<double>{0.0075, 1}));
  ASSERT_NE(desc->numeric("solreffriction"), nullptr);
  EXPECT_EQ(desc->numeric("solreffriction")->data, (std::vector<double>{0.00625, 1}));
  EXPECT_EQ(desc->numeric("no_such_numeric"), nullptr);
}

TEST_F(DynamicsVsMujoco, RandomStates) {
  std::unique_ptr<mjData, void (*)(mjData*)> md(mj_makeData(mj), mj_deleteData);
  Data d(*model);
  std::mt19937_64 rng(20261214);
  Eigen::VectorXd q, v;
  const char* site_names[] = {"left_sole", "right_sole", "torso_imu"};
  Matrix6Xd J(6, model->nv);
  Eigen::MatrixXd Mmj(model->nv, model->nv), jac(6, model->nv);
  double worst[8] = {0};
  for (int trial = 0; trial < 200; ++trial) {
    random_state(rng, q, v);
    mju_copy(md->qpos, q.data(), model->nq);
    mju_copy(md->qvel, v.data(), model->nv);
    mju_zero(md->qfrc_applied, model->nv);
    mj_forward(mj, md.get());
    ASSERT_EQ(md->ncon, 0);
    compute_all(*model, d, q, v);

    // Mass matrix (with armature) and bias forces.
    mj_fullM(mj, Mmj.data(), md->qM);  // symmetric: row/column order does not matter
    worst[0] = std::max(worst[0], rel_err(d.M, Mmj));
    worst[1] = std::max(worst[1], rel_err(d.bias, Eigen::Map<Eigen::VectorXd>(md->qfrc_bias, model->nv)));

    // CoM and momentum: MuJoCo's subtree CoM, linear velocity and angular momentum of the root.
    mj_subtreeVel(mj, md.get());
    Eigen::Vector3d com_mj(md->subtree_com + 3), linvel_mj(md->subtree_linvel + 3),
        angmom_mj(md->subtree_angmom + 3);
    worst[2] = std::max(worst[2], rel_err(d.com, com_mj));
    Vector6d h_mj;
    h_mj << model->total_mass * linvel_mj, angmom_mj;
    worst[3] = std::max(worst[3], rel_err(d.hg, h_mj));
    worst[3] = std::max(worst[3], rel_err(d.Ag * v, h_mj));
    Eigen::MatrixXd jcom(3, model->nv);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jc_mj(3, model->nv);
    mj_jacSubtreeCom(mj, md.get(), jc_mj.data(), 1);
    com_jacobian(*model, d, jcom);
    worst[4] = std::max(worst[4], rel_err(jcom, jc_mj));

    // Frame Jacobians (linear rows first) at the soles and the torso.
    for (const char* name : site_names) {
      FrameRef f = model->frame(name);
      int sid = mj_name2id(mj, mjOBJ_SITE, name);
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jp(3, model->nv), jr(3, model->nv);
      mj_jacSite(mj, md.get(), jp.data(), jr.data(), sid);
      jac << jp, jr;
      frame_jacobian(*model, d, f, J);
      worst[5] = std::max(worst[5], rel_err(J, jac));
      worst[6] = std::max(worst[6], rel_err(frame_position(*model, d, f),
                                            Eigen::Vector3d(md->site_xpos + 3 * sid)));
      worst[6] = std::max(worst[6], rel_err(frame_velocity(*model, d, f), J * v));
    }

    // J̇v: MuJoCo's site acceleration at zero qacc without gravity (classical, world frame).
    Eigen::Vector3d g_saved(mj->opt.gravity);
    mju_zero3(mj->opt.gravity);
    mju_zero(md->qacc, model->nv);
    mj_rnePostConstraint(mj, md.get());
    for (const char* name : site_names) {
      int sid = mj_name2id(mj, mjOBJ_SITE, name);
      mjtNum acc[6];
      mj_objectAcceleration(mj, md.get(), mjOBJ_SITE, sid, acc, 0);
      Vector6d ref;
      ref << acc[3], acc[4], acc[5], acc[0], acc[1], acc[2];
      worst[7] = std::max(worst[7], rel_err(frame_jdot_v(*model, d, model->frame(name)), ref));
    }
    mju_copy3(mj->opt.gravity, g_saved.data());
  }
  const char* what[] = {"M", "bias", "CoM", "momentum", "CoM Jacobian", "frame Jacobians",
                        "frame pose/velocity", "J̇v"};
  for (int i = 0; i < 8; ++i) {
    EXPECT_LT(worst[i], kRelTol) << what[i];
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", worst[i]);
    RecordProperty(what[i], buf);
    std::printf("worst relative error %-20s %s\n", what[i], buf);
  }
}

TEST_F(DynamicsVsMujoco, CentroidalMomentumRateInFlight) {
  // In flight with arbitrary joint torques, only gravity acts on the robot as a whole:
  // A_G v̇ + Ȧ_G v = [m g; 0], with v̇ from MuJoCo's forward dynamics.
  std::unique_ptr<mjData, void (*)(mjData*)> md(mj_makeData(mj), mj_deleteData);
  Data d(*model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50, 50);
  Eigen::VectorXd q, v;
  double worst = 0, worst_without_drift = 0;
  for (int trial = 0; trial < 200; ++trial) {
    random_state(rng, q, v);
    mju_copy(md->qpos, q.data(), model->nq);
    mju_copy(md->qvel, v.data(), model->nv);
    mju_zero(md->qfrc_applied, model->nv);
    for (int k = 6; k < model->nv; ++k) md->qfrc_applied[k] = u(rng);
    mj_forward(mj, md.get());
    compute_all(*model, d, q, v);
    Eigen::Map<Eigen::VectorXd> vdot(md->qacc, model->nv);
    Vector6d expected;
    expected << model->total_mass * model->gravity, Eigen::Vector3d::Zero();
    const double scale = std::max(1.0, (d.Ag * vdot).norm());
    worst = std::max(worst, (d.Ag * vdot + d.Agdot_v - expected).norm() / scale);
    worst_without_drift = std::max(worst_without_drift, (d.Ag * vdot - expected).norm() / scale);
  }
  EXPECT_LT(worst, kRelTol);
  EXPECT_GT(worst_without_drift, 1e-3);  // the drift term matters: the check can fail
}

}  // namespace
