#pragma once
// How close the two legs come to each other. Neither simulator collides the robot with itself, so
// a controller that crosses its legs (a crossover step) has to check this itself. Each leg's
// capsules and boxes come from the robot description (a box as the capsule along its longest
// axis, its radius the larger of the two other half sizes: never smaller than the box across).

#include <Eigen/Core>
#include <vector>

#include "wbc/model/model.hpp"

namespace wbc {

struct LegShape {
  int body = -1;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  // segment, body frame
  double radius = 0;
};

struct LegShapes {
  std::vector<LegShape> leg[2];  // 0 left, 1 right: the capsules and boxes below the hips
};

// The shapes of the subtrees that carry each foot, below the body where the two feet's chains
// meet (none for a leg of meshes or spheres only).
LegShapes leg_shapes(const Model& m);

// The least distance between a left and a right leg shape (negative: they overlap), after
// forward_kinematics; infinity when a leg has no shape.
double leg_clearance(const Data& d, const LegShapes& shapes);

// Distance between the segments [p0, p1] and [q0, q1].
double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1);

}  // namespace wbc
