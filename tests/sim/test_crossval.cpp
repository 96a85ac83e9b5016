// MuJoCo against Bullet on the same robot description: the backends loaded as the Simulator
// loads them (their .so files), driven directly through the SimBackend interface.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "support/counting_new.hpp"
#include "support/test_util.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/sim/sim_backend.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

const std::string kPlugins = WBC_TEST_PLUGIN_DIR;
const std::string kConfigs = WBC_TEST_CONFIG_DIR;

std::unique_ptr<SimBackend> backend(const std::string& name) { return open_sim_backend(kPlugins, name); }

// The robot file with the given joint attributes ("armature", "damping") set to 0.
std::string robot_without(const std::vector<std::string>& attrs, const std::string& name) {
  std::string text = read_file(kConfigs + "/robots/humanoid28.xml");
  for (const auto& a : attrs)
    for (size_t p = 0; (p = text.find(" " + a + "=\"", p)) != std::string::npos;) {
      const size_t v = p + a.size() + 3, e = text.find('"', v);
      text.replace(v, e - v, "0");
      p = v;
    }
  auto dir = temp_dir("crossval_" + name);
  write_file(dir / "humanoid28.xml", text);
  return (dir / "humanoid28.xml").string();
}

struct Trajectory {
  std::vector<Eigen::VectorXd> q;       // joint angles, one per 1 ms
  std::vector<Eigen::VectorXd> qfull, vfull;  // the whole q and v (base included)
};

