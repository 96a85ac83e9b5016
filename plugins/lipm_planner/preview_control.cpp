#include "preview_control.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace wbc {

PreviewGains compute_preview_gains(double dt, double zc, double g, double preview_time, double Qe, double R) {
  PreviewGains k;
  k.A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
  k.B << dt * dt * dt / 6, dt * dt / 2, dt;
  k.C << 1, 0, -zc / g;
  // Augmented system: [e_k; Δx_k], e the ZMP error.
  Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
  At(0, 0) = 1;
  At.block<1, 3>(0, 1) = k.C * k.A;
  At.block<3, 3>(1, 1) = k.A;
  Eigen::Vector4d Bt;
  Bt << k.C * k.B, k.B;
  Eigen::Matrix4d Qt = Eigen::Matrix4d::Zero();
  Qt(0, 0) = Qe;
  // Doubling: A_{k+1} = A_k W A_k, G_{k+1} = G_k + A_k W G_k A_kᵀ, H_{k+1} = H_k + A_kᵀ H_k W A_k,
  // W = (I + G_k H_k)⁻¹; H_k converges (quadratically) to the Riccati solution P.
  Eigen::Matrix4d Ak = At, Gk = Bt * Bt.transpose() / R, Hk = Qt;
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  for (int it = 0; it < 200; ++it) {
    const Eigen::Matrix4d W = (I + Gk * Hk).inverse();
    const Eigen::Matrix4d An = Ak * W * Ak;
    const Eigen::Matrix4d Gn = Gk + Ak * W * Gk * Ak.transpose();
    const Eigen::Matrix4d Hn = Hk + Ak.transpose() * Hk * W * Ak;
    const double change = (Hn - Hk).norm() / std::max(1e-300, Hn.norm());
    Ak = An;
    Gk = Gn;
    Hk = Hn;
    if (change < 1e-15) break;
  }
  // The doubling loses accuracy to the ill-conditioning of G = B̃B̃ᵀ/R (R is tiny); a few
  // fixed-point Riccati steps from its answer restore full precision.
  Eigen::Matrix4d P = 0.5 * (Hk + Hk.transpose());
  for (int it = 0; it < 1000000; ++it) {
    const double sp = R + Bt.dot(P * Bt);
    const Eigen::Matrix4d Pn =
        At.transpose() * P * At - (At.transpose() * P * Bt) * (Bt.transpose() * P * At) / sp + Qt;
    const double change = (Pn - P).norm() / Pn.norm();
    P = 0.5 * (Pn + Pn.transpose());
    if (change < 1e-15) break;
  }
  const double s = R + Bt.dot(P * Bt);
  const Eigen::RowVector4d K = Bt.transpose() * P * At / s;
  k.Gi = K(0);
  k.Gx = K.tail<3>();
  // Preview gains: G_p(1) = −G_i, G_p(j) = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ X_{j−1} with X_1 = −Acᵀ P Ĩ,
  // X_j = Acᵀ X_{j−1}, Ac = Ã − B̃ K (sign convention: u = −Σ G_p(j) p_ref(k + j)).
  const Eigen::Matrix4d Ac = At - Bt * K;
  const int N = static_cast<int>(std::lround(preview_time / dt));
  if (N < 1) throw std::invalid_argument("preview time shorter than one step");
  k.Gp.resize(N);
  Eigen::Vector4d X = -Ac.transpose() * P * Eigen::Vector4d::UnitX();
  k.Gp[0] = -k.Gi;
  for (int j = 1; j < N; ++j) {
    k.Gp[j] = Bt.dot(X) / s;
    X = Ac.transpose() * X;
  }
  double sum = 0;
  for (double gp : k.Gp) sum += gp;
  k.Gtail = -(k.Gx(0) + sum);
  return k;
}

}  // namespace wbc
