#pragma once
// The robot standing still in its description's stand keyframe, as a simulator would report it:
// the state tests feed to components driven by hand.

#include "wbc/model/robot_description.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::test {

inline RobotState standing_state(const RobotDescription& robot) {
  RobotState s;
  s.nj = static_cast<int>(robot.joints.size());
  for (int i = 0; i < 3; ++i) s.base_pos[i] = robot.q_stand[i];
  for (int i = 0; i < 4; ++i) s.base_quat[i] = robot.q_stand[3 + i];
  for (int j = 0; j < s.nj; ++j) s.q[j] = robot.q_stand[robot.joints[j].qadr];
  return s;
}

}  // namespace wbc::test
