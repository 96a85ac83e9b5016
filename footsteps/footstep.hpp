#pragma once
// A footstep of a walking plan, and the limits a plan is checked against before it runs.
// World frame; the pose is the sole centre's (its site on the robot), yaw about z.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace wbc {

struct Footstep {
  int foot = 0;                    // 0 left, 1 right
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  double yaw = 0;                  // rad
  double step_time = 0.7;          // s, the step: single support, then double support
  double double_support_time = 0.14;
  int line = 0;                    // line in its plan file (0: generated)
};

// Where a plan may put the feet, relative to the foot in support when a step is taken.
struct FootstepLimits {
  double max_reach = 0.6;          // m, horizontal distance between the feet after a step
  double max_yaw_change = 0.7854;  // rad (45°): a foot's turn in one step, and the angle between the feet
  double max_height_change = 0.2;  // m, between the feet
  Eigen::Vector2d sole_half_size{0.1, 0.05};  // m, the sole's footprint (x, y half sizes)
  Eigen::Vector2d sole_centre = Eigen::Vector2d::Zero();  // footprint centre in the sole frame
  double clearance = 0.01;         // m, the smallest gap between the two footprints
};

}  // namespace wbc
