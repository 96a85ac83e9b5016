#pragma once
// Footstep plan files (planner.footsteps): root <footsteps>, one
// <step foot="left|right" x="" y="" [z=""] [yaw_deg=""] [step_time=""] [double_support_time=""]/>
// per footstep (z, yaw default 0; the times default to the planner's). Every error is one line,
// "file:line: message".

#include <string>
#include <vector>

#include "footstep.hpp"

namespace wbc {

std::vector<Footstep> load_footstep_file(const std::string& path, double default_step_time,
                                         double default_double_support_time);

}  // namespace wbc
