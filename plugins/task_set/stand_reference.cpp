#include "stand_reference.hpp"

#include <cmath>
#include <numbers>

#include "wbc/error.hpp"

namespace wbc::plugins {

void StandReference::declare(Interface& io) {
  io.doc("Standing CoM reference: initial CoM plus an optional sine");
  io.input("state", state_);
  io.output("com_ref", ref_);
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("amplitude", amplitude_, 0.0).unit("m").range(0, 0.2).doc("sine amplitude");
  io.param("frequency", frequency_, 0.5).unit("Hz").range(0, 10).doc("sine frequency");
  io.param("axis", axis_, "y").choices({"x", "y", "z"}).doc("direction of the sine");
  io.param("start", start_, 0.0).unit("s").min(0).doc("sine start time");
}

void StandReference::configure() {
  model_ = build_model(load_robot_parameter(robot_file_));
  data_ = std::make_unique<Data>(model_);
  q_.setZero(model_.nq);
  axis_index_ = axis_ == "x" ? 0 : axis_ == "y" ? 1 : 2;
}

void StandReference::update(const Tick& tick) {
  if (!have_com0_) {
    const RobotState& s = *state_;
    state_to_configuration(model_.description, s, q_, nullptr);
    forward_kinematics(model_, *data_, q_);
    com0_ = data_->com;
    have_com0_ = true;
  }
  CentroidalReference& r = *ref_;
  r.valid = true;
  for (int i = 0; i < 3; ++i) {
    r.com[i] = com0_[i];
    r.com_vel[i] = r.com_acc[i] = 0;
  }
  if (tick.time >= start_ && amplitude_ > 0) {
    const double w = 2 * std::numbers::pi * frequency_, t = tick.time - start_;
    r.com[axis_index_] += amplitude_ * std::sin(w * t);
    r.com_vel[axis_index_] = amplitude_ * w * std::cos(w * t);
    r.com_acc[axis_index_] = -amplitude_ * w * w * std::sin(w * t);
  }
  r.zmp = {r.com[0] - r.com_acc[0] * r.com[2] / 9.81, r.com[1] - r.com_acc[1] * r.com[2] / 9.81, 0.0};
}

}  // namespace wbc::plugins
