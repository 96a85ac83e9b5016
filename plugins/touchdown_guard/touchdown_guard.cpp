#include "touchdown_guard.hpp"

#include <algorithm>

namespace wbc::plugins {

void TouchdownGuard::declare(Interface& io) {
  io.doc("Keeps a planned support foot descending until its F/T sensor sees the ground (late contact)");
  io.input("contact", contact_).doc("the feet's contact flags (contact estimator)");
  io.input("support_in", support_in_).doc("the plan's support");
  io.input("swing_in", swing_in_).doc("the swing reference (plan or impedance compensator)");
  io.output("support", support_).doc("support for the task set");
  io.output("swing_ref", swing_).doc("swing reference for the task set");
  io.param("descent_speed", descent_speed_, 0.3).unit("m/s").range(0.01, 2).doc("descent while extended");
  io.param("max_extension", max_extension_, 0.05).unit("m").range(0, 0.3).doc("how far below the plan");
}

void TouchdownGuard::update(const Tick& tick) {
  const Support& in = *support_in_;
  const ContactWrenches& c = *contact_;
  *support_ = in;
  *swing_ = *swing_in_;
  if (swing_in_->foot >= 0 && !in.in_support[swing_in_->foot]) last_swing_ = *swing_in_;
  const std::array<bool, 2> planned = in.valid ? in.in_support : std::array<bool, 2>{true, true};
  // A swing foot the plan has just put down without contact: extend it.
  for (int k = 0; k < 2 && late_foot_ < 0; ++k)
    if (planned[k] && !was_supported_[k] && last_swing_.foot == k && !c.foot[k].contact) {
      late_foot_ = k;
      late_since_ = tick.time;
      ++extensions_;
    }
  was_supported_ = planned;
  if (late_foot_ < 0) return;
  const int k = late_foot_, other = 1 - k;
  const double t = tick.time - late_since_, depth = descent_speed_ * t;
  const bool contact = c.foot[k].contact;
  if (contact || depth > max_extension_ || !planned[other] || !planned[k]) {
    longest_extension_ = std::max(longest_extension_, depth);
    late_foot_ = -1;
    return;
  }
  support_->in_support[k] = false;
  support_->phase = k == 0 ? SupportPhase::RightSupport : SupportPhase::LeftSupport;
  SwingFootReference& r = *swing_;
  r = last_swing_;
  r.phase = 1.0;
  r.pos[2] = last_swing_.pos[2] - depth;
  r.vel = {0, 0, -descent_speed_};
  r.acc = {0, 0, 0};
  r.ang_vel = {0, 0, 0};
  r.ang_acc = {0, 0, 0};
}

void TouchdownGuard::summarize(Summary& s) const {
  s.set("touchdown_extensions", extensions_);
  s.set("touchdown_longest_extension_m", longest_extension_);
}

}  // namespace wbc::plugins
