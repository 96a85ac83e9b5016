#pragma once
// Checks a footstep plan from the feet where the robot stands: each step alternates feet, stays
// within the limits' reach, turn and height of the foot in support, and puts the stepping foot on
// its own side of that foot, its footprint clear of it (no crossing, no collision). Throws
// ConfigError "file:line: message" at the first step that breaks one (file: the plan's).

#include <string>
#include <vector>

#include "footstep.hpp"

namespace wbc {

// start[k]: foot k's pose before the plan (its foot field is ignored).
void check_footsteps(const std::vector<Footstep>& plan, const Footstep start[2], const FootstepLimits& limits,
                     const std::string& file);

// The smallest gap (m) between two sole footprints (negative: they overlap, by the depth along
// the separating axis of least overlap).
double footprint_gap(const Footstep& a, const Footstep& b, const FootstepLimits& limits);

}  // namespace wbc
