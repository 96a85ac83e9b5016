#pragma once
// Keeps the support legs out of their knee singularity: a support knee that comes within
// `knee_min` of straight lowers the CoM reference (a long or fast stride asks more reach of the
// trailing leg than the plan's walking height leaves it); once every support knee is bent more
// than `knee_release` again the CoM returns to the plan's height. Sits on the CoM reference between
// the planner (or the stabiliser) and the task set; a walk whose knees never come that close is
// passed through bit for bit.

#include <array>
#include <string>

#include "wbc/component.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class ReachRegulator : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  Input<RobotState> state_;
  Input<Support> support_;
  Input<CentroidalReference> plan_;
  Output<CentroidalReference> out_;
  std::string robot_file_ = "configs/robots/humanoid28.xml";
  std::string knees_ = "left_knee,right_knee";
  double knee_min_ = 0.12, knee_release_ = 0.25, release_time_ = 1.5, lower_rate_ = 1.0, raise_rate_ = 0.01, max_lowering_ = 0.06,
         bandwidth_ = 10.0;
  bool ds_only_ = true;
  std::array<int, 2> knee_{-1, -1};
  std::array<double, 2> straight_{};  // each knee's angle when straight (its lower limit)
  // The lowering: its target (rate-limited) and the critically damped follower the CoM gets.
  double target_ = 0, lowering_ = 0, lowering_rate_ = 0;
  double bent_since_ = 0;  // last time a support knee was bent knee_release or less
  double lowering_max_ = 0;
  long long engaged_ticks_ = 0;
};

}  // namespace wbc::plugins
