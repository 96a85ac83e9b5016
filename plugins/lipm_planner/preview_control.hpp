#pragma once
// ZMP preview control on the cart-table (LIPM) model, Kajita et al. 2003 in Katayama's servo form:
// state x = [c, ċ, c̈] per axis, input the CoM jerk, output the ZMP p = c − (z_c / g) c̈;
//   u_k = −G_i Σ_{i≤k} (p_i − p_ref,i) − G_x x_k − Σ_{j=1..N} G_p(j) p_ref,k+j − G_tail p_ref,k+N.
// Gains come from the discrete algebraic Riccati equation of the system augmented with the ZMP
// error, solved by the structure-preserving doubling algorithm.

#include <Eigen/Core>
#include <vector>

namespace wbc {

struct PreviewGains {
  double Gi = 0;               // integral of the ZMP error
  Eigen::RowVector3d Gx;       // state feedback
  std::vector<double> Gp;      // preview gains for p_ref(k + 1) ... p_ref(k + N)
  // The gains beyond the horizon, summed, for a reference that stays at p_ref(k + N):
  // G_tail = −(G_x[0] + Σ G_p), so a robot at rest over a constant reference stays at rest
  // wherever it is (the truncated sum alone breaks that translation invariance).
  double Gtail = 0;
  Eigen::Matrix3d A;           // the discrete cart-table model
  Eigen::Vector3d B;
  Eigen::RowVector3d C;
};

// dt: step; zc: CoM height; g: gravity; preview_time: N = round(preview_time / dt).
PreviewGains compute_preview_gains(double dt, double zc, double g, double preview_time, double Qe, double R);

}  // namespace wbc
