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

double SwingTrajectory::heel_pitch_for(double heel_pitch, double reference_T, double T) {
  if (reference_T <= 0 || !(T < reference_T * (1 - 1e-9))) return heel_pitch;
  return heel_pitch * reference_T / T;
}

void SwingTrajectory::plan(const Eigen::Vector3d& s, const Eigen::Vector3d& e, double T, double lift,
                           double vtd, double heel_pitch, double landing_height, double apex_phase) {
  T_ = T;
  t_apex_ = apex_phase * T;
  heel_ = heel_pitch;
  pitch_up_ = Quintic::make(0, 0, 0, heel_pitch, 0, 0, (kPitchTop - kPitchStart) * T);
  pitch_down_ = Quintic::make(heel_pitch, 0, 0, 0, 0, 0, (1 - kPitchTop) * T);
  const double top = std::max(s.z(), e.z()) + lift;
  z_up_ = Quintic::make(s.z(), 0, 0, top, 0, 0, t_apex_);
  z_down_ = Quintic::make(top, 0, 0, e.z(), vtd, 0, T - t_apex_);
  // A foot lifting off more than kStepUp below its footstep (out of a pit) first rises clear of
  // the footstep's height, then moves across, so that its toe does not catch the edge it steps
  // over. Below kStepUp the lift leads the advance enough on its own: near lift-off z rises
  // 8 (top − s_z) / (e_x − s_x) times as fast as x (≈ 1.5 for the default lift and stride), so the
  // toe clears an edge a centimetre ahead.
  t_xy_ = 0;
  if (s.z() < e.z() - kStepUp && top > e.z() + kStepClearance) {
    double lo = 0, hi = t_apex_, p, v, a;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      z_up_.eval(mid, p, v, a);
      (p < e.z() + kStepClearance ? lo : hi) = mid;
    }
    t_xy_ = hi;
  }
  // The sole arrives over its footstep while still landing_height above it and comes down
  // vertically from there: ground met up to that much above the footstep is met by a foot that
  // no longer moves across (it would slide on it, braked by friction alone).
  t_land_ = T;
  const double land = std::min(landing_height, top - e.z());
  if (land > 0) {
    double lo = 0, hi = T - t_apex_, p, v, a;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      z_down_.eval(mid, p, v, a);
      (p > e.z() + land ? lo : hi) = mid;
    }
    t_land_ = std::max(t_apex_ + lo, t_xy_ + 0.5 * (T - t_xy_));
  }
  x_ = Quintic::make(s.x(), 0, 0, e.x(), 0, 0, t_land_ - t_xy_);
  y_ = Quintic::make(s.y(), 0, 0, e.y(), 0, 0, t_land_ - t_xy_);
}

void SwingTrajectory::eval(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const {
  t = std::clamp(t, 0.0, T_);
  const double txy = std::clamp(t, t_xy_, t_land_) - t_xy_;
  x_.eval(txy, p.x(), v.x(), a.x());
  y_.eval(txy, p.y(), v.y(), a.y());
  if (t < t_apex_) z_up_.eval(t, p.z(), v.z(), a.z());
  else z_down_.eval(t - t_apex_, p.z(), v.z(), a.z());
}

void SwingTrajectory::eval_seek(double tau, double z0, double v0, double descent_speed, double floor_z,
                                Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const {
  eval(T_, p, v, a);
  v.setZero();
  a.setZero();
  // v(τ) = v0 + Δv·s(x), x = τ / kSeekBlend, s(x) = 3x² − 2x³, Δv = −descent_speed − v0; z its
  // integral from z0, with ∫₀ˣ s = x³ − x⁴/2 (= 1/2 at x = 1).
  const double dv = -descent_speed - v0, x = tau / kSeekBlend;
  if (x < 1) {
    p.z() = z0 + v0 * tau + dv * kSeekBlend * (x * x * x - 0.5 * x * x * x * x);
    v.z() = v0 + dv * x * x * (3 - 2 * x);
    a.z() = dv / kSeekBlend * 6 * x * (1 - x);
  } else {
    p.z() = z0 + v0 * kSeekBlend + dv * kSeekBlend * 0.5 - descent_speed * (tau - kSeekBlend);
    v.z() = -descent_speed;
  }
  if (p.z() <= floor_z) {
    p.z() = floor_z;
    v.z() = a.z() = 0;
  }
}

void SwingTrajectory::eval_seek_pitch(double tau, double& angle, double& rate, double& acc) const {
  const double x = std::clamp(tau / kSeekBlend, 0.0, 1.0);
  angle = heel_ * x * x * (3 - 2 * x);
  rate = x > 0 && x < 1 ? heel_ * 6 * x * (1 - x) / kSeekBlend : 0;
  acc = x > 0 && x < 1 ? heel_ * (6 - 12 * x) / (kSeekBlend * kSeekBlend) : 0;
}

void SwingTrajectory::eval_pitch(double t, double& angle, double& rate, double& acc) const {
  angle = rate = acc = 0;
  if (heel_ == 0) return;
  t = std::clamp(t, 0.0, T_);
  if (t >= kPitchTop * T_) pitch_down_.eval(t - kPitchTop * T_, angle, rate, acc);
  else if (t > kPitchStart * T_) pitch_up_.eval(t - kPitchStart * T_, angle, rate, acc);
}

}  // namespace wbc
