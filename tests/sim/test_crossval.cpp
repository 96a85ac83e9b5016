// MuJoCo against Bullet on the same robot description: the backends loaded as the Simulator
// loads them (their .so files), driven directly through the SimBackend interface.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "support/test_util.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/sim/sim_backend.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

const std::string kPlugins = WBC_TEST_PLUGIN_DIR;
const std::string kConfigs = WBC_TEST_CONFIG_DIR;

std::unique_ptr<SimBackend> backend(const std::string& name) {
  void* h = dlopen((kPlugins + "/wbc_simbackend_" + name + ".so").c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!h) throw std::runtime_error(dlerror());
  auto create = reinterpret_cast<SimBackend* (*)()>(dlsym(h, "wbc_sim_backend_create"));
  return std::unique_ptr<SimBackend>(create());
}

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
  std::vector<Eigen::VectorXd> q;  // one per 1 ms
};

// 0.3 s in the air (base 3 m up, no contact) under a fixed random torque sequence, piecewise
// constant over 10 ms (torque_scale × the joint's limit), at timestep dt; joint angles sampled every millisecond.
Trajectory fly(const std::string& name, const RobotDescription& robot, double dt, double torque_scale = 0.05) {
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
      EXPECT_FALSE(contact[0] || contact[1]);
    }
  }
  return t;
}

double max_difference(const Trajectory& a, const Trajectory& b) {
  double m = 0;
  for (size_t i = 0; i < std::min(a.q.size(), b.q.size()); ++i) m = std::max(m, (a.q[i] - b.q[i]).cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

// The robot's dynamics, armature aside (Bullet has none, see below): both backends must integrate
// the same equations. Joint damping is implicit in both (Bullet's to second order), so halving
// the step shrinks the gap at least in proportion (here about 4x).
TEST(CrossValidation, NoContactJointTrajectoriesAgreeAndConverge) {
  const RobotDescription robot = load_robot_description(robot_without({"armature"}, "damped"));
  const Trajectory m1 = fly("mujoco", robot, 5e-4), b1 = fly("bullet", robot, 5e-4);
  const Trajectory m2 = fly("mujoco", robot, 2.5e-4), b2 = fly("bullet", robot, 2.5e-4);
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
  EXPECT_GT(moved, 0.05);
  const double d1 = max_difference(m1, b1), d2 = max_difference(m2, b2);
  std::printf("max |q_mujoco - q_bullet| over 0.3 s: %.3g rad at 2 kHz, %.3g rad at 4 kHz (ratio %.2f); largest motion %.3f rad\n",
              d1, d2, d1 / d2, moved);
  EXPECT_LT(d1, 1e-4);
  EXPECT_GT(d1 / d2, 1.8);
}

// Without damping too, what remains is the rigid-body dynamics and the semi-implicit Euler step:
// the same to rounding.
TEST(CrossValidation, RigidBodyDynamicsAreTheSameToRounding) {
  const RobotDescription robot = load_robot_description(robot_without({"armature", "damping"}, "rigid"));
  // Smaller torques: undamped, the larger ones drive joints into their limits within 0.3 s.
  const double d = max_difference(fly("mujoco", robot, 5e-4, 0.01), fly("bullet", robot, 5e-4, 0.01));
  std::printf("no armature, no damping: %.3g rad\n", d);
  EXPECT_LT(d, 1e-10);
}

// Armature: MuJoCo adds diag(armature) to M; Bullet's link inertia about the axis is a rotor
// turning with its link. The gap is a modelling difference, not a step error: it does not shrink.
TEST(CrossValidation, ArmatureIsApproximated) {
  const RobotDescription robot = load_robot_description(kConfigs + "/robots/humanoid28.xml");
  const double d1 = max_difference(fly("mujoco", robot, 5e-4), fly("bullet", robot, 5e-4));
  const double d2 = max_difference(fly("mujoco", robot, 2.5e-4), fly("bullet", robot, 2.5e-4));
  std::printf("with armature: %.3g rad at 2 kHz, %.3g rad at 4 kHz\n", d1, d2);
  EXPECT_LT(d1, 0.05);
  EXPECT_GT(d2, 0.5 * d1);
}
