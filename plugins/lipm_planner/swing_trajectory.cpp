#include "swing_trajectory.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace wbc {

Quintic Quintic::make(double p0, double v0, double a0, double p1, double v1, double a1, double T) {
  Quintic q;
  q.c[0] = p0;
  q.c[1] = v0;
  q.c[2] = a0 / 2;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix3d M;
  M << T3, T4, T5, 3 * T2, 4 * T3, 5 * T4, 6 * T, 12 * T2, 20 * T3;
  Eigen::Vector3d rhs(p1 - (p0 + v0 * T + a0 * T2 / 2), v1 - (v0 + a0 * T), a1 - a0);
  Eigen::Vector3d s = M.partialPivLu().solve(rhs);
  q.c[3] = s[0];
  q.c[4] = s[1];
  q.c[5] = s[2];
  return q;
}

void Quintic::eval(double t, double& p, double& v, double& a) const {
  p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
  a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
}

void SwingTrajectory::plan(const Eigen::Vector3d& s, const Eigen::Vector3d& e, double T, double lift,
                           double vtd, double heel_pitch) {
  T_ = T;
  heel_ = heel_pitch;
  pitch_up_ = Quintic::make(0, 0, 0, heel_pitch, 0, 0, (kPitchTop - kPitchStart) * T);
  pitch_down_ = Quintic::make(heel_pitch, 0, 0, 0, 0, 0, (1 - kPitchTop) * T);
  x_ = Quintic::make(s.x(), 0, 0, e.x(), 0, 0, T);
  y_ = Quintic::make(s.y(), 0, 0, e.y(), 0, 0, T);
  const double top = std::max(s.z(), e.z()) + lift;
  z_up_ = Quintic::make(s.z(), 0, 0, top, 0, 0, T / 2);
  z_down_ = Quintic::make(top, 0, 0, e.z(), vtd, 0, T / 2);
}

void SwingTrajectory::eval(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const {
  t = std::clamp(t, 0.0, T_);
  x_.eval(t, p.x(), v.x(), a.x());
  y_.eval(t, p.y(), v.y(), a.y());
  if (t < T_ / 2) z_up_.eval(t, p.z(), v.z(), a.z());
  else z_down_.eval(t - T_ / 2, p.z(), v.z(), a.z());
}


void SwingTrajectory::eval_pitch(double t, double& angle, double& rate, double& acc) const {
  angle = rate = acc = 0;
  if (heel_ == 0) return;
  t = std::clamp(t, 0.0, T_);
  if (t >= kPitchTop * T_) pitch_down_.eval(t - kPitchTop * T_, angle, rate, acc);
  else if (t > kPitchStart * T_) pitch_up_.eval(t - kPitchStart * T_, angle, rate, acc);
}

}  // namespace wbc
