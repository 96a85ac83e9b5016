#pragma once
// Generates a test signal on `channels` channels: offset + amplitude * waveform(2π f t + phase_k),
// with waveform sine, square, step (0 before `start`, 1 after) or chirp (f rising linearly to
// `frequency_end` over `chirp_time`). Channel k is shifted by k * phase_step.

#include <string>

#include "wbc/component.hpp"
#include "wbc/types/signal.hpp"

namespace wbc::plugins {

class SignalSource : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;

 private:
  enum class Wave { Sine, Square, Step, Chirp };
  Output<Signal> out_;
  std::string waveform_;
  Wave wave_ = Wave::Sine;
  int channels_ = 1;
  double amplitude_ = 1, frequency_ = 1, frequency_end_ = 10, chirp_time_ = 10, offset_ = 0,
         phase_step_ = 0, start_ = 0;
};

}  // namespace wbc::plugins
