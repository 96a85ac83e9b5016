#include "impedance_filter.hpp"

#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace wbc {

void ImpedanceFilter::configure(double M, double B, double K, double dt) {
  if (!(M > 0) || B < 0 || K < 0 || !(dt > 0)) throw std::invalid_argument("impedance needs M > 0, B, K >= 0");
  M_ = M;
  B_ = B;
  K_ = K;
  // Exact zero-order-hold discretisation from the exponential of the augmented matrix
  // [[A, b], [0, 0]] dt, A = [[0, 1], [−K/M, −B/M]], b = [0, 1/M].
  Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
  aug(0, 1) = 1;
  aug(1, 0) = -K / M;
  aug(1, 1) = -B / M;
  aug(1, 2) = 1 / M;
  const Eigen::Matrix3d e = (aug * dt).exp();
  Phi_ = e.topLeftCorner<2, 2>();
  Gamma_ = e.topRightCorner<2, 1>();
  s_.setZero();
}

double ImpedanceFilter::step(double lambda) {
  const double a = acceleration(lambda);
  s_ = Phi_ * s_ + Gamma_ * lambda;
  return a;
}

}  // namespace wbc