// 0.3 s in the air (base 3 m up, no contact) under a fixed random torque sequence, piecewise
// constant over 10 ms (torque_scale × the joint's limit), at timestep dt; joint angles sampled every millisecond.
Trajectory fly(const std::string& name, const RobotDescription& robot, double dt, double torque_scale) {
  auto b = backend(name);
  Scene scene;
  b->load(robot, scene, SimSettings{dt, 1.0});
  Eigen::VectorXd q = robot.q_stand, v = Eigen::VectorXd::Zero(robot.nv);
  q[2] = 3.0;
  b->set_state(q, v);
  const int nj = static_cast<int>(robot.joints.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> tau(nj);
  std::array<Wrench, 2> ft;
  std::array<bool, 2> contact;
  Trajectory t;
  const int steps = static_cast<int>(std::lround(0.3 / dt)), per_ms = static_cast<int>(std::lround(0.001 / dt));
  for (int k = 0; k < steps; ++k) {
    // New random torques every 20 ms, their negatives 10 ms later, so joints swing, not drift.
    if (k % (20 * per_ms) == 0)
      for (int j = 0; j < nj; ++j) tau[j] = torque_scale * robot.joints[j].effort_limit * u(rng);
    else if (k % (10 * per_ms) == 0)
      for (int j = 0; j < nj; ++j) tau[j] = -tau[j];
    b->step(tau.data(), Eigen::Vector3d::Zero());
    if ((k + 1) % per_ms == 0) {
      b->read(q, v, ft, contact);
      Eigen::VectorXd qj(nj);
      for (int j = 0; j < nj; ++j) qj[j] = q[robot.joints[j].qadr];
      t.q.push_back(qj);
      t.qfull.push_back(q);
      t.vfull.push_back(v);
      EXPECT_FALSE(contact[0] || contact[1]);
    }
  }
  return t;
}

// The largest difference of base position, orientation (quaternion components), linear and
// angular velocity, and joint rates.
std::array<double, 5> base_differences(const Trajectory& a, const Trajectory& b) {
  std::array<double, 5> d{};
  for (size_t i = 0; i < std::min(a.qfull.size(), b.qfull.size()); ++i) {
    d[0] = std::max(d[0], (a.qfull[i].head<3>() - b.qfull[i].head<3>()).cwiseAbs().maxCoeff());
    d[1] = std::max(d[1], (a.qfull[i].segment<4>(3) - b.qfull[i].segment<4>(3)).cwiseAbs().maxCoeff());
    d[2] = std::max(d[2], (a.vfull[i].head<3>() - b.vfull[i].head<3>()).cwiseAbs().maxCoeff());
    d[3] = std::max(d[3], (a.vfull[i].segment<3>(3) - b.vfull[i].segment<3>(3)).cwiseAbs().maxCoeff());
    d[4] = std::max(d[4], (a.vfull[i].tail(a.vfull[i].size() - 6) - b.vfull[i].tail(a.vfull[i].size() - 6)).cwiseAbs().maxCoeff());
  }
  return d;
}

double max_difference(const Trajectory& a, const Trajectory& b) {
  double m = 0;
  for (size_t i = 0; i < std::min(a.q.size(), b.q.size()); ++i) m = std::max(m, (a.q[i] - b.q[i]).cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

// The robot's dynamics as the robot file has them (armature, damping): both backends must
// integrate the same equations. Bullet's armature and implicit damping are a correction after
// its own step, so the two differ at second order in the step: halving it shrinks the gap at
// least in proportion (here about 4x).
TEST(CrossValidation, NoContactJointTrajectoriesAgreeAndConverge) {
  const RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  // 5 % of each joint's torque limit (15 % gives 5.8e-4 rad at 2 kHz, 1.5e-4 at 4 kHz: the gap
  // is second order in the step and grows with the square of the motion).
  const double scale = 0.05;
  const Trajectory m1 = fly("mujoco", robot, 5e-4, scale), b1 = fly("bullet", robot, 5e-4, scale);
  const Trajectory m2 = fly("mujoco", robot, 2.5e-4, scale), b2 = fly("bullet", robot, 2.5e-4, scale);
  ASSERT_EQ(m1.q.size(), 300u);
  ASSERT_EQ(b2.q.size(), 300u);
  // The joints really move, and stay inside their limits (no limit constraint acts).
  double moved = 0;
  for (size_t j = 0; j < robot.joints.size(); ++j) {
    for (const auto& q : m1.q) {
      moved = std::max(moved, std::abs(q[j] - m1.q.front()[j]));
      EXPECT_GT(q[j], robot.joints[j].lower);
      EXPECT_LT(q[j], robot.joints[j].upper);
    }
  }
  EXPECT_GT(moved, 0.015);
  const double d1 = max_difference(m1, b1), d2 = max_difference(m2, b2);
  std::printf("max |q_mujoco - q_bullet| over 0.3 s: %.3g rad at 2 kHz, %.3g rad at 4 kHz (ratio %.2f); largest motion %.3f rad\n",
              d1, d2, d1 / d2, moved);
  EXPECT_LT(d1, 1e-4);
  EXPECT_GT(d1 / d2, 1.8);
}

// Without armature and damping, what remains is the rigid-body dynamics and the semi-implicit Euler step:
// the same to rounding.
TEST(CrossValidation, RigidBodyDynamicsAreTheSameToRounding) {
  const RobotDescription robot = load_robot_description(robot_without({"armature", "damping"}, "rigid"));
  // Smaller torques: undamped, the larger ones drive joints into their limits within 0.3 s.
  const double d = max_difference(fly("mujoco", robot, 5e-4, 0.01), fly("bullet", robot, 5e-4, 0.01));
  std::printf("no armature, no damping: %.3g rad\n", d);
  EXPECT_LT(d, 1e-10);
  // The base too: position, orientation, twist (the conversions between MuJoCo's free joint
  // and Bullet's base link), and the joint rates.
  const auto bd = base_differences(fly("mujoco", robot, 5e-4, 0.01), fly("bullet", robot, 5e-4, 0.01));
  std::printf("base pos %.3g, quat %.3g, lin vel %.3g, ang vel %.3g, joint rates %.3g\n", bd[0], bd[1], bd[2], bd[3], bd[4]);
  for (double x : bd) EXPECT_LT(x, 1e-9);
}

// The physics step is inside the 1 kHz loop: neither backend may allocate, standing on PD with
// contacts (Bullet's armature / damping correction included).
TEST(CrossValidation, BackendStepsDoNotAllocate) {
  const RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  for (const char* name : {"mujoco", "bullet"}) {
    auto b = backend(name);
    b->load(robot, Scene{}, SimSettings{5e-4, 1.0});
    Eigen::VectorXd q = robot.q_stand, v = Eigen::VectorXd::Zero(robot.nv);
    b->set_state(q, v);
    std::vector<double> tau(robot.joints.size());
    std::array<Wrench, 2> ft;
    std::array<bool, 2> contact;
    auto step = [&] {
      b->read(q, v, ft, contact);
      for (size_t j = 0; j < tau.size(); ++j) {
        const JointDesc& jd = robot.joints[j];
        tau[j] = 800 * (robot.q_stand[jd.qadr] - q[jd.qadr]) - 20 * v[jd.vadr];
      }
      b->step(tau.data(), Eigen::Vector3d::Zero());
      b->body_in_contact();
    };
    for (int k = 0; k < 200; ++k) step();  // settle, let every pool reach its size
    g_allocs = 0;
    g_count_allocs = true;
    for (int k = 0; k < 1000; ++k) step();
    g_count_allocs = false;
    EXPECT_TRUE(contact[0] && contact[1]) << name;
    EXPECT_EQ(g_allocs.load(), 0) << name << ": allocations in 1000 standing steps";
  }
}
