#pragma once
// The default plan (planner.steps, stride, first_foot): footsteps straight along x from where the
// feet stand, step k placing its foot (k + 1) strides ahead of the feet's mid-point, the last one
// closing beside the other foot; each foot keeps its y and yaw.

#include <vector>

#include "footstep.hpp"

namespace wbc {

std::vector<Footstep> straight_line_footsteps(const Footstep start[2], int steps, double stride, int first_foot,
                                              double ground_z, double step_time, double double_support_time);

}  // namespace wbc
