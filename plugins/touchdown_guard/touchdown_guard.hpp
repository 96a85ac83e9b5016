#pragma once
// Late-contact handling between the planner and the task set (beyond the paper, for landings
// lower than planned, e.g. configs/scenes/step_down.xml). When the plan puts a swing foot into
// support but the contact estimator sees no contact on it (the ground's force, not the sensor's),
// the foot stays a swing foot and keeps descending at `descent_speed` from where the plan ended,
// until contact, until it is `max_extension` lower, or until the other foot is about to lift; then the plan's support passes.
// Otherwise support and swing reference pass unchanged.

#include <array>

#include "wbc/component.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/references.hpp"

namespace wbc::plugins {

class TouchdownGuard : public Component {
 public:
  void declare(Interface& io) override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  Input<ContactWrenches> contact_;
  Input<Support> support_in_;
  Input<SwingFootReference> swing_in_;
  Output<Support> support_;
  Output<SwingFootReference> swing_;
  double descent_speed_ = 0.3, max_extension_ = 0.05;
  std::array<bool, 2> was_supported_{true, true};
  SwingFootReference last_swing_;   // the plan's last swing reference, per the foot it names
  int late_foot_ = -1;              // the foot being extended, or -1
  double late_since_ = 0;
  long long extensions_ = 0;
  double longest_extension_ = 0;
};

}  // namespace wbc::plugins
