#pragma once
// Holds the robot's "stand" keyframe with independent joint PD loops:
// tau = kp (q_stand - q) - kd qd, per joint (arms use kp_arm / kd_arm).

#include <string>
#include <vector>

#include "wbc/component.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class JointPD : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;

 private:
  Input<RobotState> state_;
  Output<JointCommand> command_;
  std::string robot_file_;
  double kp_ = 800, kd_ = 20, kp_arm_ = 100, kd_arm_ = 5;
  int nj_ = 0;
  std::vector<double> q_ref_, kp_j_, kd_j_;
};

}  // namespace wbc::plugins
