#pragma once
// The contact wrench of each foot from its ankle F/T sensor: the sensor reads the ground's wrench
// plus the foot's own weight and inertia below it. Newton-Euler on the foot body (mass m, CoM c,
// inertia I from the robot description) gives the ground's part,
//   F_g = R_s F_s + m (a_c − g),   τ_g(s) = R_s τ_s + (c − s) × m (a_c − g) + I α + ω × I ω,
// moved to the sole centre and expressed in the sole frame. The foot's velocities come from the
// model at the measured q, v (a velocity pass, no dynamics); its accelerations a_c, α by a
// backward difference over one tick.
// A foot is in contact when F_z or |τ_x|, |τ_y| exceed the thresholds on `confirm_ticks`
// consecutive ticks, and out of contact after as many ticks below them: single noisy samples
// neither make nor break a contact. The centre of pressure, (−τ_y, τ_x) / F_z at the sole centre,
// is clamped to the sole's footprint (its contact points' box).

#include <memory>
#include <string>

#include "wbc/component.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class ContactEstimator : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;

 private:
  Input<RobotState> state_;
  Output<ContactWrenches> out_;
  std::string robot_file_;
  double force_threshold_ = 10, torque_threshold_ = 3;
  int confirm_ticks_ = 2;

  Model model_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd q_, v_;
  struct Foot {
    FrameRef com, ft, sole;         // the foot body's CoM, the sensor, the sole centre
    double mass = 0;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, foot body frame
    Eigen::Vector3d last_vel = Eigen::Vector3d::Zero(), last_omega = Eigen::Vector3d::Zero();
    int over = 0, under = 0;        // consecutive ticks over / under the thresholds
    Eigen::Vector2d sole_lo = Eigen::Vector2d::Zero(), sole_hi = Eigen::Vector2d::Zero();  // footprint
  };
  Foot feet_[2];
  bool have_last_ = false;
};

}  // namespace wbc::plugins
