#pragma once
// The support polygon in the ground plane: the convex hull of the soles in support, and the
// point of it nearest to a given one (the ZMP a stabiliser may ask for, the ZMP reference the
// planner moves onto a sole that landed off its footstep).

#include <Eigen/Core>
#include <array>

namespace wbc {

struct SupportPolygon {
  static constexpr int kMax = 8;  // two soles of four corners
  std::array<Eigen::Vector2d, kMax> v{};  // counter-clockwise
  int n = 0;
};

// The convex hull of points[0 .. count) (count ≤ kMax; Andrew's monotone chain).
SupportPolygon convex_hull(const Eigen::Vector2d* points, int count);

// p itself when inside the polygon (or on it), else the nearest point of its boundary.
Eigen::Vector2d clamp_to_polygon(const SupportPolygon& poly, const Eigen::Vector2d& p);

}  // namespace wbc
