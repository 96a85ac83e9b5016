#include "liftoff_reach.hpp"

#include <cmath>

#include "straight_line.hpp"

namespace wbc {

double longest_liftoff_distance(const PreviewGains& g, const ZmpReference& zmp, const std::vector<LiftOff>& lifts) {
  PreviewState s;
  s.x << zmp.com0.x(), 0, 0;
  s.y << zmp.com0.y(), 0, 0;
  long k = -static_cast<long>(g.Gp.size());
  double longest = 0;
  for (const LiftOff& l : lifts) {
    for (; k < l.tick; ++k) preview_advance(g, k, zmp, s);
    longest = std::max(longest, std::hypot(s.x[0] - l.sole.x(), s.y[0] - l.sole.y()));
  }
  return longest;
}

StraightWalk straight_walk(double stride, double width, double step_time, double ds, double initial_ds, int steps, double dt) {
  StraightWalk w;
  Footstep start[2];
  start[0].pos = Eigen::Vector3d(0, width / 2, 0);
  start[1].pos = Eigen::Vector3d(0, -width / 2, 0);
  // One step more than walked: the straight line's last footstep closes the feet, and this walk goes on.
  const std::vector<Footstep> plan = straight_line_footsteps(start, steps + 1, stride, 0, 0.0, step_time, ds);
  auto footstep = [&](int k) {  // footstep k (k < 0: the standing feet, −2 left, −1 right)
    const Eigen::Vector3d& p = k < 0 ? start[k + 2].pos : plan[static_cast<size_t>(k)].pos;
    return Eigen::Vector2d(p.x(), p.y());
  };
  const long n = std::lround((initial_ds + steps * step_time + 1.0) / dt);
  w.zmp.resize(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    Eigen::Vector2d& z = w.zmp[static_cast<size_t>(i)];
    if (t < initial_ds) {
      z = (t / initial_ds) * footstep(-1);
      continue;
    }
    const int k = std::min(static_cast<int>((t - initial_ds) / step_time), steps);
    if (k >= steps) {
      z = 0.5 * (footstep(steps - 1) + footstep(steps - 2));
      continue;
    }
    const double ts = t - initial_ds - k * step_time, ss = step_time - ds;
    const Eigen::Vector2d support = footstep(k - 1);
    z = ts < ss ? support : support + ((ts - ss) / ds) * (footstep(k) - support);
  }
  for (int k = 0; k < steps; ++k) w.lifts.push_back({std::lround((initial_ds + k * step_time) / dt), footstep(k - 2)});
  return w;
}

}  // namespace wbc
