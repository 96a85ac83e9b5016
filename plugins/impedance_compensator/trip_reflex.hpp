#pragma once
// A swing foot that meets something on its way up (beyond the paper; the elevating strategy of
// human gait after a trip early in the swing). A trip: the contact flag comes on before the
// compensator's landing checks start (`detect_after` of the swing), after the foot has been free
// with its reference kArmHeight above where it lifted off (a sole on a surface tilted 15° spans
// ±2.8 cm: a foot chattering on, or dragging over, the surface it leaves is not a trip; nor is a
// contact it carried from its lift-off). A foot that pushed on would press itself against what
// it met, and the friction there would hold it down: so its horizontal reference stops, kBackOff
// back from where it was, for `time` while the foot rises by `lift`, and as long after that as the
// foot still touches (until the fade); then it catches up with the plan over `catch_up`
// (a quintic continuous in position, velocity and acceleration), and the lift fades out over the
// descent (swing phase kFadeStart to kFadeEnd), so that the foot lands where and when the plan puts
// it down. Once per swing. Late in the swing a contact is a landing: the compensator's.

#include "swing_trajectory.hpp"  // Quintic
#include "wbc/types/references.hpp"

namespace wbc {

struct TripReflexParams {
  double lift = 0.05;      // m; 0: off
  double time = 0.08;      // s: the horizontal hold, and the rise
  double catch_up = 0.12;  // s
};

class TripReflex {
 public:
  void configure(const TripReflexParams& p);
  void reset();  // a new swing (or none)
  // One tick of a swing: `plan` is the reference coming in, `out` the one going out (the same on
  // entry; the reflex adds to it only after a trip). `contact`: the foot's confirmed contact flag.
  void update(double time, double dt, const SwingFootReference& plan, bool contact, double detect_after,
              SwingFootReference& out);
  bool tripped() const { return tripped_; }

  static constexpr double kArmHeight = 0.03;  // m above the lift-off reference
  static constexpr double kBackOff = 0.01;    // m: held this far back from where it met the obstacle
  static constexpr double kFadeStart = 0.6, kFadeEnd = 0.9;  // swing phases

 private:
  TripReflexParams p_;
  bool started_ = false, armed_ = false, tripped_ = false, released_ = false;
  double z0_ = 0, last_phase_ = 0, phase_rate_ = 0;
  double t_trip_ = 0, t_release_ = 0, t_fade_ = 0, fade_time_ = 0;
  double hold_[2] = {0, 0};
  Quintic rise_;  // 0 to lift over time: the same for every trip
  Quintic fade_, catch_[2];
};

}  // namespace wbc
