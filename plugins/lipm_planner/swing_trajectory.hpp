#pragma once
// A swing foot's path: x, y by a quintic from lift-off (zero velocity and acceleration) to the
// footstep; z by two quintics, up to `lift` above the higher end at mid-swing (zero velocity and
// acceleration there) and down to the footstep, arriving with `touchdown_velocity` (≤ 0) and zero
// acceleration. Continuous in position, velocity and acceleration.

#include <Eigen/Core>

namespace wbc {

struct Quintic {
  double c[6] = {0, 0, 0, 0, 0, 0};
  // From (p0, v0, a0) at 0 to (p1, v1, a1) at T.
  static Quintic make(double p0, double v0, double a0, double p1, double v1, double a1, double T);
  void eval(double t, double& p, double& v, double& a) const;
};

class SwingTrajectory {
 public:
  void plan(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration, double lift,
            double touchdown_velocity);
  // t in [0, duration] (clamped).
  void eval(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const;
  double duration() const { return T_; }

 private:
  Quintic x_, y_, z_up_, z_down_;
  double T_ = 0;
};

}  // namespace wbc
