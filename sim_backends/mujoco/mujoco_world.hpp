#pragma once
// The MuJoCo model of a robot in a scene: the robot's MJCF with the scene's ground plane and boxes
// added, compiled in memory. The MuJoCo backend simulates it; wbc_render draws it.

#include <mujoco/mujoco.h>

#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"

namespace wbc {

// Throws ConfigError when the robot file cannot be read or MuJoCo rejects the world. The caller
// owns the model (mj_deleteModel).
mjModel* load_mujoco_world(const RobotDescription& robot, const Scene& scene, double timestep, double friction);

}  // namespace wbc
