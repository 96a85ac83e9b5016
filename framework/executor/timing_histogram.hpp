#pragma once
// Durations in nanoseconds, binned on a log scale (about 2 % resolution from 10 ns to 100 s), so
// the real-time loop can record every tick without allocating and a summary can report median,
// p99 and max.

#include <array>
#include <cmath>
#include <cstdint>

namespace wbc {

class TimingHistogram {
 public:
  void add(std::int64_t ns) {
    ++count_;
    if (ns > max_) max_ = ns;
    bins_[bin(ns)]++;
  }
  std::uint64_t count() const { return count_; }
  double max_us() const { return static_cast<double>(max_) * 1e-3; }
  // The q-quantile in microseconds (bin centre, capped by the observed max).
  double quantile_us(double q) const {
    if (count_ == 0) return 0.0;
    std::uint64_t target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    if (target == 0) target = 1;
    std::uint64_t acc = 0;
    for (int i = 0; i < kBins; ++i) {
      acc += bins_[i];
      if (acc >= target) return std::fmin(centre_ns(i), static_cast<double>(max_)) * 1e-3;
    }
    return max_us();
  }

 private:
  static constexpr int kBins = 1024;
  static constexpr double kPerOctave = 35.0;  // 2^(1/35) = 2.0 % per bin
  static constexpr double kMinNs = 10.0;
  static int bin(std::int64_t ns) {
    if (ns <= kMinNs) return 0;
    int b = 1 + static_cast<int>(std::log2(static_cast<double>(ns) / kMinNs) * kPerOctave);
    return b < kBins ? b : kBins - 1;
  }
  static double centre_ns(int b) {
    return b == 0 ? kMinNs : kMinNs * std::exp2((b - 0.5) / kPerOctave);
  }
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace wbc
