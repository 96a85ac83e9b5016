#pragma once
// CoM reference for standing: the CoM where it starts, plus an optional sine
// offset = amplitude · sin(2π f (t − start)) along `axis` (x, y or z), with its exact
// derivatives as velocity and acceleration feed-forward.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "wbc/component.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class StandReference : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;

 private:
  Input<RobotState> state_;
  Output<CentroidalReference> ref_;
  std::string robot_file_, axis_;
  double amplitude_ = 0, frequency_ = 0.5, start_ = 0;
  int axis_index_ = 1;
  Model model_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd q_;
  bool have_com0_ = false;
  Eigen::Vector3d com0_ = Eigen::Vector3d::Zero();
};

}  // namespace wbc::plugins
