#pragma once
// The interface every simulator backend implements (sim_backends/<name>/), loaded by the
// Simulator component from wbc_simbackend_<name>.so. A backend simulates the robot of a
// RobotDescription in a Scene at a fixed timestep; the Simulator component does everything
// backend-independent (substeps, torque limits, pushes, fall detection, summary).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "wbc/abi.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc {

struct SimSettings {
  double timestep = 0.0005;  // s
  double friction = 1.0;     // ground and obstacles (the robot's own geoms keep theirs)
};

class SimBackend {
 public:
  virtual ~SimBackend() = default;
  // Builds the world; throws ConfigError when it cannot.
  virtual void load(const RobotDescription& robot, const Scene& scene, const SimSettings& s) = 0;
  // q (nq) and v (nv) in the description's convention.
  virtual void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) = 0;
  // One physics step: joint torques (nj, within limits) and a force on the base CoM (world).
  virtual void step(const double* tau, const Eigen::Vector3d& base_force) = 0;
  // Optional: the part of the next step() that its torques and force cannot change (MuJoCo's
  // mj_step1: kinematics, collisions, inertia, passive forces), done ahead — while the process
  // waits for those torques. step() then does only the rest; the result is the same bit for bit.
  // read() and body_in_contact() describe the last step only until this is called.
  virtual void prepare_step() {}
  virtual double time() const = 0;
  // The state after the last step; q and v must already have the right sizes (no allocation).
  virtual void read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
                    std::array<Wrench, 2>& ft, std::array<bool, 2>& foot_contact) const = 0;
  // Ground truth, for evaluation only (landing metrics, estimator tests; a controller must not
  // read it): the total wrench the ground and obstacles apply to each foot, world frame, torque
  // about the sole centre. Describes the same step as read().
  virtual void read_ground_wrench(std::array<Wrench, 2>& w) const = 0;
  // The name of a robot body other than a foot that touches the ground or an obstacle, or null.
  virtual const char* body_in_contact() const = 0;
};

// Opens dir/wbc_simbackend_<name>.so and creates its backend, checking the ABI line of
// WBC_SIM_BACKEND. Throws std::runtime_error saying what is missing or incompatible.
// (Implemented in wbc_scene: the Simulator component, the tests and the benchmarks share it.)
std::unique_ptr<SimBackend> open_sim_backend(const std::string& dir, const std::string& name);

}  // namespace wbc

// Each backend library defines its factory with this macro.
#define WBC_SIM_BACKEND(NAME, T)                                                              \
  extern "C" __attribute__((visibility("default"))) const char* wbc_sim_backend_abi() {       \
    return NAME " " WBC_STR(WBC_ABI_VERSION_NUMBER) " " WBC_COMPILER_ID;                      \
  }                                                                                           \
  extern "C" __attribute__((visibility("default"))) wbc::SimBackend* wbc_sim_backend_create() { \
    return new T();                                                                           \
  }
