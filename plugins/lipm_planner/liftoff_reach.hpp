#pragma once
// How far a plan asks the trailing leg to reach when it lifts off, and the LIPM height that keeps
// that reach (the planner's `max_com_reach`). A long or fast step puts the CoM far ahead of the
// foot it lifts: at the standing height the trailing leg is then straight before the swing
// starts. The reach of a lift-off is the distance from the planned CoM to the lifting sole,
// √(d² + z²), d horizontal and z the LIPM height (the posture's fold under the CoM is the same
// for every gait, so the shipped gaits' reach calibrates the limit; README "The planned CoM
// height").

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "preview_control.hpp"

namespace wbc {

struct LiftOff {
  long tick;             // plan tick at which the foot lifts off
  Eigen::Vector2d sole;  // where that sole stands (ground plane)
};

// The ZMP reference as the planner holds it: zmp[i] for tick i (the last filled one beyond),
// standing under com0 before tick 0; read every `stride` ticks (the search runs its servo at a
// coarser step than the planner: the height it finds is a plan's, not a tick's).
struct ZmpReference {
  const std::vector<Eigen::Vector2d>& zmp;
  size_t filled;
  Eigen::Vector2d com0;
  long stride = 1;
  Eigen::Vector2d operator()(long i) const {
    if (i < 0) return com0;
    return zmp[std::min(static_cast<size_t>(i * stride), filled - 1)];
  }
};

// The largest horizontal distance, over the lift-offs, from the CoM the servo with gains g plans
// (from rest at the standing CoM, pre-rolled one horizon as the planner does) to the lifting sole.
double longest_liftoff_distance(const PreviewGains& g, const ZmpReference& zmp, const std::vector<LiftOff>& lifts);

// A straight walk from standing at the origin, for a gait without footsteps (online commands):
// feet `width` apart (the left at +width/2), the left stepping first, footsteps as the straight
// line puts them (footsteps/straight_line.hpp; no closing step); the ZMP from the origin to the right sole over initial_ds, on the support
// sole in single support, moving linearly to the landed foot in double support, between the feet
// after the last step. Ticks of dt.
struct StraightWalk {
  std::vector<Eigen::Vector2d> zmp;
  std::vector<LiftOff> lifts;
};
StraightWalk straight_walk(double stride, double width, double step_time, double ds, double initial_ds, int steps, double dt);

struct ReachHeight {
  double z;      // the LIPM height chosen
  double reach;  // the plan's largest lift-off reach √(d² + z²) at the standing height
};

// The highest LIPM height, at most standing_z and at least standing_z − max_lowering, at which
// every lift-off's reach is at most max_reach; gains(z) gives the servo's gains at height z.
// d depends on z through the gains: a few fixed-point steps z ← √(max_reach² − d(z)²).
template <class GainsAt>
ReachHeight height_for_reach(double standing_z, double max_reach, double max_lowering, const GainsAt& gains,
                             const ZmpReference& zmp, const std::vector<LiftOff>& lifts) {
  ReachHeight r{standing_z, 0.0};
  double d = longest_liftoff_distance(gains(standing_z), zmp, lifts);
  r.reach = std::hypot(d, standing_z);
  for (int it = 0; it < 4 && std::hypot(d, r.z) > max_reach * (1 + 1e-9); ++it) {
    const double z = std::max(standing_z - max_lowering, std::sqrt(std::max(0.0, max_reach * max_reach - d * d)));
    const bool settled = std::fabs(z - r.z) < 1e-4;
    r.z = z;
    if (settled || z <= standing_z - max_lowering) break;
    d = longest_liftoff_distance(gains(z), zmp, lifts);
  }
  return r;
}

}  // namespace wbc
