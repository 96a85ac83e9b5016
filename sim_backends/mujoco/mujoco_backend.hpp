#pragma once
// The MuJoCo 2.2 simulator backend: the robot's MJCF with the scene's ground and boxes added,
// compiled in memory; F/T readings from the model's force/torque sensors.

#include <mujoco/mujoco.h>

#include <vector>

#include "wbc/sim/sim_backend.hpp"

namespace wbc {

class MujocoBackend : public SimBackend {
 public:
  ~MujocoBackend() override;
  void load(const RobotDescription& robot, const Scene& scene, const SimSettings& s) override;
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) override;
  void step(const double* tau, const Eigen::Vector3d& base_force) override;
  void prepare_step() override;
  double time() const override { return d_->time; }
  void read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
            std::array<Wrench, 2>& ft, std::array<bool, 2>& foot_contact) const override;
  void read_ground_wrench(std::array<Wrench, 2>& w) const override;
  const char* body_in_contact() const override;

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int nj_ = 0, base_body_ = 1;
  bool prepared_ = false;  // mj_step1 of the next step done
  double friction_timeconst_ = 0;  // the robot file's solreffriction (friction_reference.hpp), 0: none
  std::vector<int> actuator_of_joint_;  // description joint index -> actuator id
  std::array<int, 2> foot_body_{}, force_adr_{}, torque_adr_{}, sole_site_{};
  std::vector<char> is_world_geom_;     // ground and boxes
};

}  // namespace wbc
