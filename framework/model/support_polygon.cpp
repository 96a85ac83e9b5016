#include "wbc/model/support_polygon.hpp"

#include <algorithm>
#include <limits>

namespace wbc {

namespace {
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

SupportPolygon convex_hull(const Eigen::Vector2d* points, int count) {
  std::array<Eigen::Vector2d, SupportPolygon::kMax> p{};
  count = std::min(count, SupportPolygon::kMax);
  std::copy(points, points + count, p.begin());
  std::sort(p.begin(), p.begin() + count,
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  SupportPolygon h;
  if (count < 3) {
    for (int i = 0; i < count; ++i) h.v[h.n++] = p[i];
    return h;
  }
  std::array<Eigen::Vector2d, 2 * SupportPolygon::kMax> c{};
  int k = 0;
  for (int i = 0; i < count; ++i) {  // lower hull
    while (k >= 2 && cross(c[k - 2], c[k - 1], p[i]) <= 0) --k;
    c[k++] = p[i];
  }
  for (int i = count - 2, t = k + 1; i >= 0; --i) {  // upper hull
    while (k >= t && cross(c[k - 2], c[k - 1], p[i]) <= 0) --k;
    c[k++] = p[i];
  }
  h.n = std::min(k - 1, SupportPolygon::kMax);
  for (int i = 0; i < h.n; ++i) h.v[i] = c[i];
  return h;
}

Eigen::Vector2d clamp_to_polygon(const SupportPolygon& poly, const Eigen::Vector2d& p) {
  if (poly.n == 0) return p;
  if (poly.n == 1) return poly.v[0];
  bool inside = poly.n >= 3;
  for (int i = 0; i < poly.n && inside; ++i)
    if (cross(poly.v[i], poly.v[(i + 1) % poly.n], p) < 0) inside = false;
  if (inside) return p;
  Eigen::Vector2d best = poly.v[0];
  double best_d = std::numeric_limits<double>::infinity();
  const int edges = poly.n == 2 ? 1 : poly.n;
  for (int i = 0; i < edges; ++i) {
    const Eigen::Vector2d a = poly.v[i], b = poly.v[(i + 1) % poly.n], ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + s * ab;
    const double d = (p - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

}  // namespace wbc
