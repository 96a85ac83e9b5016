#pragma once
// A DCM stabiliser between the planner and the task set (beyond the paper; Englsberger et al.
// 2015; step adjustment after Khadiv et al. 2016). From the measured CoM state: the divergent
// component of motion ξ = c + ċ/ω against the plan's ξ_d (ω² = g / CoM height above the ZMP);
// the ZMP that makes the error decay at rate `dcm_gain`, p = p_d + (1 + k/ω)(ξ − ξ_d); the CoM
// reference becomes the measured CoM with the acceleration c̈ = ω²(c − p) (the task set's CoM
// feedback then adds nothing in x, y: the DCM law is the feedback; z stays as planned; p as it
// is, the QP's contact limits and angular momentum taking what the soles cannot, or with
// `clamp_zmp` clamped to the support polygon shrunk by `zmp_margin`). What the polygon cannot
// take (p beyond its clamp) moves the footstep of
// the swinging foot by the DCM offset predicted at its touchdown, ξ(T) − ξ_d(T) with the ZMP held
// where it is clamped (less `step_deadband`), within `max_adjustment`, the stance foot's reach
// and never across it (at least `min_width` beside where it landed, or the plan's own width there,
// moved or not); the swing reference goes there over the
// rest of the swing. When the swing ends the move goes to the planner (step_adjustment, connected
// with a delay), which re-makes its ZMP reference through where the foot landed; it plans each
// swing from the foot's actual pose, so the walk goes on from there. Not yet: timing adjustment,
// moving the step after (what a push toward the stance side needs).

#include <memory>
#include <string>

#include "wbc/model/support_polygon.hpp"
#include "wbc/component.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class DcmStabilizer : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  SupportPolygon support_polygon(const Support& sup) const;  // after forward_kinematics

  Input<RobotState> state_;
  Input<CentroidalReference> plan_com_;
  Input<Support> support_;
  Input<SwingFootReference> plan_swing_;
  Input<FootstepPlan> footsteps_;
  Output<CentroidalReference> com_ref_;
  Output<SwingFootReference> swing_ref_;
  Output<StepAdjustment> adjustment_;

  std::string robot_file_;
  double gain_ = 10.0, margin_ = 0.015, deadband_ = 0.01, max_adjust_ = 0.25, max_rate_ = 2.0;
  double min_width_ = 0.14, max_width_ = 0.4, max_reach_ = 0.55, freeze_time_ = 0.05;
  bool step_adjustment_ = true;
  std::string clamp_zmp_name_ = "while_stepping";
  enum class ZmpClamp { WhileStepping, Always, Never } clamp_ = ZmpClamp::WhileStepping;

  Model model_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd q_, v_;
  FrameRef sole_[2];
  std::array<Eigen::Vector2d, 4> corners_[2];  // sole corners shrunk by the margin, sole frame
  // The swing being adjusted: its foot and step, the phase at the last tick (its rate gives the
  // swing's duration), the footstep offset in force.
  int swing_foot_ = -1, swing_step_ = -1;
  double last_phase_ = 0, swing_time_ = 0;
  Eigen::Vector2d offset_ = Eigen::Vector2d::Zero();
  // Summary.
  double max_error_ = 0, max_offset_ = 0, max_zmp_clamp_ = 0;
  long long adjusted_steps_ = 0;
  bool adjusted_this_step_ = false;
};

}  // namespace wbc::plugins
