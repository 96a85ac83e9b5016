#pragma once
// The desired foot impedance of eq. 1 on one axis, M (ẍ_m − ẍ_d) + B (ẋ_m − ẋ_d) + K (x_m − x_d)
// = λ, in admittance form: the offset δ = x_m − x_d obeys M δ̈ + B δ̇ + K δ = λ, driven by the
// measured contact force λ and independent of the plan. It is integrated exactly for λ held
// constant over a step (zero-order hold), so the discrete response is the continuous one sampled.

#include <Eigen/Core>

namespace wbc {

class ImpedanceFilter {
 public:
  // Throws std::invalid_argument unless M > 0, B >= 0, K >= 0, dt > 0.
  void configure(double M, double B, double K, double dt);
  void reset() { s_.setZero(); }
  // Advances one step with λ; returns the offset's acceleration at the start of the step (eq. 2:
  // ẍ_m = ẍ_d + M⁻¹(λ − B δ̇ − K δ)).
  double step(double lambda);
  double offset() const { return s_[0]; }
  double rate() const { return s_[1]; }
  double acceleration(double lambda) const { return (lambda - B_ * s_[1] - K_ * s_[0]) / M_; }

 private:
  double M_ = 1, B_ = 0, K_ = 0;
  Eigen::Matrix2d Phi_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d Gamma_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d s_ = Eigen::Vector2d::Zero();  // [δ, δ̇]
};

}  // namespace wbc
