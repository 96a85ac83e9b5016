#include "signal_source.hpp"

#include <cmath>
#include <numbers>

namespace wbc::plugins {

void SignalSource::declare(Interface& io) {
  io.doc("Test signal generator: sine, square, step or chirp on up to 16 channels");
  io.output("out", out_).doc("the signal");
  io.param("waveform", waveform_, "sine").choices({"sine", "square", "step", "chirp"});
  io.param("channels", channels_, 1).range(1, Signal::kMaxChannels).doc("number of channels");
  io.param("amplitude", amplitude_, 1.0).doc("peak amplitude");
  io.param("frequency", frequency_, 1.0).unit("Hz").range(0, 1e4).doc("(start) frequency");
  io.param("frequency_end", frequency_end_, 10.0).unit("Hz").range(0, 1e4)
      .doc("chirp: frequency reached at chirp_time");
  io.param("chirp_time", chirp_time_, 10.0).unit("s").range(1e-6, 1e9).doc("chirp: sweep duration");
  io.param("offset", offset_, 0.0).doc("added to every sample");
  io.param("phase_step", phase_step_, 0.0).unit("rad").doc("phase shift of channel k is k*phase_step");
  io.param("start", start_, 0.0).unit("s").min(0).doc("step: time of the step; others: output offset before");
}

void SignalSource::configure() {
  wave_ = waveform_ == "square" ? Wave::Square
        : waveform_ == "step"   ? Wave::Step
        : waveform_ == "chirp"  ? Wave::Chirp
                                : Wave::Sine;
  out_->size = channels_;
}

void SignalSource::update(const Tick& tick) {
  const double t = tick.time;
  const double two_pi = 2.0 * std::numbers::pi;
  for (int k = 0; k < channels_; ++k) {
    double w = 0.0;
    if (t >= start_) {
      const double ts = t - start_;
      switch (wave_) {
        case Wave::Sine: w = std::sin(two_pi * frequency_ * ts + k * phase_step_); break;
        case Wave::Square: w = std::sin(two_pi * frequency_ * ts + k * phase_step_) >= 0 ? 1 : -1; break;
        case Wave::Step: w = 1.0; break;
        case Wave::Chirp: {
          const double tc = std::fmin(ts, chirp_time_);
          const double rate = (frequency_end_ - frequency_) / chirp_time_;
          w = std::sin(two_pi * (frequency_ * tc + 0.5 * rate * tc * tc) + k * phase_step_);
          break;
        }
      }
    }
    out_->v[k] = offset_ + amplitude_ * w;
  }
}

}  // namespace wbc::plugins
