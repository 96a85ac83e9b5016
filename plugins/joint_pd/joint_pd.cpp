#include "joint_pd.hpp"

#include "wbc/error.hpp"
#include "wbc/model/robot_description.hpp"

namespace wbc::plugins {

void JointPD::declare(Interface& io) {
  io.doc("Joint-space PD holding the robot's stand keyframe");
  io.input("state", state_);
  io.output("command", command_);
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml").doc("robot MJCF (keyframe 'stand')");
  io.param("kp", kp_, 800.0).unit("N m/rad").min(0).doc("legs and trunk stiffness");
  io.param("kd", kd_, 20.0).unit("N m s/rad").min(0).doc("legs and trunk damping");
  io.param("kp_arm", kp_arm_, 100.0).unit("N m/rad").min(0).doc("arm stiffness");
  io.param("kd_arm", kd_arm_, 5.0).unit("N m s/rad").min(0).doc("arm damping");
}

void JointPD::configure() {
  const RobotDescription r = load_robot_parameter(robot_file_);
  nj_ = static_cast<int>(r.joints.size());
  q_ref_.resize(nj_);
  kp_j_.resize(nj_);
  kd_j_.resize(nj_);
  for (int j = 0; j < nj_; ++j) {
    const bool arm = r.joints[j].name.find("shoulder") != std::string::npos ||
                     r.joints[j].name.find("elbow") != std::string::npos;
    q_ref_[j] = r.q_stand[r.joints[j].qadr];
    kp_j_[j] = arm ? kp_arm_ : kp_;
    kd_j_[j] = arm ? kd_arm_ : kd_;
  }
  check_state_joints(r, *state_);
  command_->nj = nj_;
}

void JointPD::update(const Tick&) {
  const RobotState& s = *state_;
  JointCommand& c = *command_;
  c.step = s.step;
  for (int j = 0; j < nj_; ++j) c.tau[j] = kp_j_[j] * (q_ref_[j] - s.q[j]) - kd_j_[j] * s.qd[j];
}

}  // namespace wbc::plugins
