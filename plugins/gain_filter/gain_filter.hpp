#pragma once
// y = gain * lowpass(u) + bias per channel: a first-order low-pass (cutoff in Hz, 0 = none)
// discretised exactly for the component's period, then a gain and a bias, with optional
// saturation to [-limit, limit]. An optional second input `feedback` is subtracted from u first,
// which makes a closed loop when wired back through a delayed edge.

#include "wbc/component.hpp"
#include "wbc/types/signal.hpp"

namespace wbc::plugins {

class GainFilter : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;

 private:
  Input<Signal> in_, feedback_;
  Output<Signal> out_;
  double gain_ = 1, bias_ = 0, cutoff_hz_ = 0, limit_ = 0;
  double alpha_ = 1;  // filter coefficient for this component's period
  Signal state_;
};

}  // namespace wbc::plugins
