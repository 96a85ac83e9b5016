#pragma once
// Keeps a rising swing leg's knee off its straight, singular pose. At a straight knee the hip and
// the knee move the foot along one line (perpendicular to the leg), and an acceleration-level task
// cannot move it along the leg. A foot that lifts off behind the body (a long stride) with its
// reference going up and forward is then pulled forward along that line, which straightens the
// knee further: the foot drags instead of rising. While the swing reference rises and the knee is
// bent less than `bend` from its lower limit (the straight knee), its acceleration is pulled
// toward bending it, ξ̈ = kp (bend − b) − kd min(ḃ, 0), with a weight growing from 0 at `bend` to
// `weight` at the straight knee, so the task fades in and out continuously.

#include <algorithm>

namespace wbc::plugins {

struct SwingKnee {
  double bend = 0.2;    // rad above the knee's lower limit; 0: off
  double weight = 4.0;  // at the straight knee
  static constexpr double kp = 200.0, kd = 20.0;  // 1/s², 1/s: ζ ≈ 0.7

  // For a knee bent by b (rad above its lower limit) at rate bd: the task's weight (0: inactive)
  // and the acceleration it asks.
  void evaluate(double b, double bd, double& w, double& acc) const {
    w = 0;
    acc = 0;
    if (bend <= 0 || b >= bend) return;
    w = weight * std::min(1.0, (bend - b) / bend);
    acc = kp * (bend - b) - kd * (bd < 0 ? bd : 0.0);
  }
};

}  // namespace wbc::plugins
