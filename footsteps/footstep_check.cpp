#include "footstep_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "wbc/error.hpp"
#include "wbc/summary.hpp"

namespace wbc {

namespace {

const char* name(int foot) { return foot == 0 ? "left" : "right"; }
std::string deg(double rad) { return Summary::number(std::round(rad * 180.0 / std::numbers::pi * 10) / 10) + "°"; }
std::string cm(double m) { return Summary::number(std::round(m * 1000) / 10) + " cm"; }
double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

double footprint_gap(const Footstep& a, const Footstep& b, const FootstepLimits& l) {
  // Separating axes of two rectangles: the gap along the axis where they are furthest apart (a
  // lower bound of their distance; negative: overlapping).
  const Eigen::Rotation2Dd Ra(a.yaw), Rb(b.yaw);
  const Eigen::Vector2d ca = a.pos.head<2>() + Ra * l.sole_centre, cb = b.pos.head<2>() + Rb * l.sole_centre;
  const Eigen::Matrix2d A = Ra.toRotationMatrix(), B = Rb.toRotationMatrix();
  const Eigen::Vector2d h = l.sole_half_size;
  double gap = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& n : {Eigen::Vector2d(A.col(0)), Eigen::Vector2d(A.col(1)), Eigen::Vector2d(B.col(0)),
                                   Eigen::Vector2d(B.col(1))}) {
    const double ra = h.x() * std::fabs(n.dot(A.col(0))) + h.y() * std::fabs(n.dot(A.col(1)));
    const double rb = h.x() * std::fabs(n.dot(B.col(0))) + h.y() * std::fabs(n.dot(B.col(1)));
    gap = std::max(gap, std::fabs(n.dot(cb - ca)) - ra - rb);
  }
  return gap;
}

void check_footsteps(const std::vector<Footstep>& plan, const Footstep start[2], const FootstepLimits& l,
                     const std::string& file) {
  Footstep feet[2] = {start[0], start[1]};
  feet[0].foot = 0;
  feet[1].foot = 1;
  for (size_t k = 0; k < plan.size(); ++k) {
    const Footstep& s = plan[k];
    const int f = s.foot, o = 1 - f;
    const SourceLoc at{file, s.line, ""};
    const std::string step = "step " + std::to_string(k + 1) + " (" + name(f) + "): ";
    if (k > 0 && plan[k - 1].foot == f)
      throw ConfigError(at, step + "the " + name(f) + " foot steps twice in a row without the " + name(o) + " foot");
    const double turn = wrap(s.yaw - feet[f].yaw);
    if (std::fabs(turn) > l.max_yaw_change + 1e-9)
      throw ConfigError(at, step + "the foot turns " + deg(std::fabs(turn)) + " in one step (limit " +
                                deg(l.max_yaw_change) + ")");
    const double between = wrap(s.yaw - feet[o].yaw);
    if (std::fabs(between) > l.max_yaw_change + 1e-9)
      throw ConfigError(at, step + "the feet would be " + deg(std::fabs(between)) + " apart in yaw (limit " +
                                deg(l.max_yaw_change) + ")");
    const double dz = s.pos.z() - feet[o].pos.z();
    if (std::fabs(dz) > l.max_height_change + 1e-9)
      throw ConfigError(at, step + "the foot would be " + cm(std::fabs(dz)) + (dz > 0 ? " above" : " below") +
                                " the " + name(o) + " foot (limit " + cm(l.max_height_change) + ")");
    const Eigen::Vector2d d = s.pos.head<2>() - feet[o].pos.head<2>();
    if (d.norm() > l.max_reach + 1e-9)
      throw ConfigError(at, step + "beyond the leg's reach: " + cm(d.norm()) + " from the " + name(o) +
                                " foot (limit " + cm(l.max_reach) + ")");
    // Which side of the foot in support: its frame's y, positive to the left.
    const double side = (Eigen::Rotation2Dd(-feet[o].yaw) * d).y();
    if (f == 0 ? side <= 0 : side >= 0)
      throw ConfigError(at, step + "the feet cross: the " + name(f) + " foot lands " + cm(std::fabs(side)) + " to the " +
                                (side <= 0 ? "right" : "left") + " of the " + name(o) + " foot");
    Footstep placed = s;
    const double gap = footprint_gap(placed, feet[o], l);
    if (gap < l.clearance)
      throw ConfigError(at, step + "the footprints " + (gap < 0 ? "overlap" : "are " + cm(gap) + " apart") +
                                " (at least " + cm(l.clearance) + " needed)");
    feet[f] = s;
  }
}

}  // namespace wbc
