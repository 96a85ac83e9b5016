#pragma once
// Joint torques of eq. 9 from the QP solution: τ = T x* + t, within the limits. When the QP failed
// (any status but optimal) or τ is not finite, the safe fallback of this tick is the last good
// torque with joint damping, τ = τ_last − fallback_damping · q̇ (clamped); fallbacks are counted
// in the summary (qp_fallbacks) and the first failure's tick is reported.

#include <Eigen/Core>

#include "wbc/component.hpp"
#include "wbc/types/qp.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class TaskTorque : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  Input<QpProblem> problem_;
  Input<QpSolution> solution_;
  Input<RobotState> state_;
  Output<JointCommand> command_;
  double fallback_damping_ = 5.0;
  int nj_ = 0;
  Eigen::VectorXd tau_, last_good_;
  long long fallbacks_ = 0;
  long long first_fallback_step_ = -1;
};

}  // namespace wbc::plugins
