#include "gain_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wbc::plugins {

void GainFilter::declare(Interface& io) {
  io.doc("First-order low-pass, gain, bias and saturation per channel");
  io.input("in", in_).doc("signal to filter");
  io.input("feedback", feedback_).optional().doc("subtracted from `in` (for closed loops)");
  io.output("out", out_).doc("gain * lowpass(in - feedback) + bias");
  io.param("gain", gain_, 1.0).doc("multiplies the filtered signal");
  io.param("bias", bias_, 0.0).doc("added after the gain");
  io.param("cutoff", cutoff_hz_, 0.0).unit("Hz").range(0, 1e6).doc("low-pass cutoff, 0 = no filter");
  io.param("limit", limit_, 0.0).unit("").min(0).doc("output saturates at ±limit, 0 = none");
}

void GainFilter::configure() { out_->size = in_->size; }

void GainFilter::start() {
  state_ = Signal{};
  state_.size = in_->size;
}

void GainFilter::update(const Tick& tick) {
  // Exact discretisation of dx/dt = 2π fc (u − x) over the period dt.
  alpha_ = cutoff_hz_ > 0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz_ * tick.dt) : 1.0;
  const Signal& u = *in_;
  const Signal& fb = *feedback_;
  out_->size = u.size;
  state_.size = u.size;
  for (int k = 0; k < u.size; ++k) {
    const double e = u.v[k] - (k < fb.size ? fb.v[k] : 0.0);
    state_.v[k] += alpha_ * (e - state_.v[k]);
    double y = gain_ * state_.v[k] + bias_;
    if (limit_ > 0) y = std::clamp(y, -limit_, limit_);
    out_->v[k] = y;
  }
}

}  // namespace wbc::plugins
