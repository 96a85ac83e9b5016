#include "task_torque.hpp"

#include <algorithm>
#include <cmath>

namespace wbc::plugins {

void TaskTorque::declare(Interface& io) {
  io.doc("Joint torques of eq. 9 from the QP solution, with a safe fallback");
  io.input("problem", problem_);
  io.input("solution", solution_);
  io.input("state", state_);
  io.output("command", command_);
  io.param("fallback_damping", fallback_damping_, 5.0).unit("N m s/rad").min(0)
      .doc("joint damping added to the last good torque when the QP fails");
}

void TaskTorque::configure() {
  nj_ = static_cast<int>(problem_->t.size());
  if (nj_ != state_->nj)
    throw ParamError("fallback_damping", "the problem's torque map has " + std::to_string(nj_) +
                                             " rows, the robot " + std::to_string(state_->nj) + " joints");
  tau_.setZero(nj_);
  last_good_.setZero(nj_);
  command_->nj = nj_;
}

void TaskTorque::update(const Tick&) {
  const QpProblem& p = *problem_;
  const QpSolution& sol = *solution_;
  const RobotState& s = *state_;
  bool ok = sol.status == QpStatus::Optimal && sol.x.size() == p.T.cols() && sol.step == p.step;
  if (ok) {
    tau_.noalias() = p.T * sol.x;
    tau_ += p.t;
    ok = tau_.allFinite();
  }
  if (ok) {
    last_good_ = tau_;
  } else {
    ++fallbacks_;
    if (first_fallback_step_ < 0) first_fallback_step_ = static_cast<long long>(s.step);
    for (int j = 0; j < nj_; ++j) tau_[j] = last_good_[j] - fallback_damping_ * s.qd[j];
    if (!tau_.allFinite()) tau_.setZero();
  }
  JointCommand& c = *command_;
  c.step = s.step;
  for (int j = 0; j < nj_; ++j) c.tau[j] = std::clamp(tau_[j], -p.y_limit[j], p.y_limit[j]);
}

void TaskTorque::summarize(Summary& s) const {
  s.set("qp_fallbacks", fallbacks_);
  if (first_fallback_step_ >= 0) s.set("qp_first_fallback_step", first_fallback_step_);
}

}  // namespace wbc::plugins
