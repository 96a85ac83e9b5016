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

// The servo's state on both axes: [c, ċ, c̈] and the ZMP error's running sum.
struct PreviewState {
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), y = Eigen::Vector3d::Zero();
  double ex = 0, ey = 0;
};

// One step of the servo from tick k to k + 1; zmp_at(i) is the reference at tick i (any i ≥ k).
template <class ZmpAt>
void preview_advance(const PreviewGains& g, long k, const ZmpAt& zmp_at, PreviewState& s) {
  const Eigen::Vector2d pk = zmp_at(k);
  s.ex += g.C.dot(s.x) - pk.x();
  s.ey += g.C.dot(s.y) - pk.y();
  double preview_x = 0, preview_y = 0;
  const int N = static_cast<int>(g.Gp.size());
  for (int j = 1; j <= N; ++j) {
    const Eigen::Vector2d p = zmp_at(k + j);
    preview_x += g.Gp[j - 1] * p.x();
    preview_y += g.Gp[j - 1] * p.y();
  }
  const Eigen::Vector2d pN = zmp_at(k + N);
  preview_x += g.Gtail * pN.x();
  preview_y += g.Gtail * pN.y();
  const double ux = -g.Gi * s.ex - g.Gx.dot(s.x) - preview_x;
  const double uy = -g.Gi * s.ey - g.Gx.dot(s.y) - preview_y;
  s.x = g.A * s.x + g.B * ux;
  s.y = g.A * s.y + g.B * uy;
}

}  // namespace wbc
