#include "straight_line.hpp"

#include <algorithm>

namespace wbc {

std::vector<Footstep> straight_line_footsteps(const Footstep start[2], int steps, double stride, int first_foot,
                                              double ground_z, double step_time, double double_support_time) {
  std::vector<Footstep> plan(std::max(steps, 0));
  const double x0 = 0.5 * (start[0].pos.x() + start[1].pos.x());
  Eigen::Vector3d pos[2] = {start[0].pos, start[1].pos};
  for (int k = 0; k < steps; ++k) {
    const int f = (first_foot + k) % 2;
    const double x = x0 + (k + 1 < steps ? k + 1 : std::max(k, 0)) * stride;
    Footstep& s = plan[k];
    s.foot = f;
    s.pos = Eigen::Vector3d(steps == 1 ? x0 + stride : x, pos[f].y(), ground_z);
    s.yaw = start[f].yaw;
    s.step_time = step_time;
    s.double_support_time = double_support_time;
    pos[f] = s.pos;
  }
  return plan;
}

}  // namespace wbc
