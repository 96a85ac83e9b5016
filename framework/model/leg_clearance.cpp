#include "wbc/model/leg_clearance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

namespace wbc {

namespace {
// Bodies from `body` to the root (the world excluded).
std::vector<int> chain(const Model& m, int body) {
  std::vector<int> c;
  for (int b = body; b > 0; b = m.parent[b]) c.push_back(b);
  return c;
}

bool below(const Model& m, int body, int root) {
  for (int b = body; b > 0; b = m.parent[b])
    if (b == root) return true;
  return false;
}
}  // namespace

LegShapes leg_shapes(const Model& m) {
  const RobotDescription& r = m.description;
  const std::vector<int> c0 = chain(m, r.feet[0].body), c1 = chain(m, r.feet[1].body);
  LegShapes s;
  for (int k = 0; k < 2; ++k) {
    const std::vector<int>& mine = k == 0 ? c0 : c1;
    const std::vector<int>& other = k == 0 ? c1 : c0;
    int root = -1;  // the first body of this foot's chain, from the root, not on the other's
    for (auto it = mine.rbegin(); it != mine.rend(); ++it)
      if (std::find(other.begin(), other.end(), *it) == other.end()) {
        root = *it;
        break;
      }
    for (const GeomDesc& g : r.geoms) {
      if (root < 0 || g.body < 0 || !below(m, g.body, root)) continue;
      LegShape sh;
      sh.body = g.body;
      const Eigen::Matrix3d R = g.quat.toRotationMatrix();
      if (g.type == GeomDesc::Type::Capsule) {
        sh.a = g.pos - R.col(2) * g.size[1];
        sh.b = g.pos + R.col(2) * g.size[1];
        sh.radius = g.size[0];
      } else if (g.type == GeomDesc::Type::Box) {
        int i = 0;
        g.size.maxCoeff(&i);
        const int j = (i + 1) % 3, l = (i + 2) % 3;
        sh.radius = std::max(g.size[j], g.size[l]);
        const double half = std::max(g.size[i] - sh.radius, 0.0);
        sh.a = g.pos - R.col(i) * half;
        sh.b = g.pos + R.col(i) * half;
      } else {
        continue;  // spheres (joint housings, sole points) lie within these
      }
      s.leg[k].push_back(sh);
    }
  }
  return s;
}

double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-12;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > eps ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + d1 * s) - (q0 + d2 * t)).norm();
}

double leg_clearance(const Data& d, const LegShapes& shapes) {
  double best = std::numeric_limits<double>::infinity();
  for (const LegShape& l : shapes.leg[0]) {
    const Eigen::Vector3d la = d.x[l.body] + d.R[l.body] * l.a, lb = d.x[l.body] + d.R[l.body] * l.b;
    for (const LegShape& r : shapes.leg[1]) {
      const Eigen::Vector3d ra = d.x[r.body] + d.R[r.body] * r.a, rb = d.x[r.body] + d.R[r.body] * r.b;
      best = std::min(best, segment_distance(la, lb, ra, rb) - l.radius - r.radius);
    }
  }
  return best;
}

}  // namespace wbc
