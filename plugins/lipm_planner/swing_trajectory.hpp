#pragma once
// A swing foot's path: x, y by a quintic from lift-off (zero velocity and acceleration) to the
// footstep (starting once the sole is kStepClearance above the footstep's height when it lifts off
// more than kStepUp below it; arriving when the descending sole is still `landing_height` above
// the footstep, 0 by default, so that it comes down vertically for the last of it); z by two
// quintics, up to `lift` above the higher end at `apex_phase` of the swing (zero velocity and
// acceleration there) and down to the footstep, arriving with `touchdown_velocity` (≤ 0) and zero
// acceleration.
// Continuous in position, velocity and acceleration.
// Heel strike: the sole pitches toe-up by `heel_pitch` (rad) about its y axis over the middle of
// the descent and back to flat at the touchdown (two quintics), so that a foot meeting ground
// earlier than planned meets it with the heel first and rolls onto it.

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
  // The heel strike's toe-up pitch for a swing of duration T: heel_pitch for a swing of
  // reference_T (to rounding) or longer; a shorter one descends faster and gets heel_pitch ×
  // reference_T / T, so that the toe of a foot meeting ground early comes down as long after its
  // heel (reference_T 0: heel_pitch at any duration).
  static double heel_pitch_for(double heel_pitch, double reference_T, double T);
  void plan(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double duration, double lift,
            double touchdown_velocity, double heel_pitch = 0, double landing_height = 0, double apex_phase = 0.5);
  // t in [0, duration] (clamped).
  void eval(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) const;
  // The toe-up pitch angle (rad, ≥ 0), its rate and acceleration at t.
  void eval_pitch(double t, double& angle, double& rate, double& acc) const;
  double duration() const { return T_; }
  // For a foot that has passed its footstep without finding the ground (tau ≥ 0 from then): from
  // its measured height z0 and vertical velocity v0, the sole keeps descending, its velocity
  // blending (smoothstep over kSeekBlend) to −descent_speed, down to floor_z where it stops; x, y
  // stay at the footstep.
  void eval_seek(double tau, double z0, double v0, double descent_speed, double floor_z, Eigen::Vector3d& p,
                 Eigen::Vector3d& v, Eigen::Vector3d& a) const;
  // Meanwhile it turns toe up again by heel_pitch over the same blend, so that the ground it finds
  // meets its heel first.
  void eval_seek_pitch(double tau, double& angle, double& rate, double& acc) const;
  static constexpr double kSeekBlend = 0.05;  // s
  static constexpr double kStepClearance = 0.01, kStepUp = 0.02;  // m

 private:
  Quintic x_, y_, z_up_, z_down_, pitch_up_, pitch_down_;
  double T_ = 0, t_apex_ = 0, heel_ = 0, t_xy_ = 0, t_land_ = 0;  // t_xy_, t_land_: when x, y start and stop moving
  static constexpr double kPitchStart = 0.4, kPitchTop = 0.75;  // fractions of the swing
};

}  // namespace wbc
