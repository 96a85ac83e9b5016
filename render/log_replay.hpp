#pragma once
// A --log directory read back for replay: the world it ran in (summary.json's "world": robot file,
// ground and boxes as simulated), the robot's configuration per tick (sim.state.csv), the ground
// forces on the feet and, when logged, the planner's CoM and ZMP (planner.com_ref.csv).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"

namespace wbc::render {

struct LogReplay {
  std::string dir, graph, backend;
  RobotDescription robot;
  Scene scene;
  double timestep = 0.0005, friction = 1;
  std::vector<double> time;                     // per row
  std::vector<Eigen::VectorXd> qpos;            // MuJoCo qpos (nq) per row
  std::vector<std::array<double, 12>> ground;   // left then right: force xyz, torque xyz (world, about the sole)
  std::vector<std::array<bool, 2>> contact;
  bool has_plan = false;                        // planner.com_ref.csv was logged
  std::vector<std::array<double, 4>> plan;      // com_x, com_y, zmp_x, zmp_y per row (same ticks)
  struct Footstep {
    int foot = 0;  // 0 left, 1 right
    double x = 0, y = 0, z = 0;
    double yaw = 0;  // rad
  };
  std::vector<Footstep> footsteps;              // the plan's, from the summary (when a planner ran)
  bool has_support = false;                     // planner.support.csv was logged
  std::vector<std::array<bool, 2>> support;     // the plan's support feet per row

  // The last row at or before t (the first row before the log starts).
  int row_at(double t) const;
  double end_time() const { return time.empty() ? 0 : time.back(); }
};

// Throws UsageError naming the file (and line) for a missing or malformed log.
LogReplay read_log(const std::string& dir);

}  // namespace wbc::render
