#include "goldfarb_idnani.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <cmath>
#include <limits>

namespace wbc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

void GoldfarbIdnani::resize(int n, int meq, int mineq) {
  n_ = n;
  meq_ = meq;
  mineq_ = mineq;
  mi_ = mineq + 2 * n;
  L_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  xw_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  u_.setZero(n + 1);
  work_.setZero(n);
  x0_.setZero(n);
  res_.setZero(std::max(meq, 1));
  D_.setZero(n, std::max(meq, 1));
  eq_rows_.reserve(meq);
  active_.assign(n + 1, 0);
  is_active_.assign(mi_, 0);
  excluded_.assign(mi_, 0);
  warm_.clear();
  warm_.reserve(n);
  lambda_eq_.setZero(meq);
  mu_.setZero(mineq);
  mu_lb_.setZero(n);
  mu_ub_.setZero(n);
}

double GoldfarbIdnani::normal_dot(const QpProblem& p, int k, const Eigen::VectorXd& v) const {
  if (k < mineq_) return p.C.row(k).dot(v);
  if (k < mineq_ + n_) return v[k - mineq_];
  return -v[k - mineq_ - n_];
}

double GoldfarbIdnani::slack(const QpProblem& p, int k, const Eigen::VectorXd& x) const {
  if (k < mineq_) return p.C.row(k).dot(x) - p.d[k];
  if (k < mineq_ + n_) return x[k - mineq_] - p.lb[k - mineq_];
  return p.ub[k - mineq_ - n_] - x[k - mineq_ - n_];
}

void GoldfarbIdnani::normal_times_J(const QpProblem& p, int k) {
  if (k < mineq_) d_.noalias() = J_.transpose() * p.C.row(k).transpose();
  else if (k < mineq_ + n_) d_ = J_.row(k - mineq_).transpose();
  else d_ = -J_.row(k - mineq_ - n_).transpose();
}

void GoldfarbIdnani::step_direction() {
  const int m = n_ - q_;
  z_.noalias() = J_.rightCols(m) * d_.tail(m);
  if (q_ > 0) {
    r_.head(q_) = d_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
  }
}

// Appends the constraint whose Jᵀn is in d_: rotates d_[q+1..] into d_[q] (J's columns follow),
// then d_[0..q] is R's new column. False when the constraint depends on the active ones.
bool GoldfarbIdnani::add_constraint() {
  for (int j = n_ - 1; j > q_; --j) {
    double c = d_[j - 1], s = d_[j];
    const double h = std::hypot(c, s);
    if (h < kEps) continue;
    d_[j] = 0.0;
    c /= h;
    s /= h;
    if (c < 0) {
      c = -c;
      s = -s;
      d_[j - 1] = -h;
    } else {
      d_[j - 1] = h;
    }
    // Rotate columns j-1, j of J (vectorised): a = c t1 + s t2, t2' = s t1 − c t2.
    auto c1 = J_.col(j - 1).array();
    auto c2 = J_.col(j).array();
    work_.array() = c * c1 + s * c2;
    c2 = s * c1 - c * c2;
    c1 = work_.array();
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  ++q_;
  if (std::fabs(d_[q_ - 1]) <= 1e-12 * r_norm_) return false;
  r_norm_ = std::max(r_norm_, std::fabs(d_[q_ - 1]));
  return true;
}

// Removes an active inequality; restores R's triangular form with Givens rotations on its rows
// (J's columns follow). u_[q] (the entering constraint's multiplier) moves down with the rest.
void GoldfarbIdnani::delete_constraint(int constraint) {
  int qq = -1;
  for (int i = 0; i < q_; ++i)
    if (active_[i] == constraint) {
      qq = i;
      break;
    }
  if (qq < 0) return;
  for (int i = qq; i < q_ - 1; ++i) {
    active_[i] = active_[i + 1];
    u_[i] = u_[i + 1];
    R_.col(i).head(i + 2) = R_.col(i + 1).head(i + 2);
  }
  active_[q_ - 1] = active_[q_];
  u_[q_ - 1] = u_[q_];
  active_[q_] = 0;
  u_[q_] = 0.0;
  R_.col(q_ - 1).head(q_).setZero();
  --q_;
  for (int j = qq; j < q_; ++j) {
    double c = R_(j, j), s = R_(j + 1, j);
    const double h = std::hypot(c, s);
    if (h < kEps) continue;
    c /= h;
    s /= h;
    R_(j + 1, j) = 0.0;
    if (c < 0) {
      R_(j, j) = -h;
      c = -c;
      s = -s;
    } else {
      R_(j, j) = h;
    }
    for (int k = j + 1; k < q_; ++k) {
      const double t1 = R_(j, k), t2 = R_(j + 1, k);
      R_(j, k) = c * t1 + s * t2;
      R_(j + 1, k) = s * t1 - c * t2;
    }
    auto c1 = J_.col(j).array();
    auto c2 = J_.col(j + 1).array();
    work_.array() = c * c1 + s * c2;
    c2 = s * c1 - c * c2;
    c1 = work_.array();
  }
}

bool GoldfarbIdnani::add_equalities_block(const QpProblem& p, Eigen::VectorXd& x) {
  // Rows that are exactly zero are trivially satisfied (b = 0) or infeasible (left to the
  // sequential path, which reports it).
  eq_rows_.clear();
  for (int i = 0; i < meq_; ++i) {
    if (p.A.row(i).cwiseAbs().maxCoeff() > 0.0) eq_rows_.push_back(i);
    else if (p.b[i] != 0.0) return false;
  }
  const int k = static_cast<int>(eq_rows_.size());
  if (k == 0) return true;
  if (k > n_) return false;
  // Jᵀa ends where a's last entry outside the dense block is (J is block diagonal here): rows
  // with shorter support first, so their reflections touch fewer columns of J.
  auto support_end = [&](int row) {
    for (int c = n_ - 1; c >= dense_; --c)
      if (p.A(row, c) != 0.0) return c;
    return dense_ - 1;
  };
  for (int a = 1; a < k; ++a)  // insertion sort by support end, stable
    for (int b = a; b > 0 && support_end(eq_rows_[b]) < support_end(eq_rows_[b - 1]); --b)
      std::swap(eq_rows_[b], eq_rows_[b - 1]);
  auto D = D_.leftCols(k);
  for (int j = 0; j < k; ++j) D.col(j).noalias() = J_.transpose() * p.A.row(eq_rows_[j]).transpose();
  // Householder QR of D; the same reflections applied to J from the right keep Jᵀ N_A = [R; 0].
  double rmax = 0.0;
  for (int j = 0; j < k; ++j) {
    const int len = std::max(support_end(eq_rows_[j]), j) - j + 1;
    double tau, beta;
    auto col = D.col(j).segment(j, len);
    col.makeHouseholderInPlace(tau, beta);
    D(j, j) = beta;
    if (j + 1 < k)
      D.block(j, j + 1, len, k - j - 1).applyHouseholderOnTheLeft(col.tail(len - 1), tau, work_.data());
    J_.middleCols(j, len).applyHouseholderOnTheRight(col.tail(len - 1), tau, work_.data());
    rmax = std::max(rmax, std::fabs(beta));
  }
  for (int j = 0; j < k; ++j)
    if (std::fabs(D(j, j)) <= 1e-12 * std::max(1.0, rmax)) {
      // Rank deficient: undo by refactoring J from scratch and let the sequential path decide.
      J_.setZero();
      auto J1 = J_.topLeftCorner(dense_, dense_);
      J1.setIdentity();
      L_.topLeftCorner(dense_, dense_).triangularView<Eigen::Lower>().transpose().solveInPlace(J1);
      for (int i = dense_; i < n_; ++i) J_(i, i) = 1.0 / L_(i, i);
      return false;
    }
  R_.topLeftCorner(k, k) = D.topRows(k).triangularView<Eigen::Upper>();
  // x = x0 + J1 R⁻ᵀ (b − A x0), u = R⁻¹ R⁻ᵀ (b − A x0).
  auto res = res_.head(k);
  for (int j = 0; j < k; ++j) res[j] = p.b[eq_rows_[j]] - p.A.row(eq_rows_[j]).dot(x);
  R_.topLeftCorner(k, k).triangularView<Eigen::Upper>().transpose().solveInPlace(res);
  x.noalias() += J_.leftCols(k) * res;
  R_.topLeftCorner(k, k).triangularView<Eigen::Upper>().solveInPlace(res);
  u_.head(k) = res;
  for (int j = 0; j < k; ++j) active_[j] = -1 - eq_rows_[j];
  q_ = k;
  r_norm_ = std::max(1.0, rmax);
  z_.noalias() = p.H * x;
  f_ = 0.5 * x.dot(z_) + p.g.dot(x);
  iterations_ += k;
  return true;
}

void GoldfarbIdnani::collect_multipliers(const QpProblem&) {
  lambda_eq_.setZero();
  mu_.setZero();
  mu_lb_.setZero();
  mu_ub_.setZero();
  for (int i = 0; i < q_; ++i) {
    const int a = active_[i];
    if (a < 0) lambda_eq_[-1 - a] = u_[i];
    else if (a < mineq_) mu_[a] = u_[i];
    else if (a < mineq_ + n_) mu_lb_[a - mineq_] = u_[i];
    else mu_ub_[a - mineq_ - n_] = u_[i];
  }
}

QpStatus GoldfarbIdnani::solve(const QpProblem& p, Eigen::Ref<Eigen::VectorXd> x_out, bool warm) {
  iterations_ = 0;
  q_ = 0;
  r_norm_ = 1.0;
  std::fill(is_active_.begin(), is_active_.end(), 0);
  std::fill(excluded_.begin(), excluded_.end(), 0);
  if (!p.H.allFinite() || !p.g.allFinite()) return QpStatus::NumericalFailure;

  // H = L Lᵀ, J = L⁻ᵀ, x = −H⁻¹ g.
  // Cost structures of whole-body QPs have a diagonal trailing block (force regularisation):
  // factor only the dense leading block nd x nd, the rest is a square root.
  int nd = n_;
  while (nd > 0) {
    const int c = nd - 1;
    if (c > 0 && (p.H.col(c).head(c).cwiseAbs().maxCoeff() != 0.0 ||
                  p.H.row(c).head(c).cwiseAbs().maxCoeff() != 0.0))
      break;
    if (!(p.H(c, c) > 0.0)) return QpStatus::NumericalFailure;
    --nd;
  }
  dense_ = nd;
  J_.setZero();  // L_ and R_ are only read where written (triangles, the diagonal tail)
  auto L1 = L_.topLeftCorner(nd, nd);
  L1 = p.H.topLeftCorner(nd, nd);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L1);
  if (nd > 0 && llt.info() != Eigen::Success) return QpStatus::NumericalFailure;
  for (int i = nd; i < n_; ++i) L_(i, i) = std::sqrt(p.H(i, i));
  auto J1 = J_.topLeftCorner(nd, nd);
  J1.setIdentity();
  if (nd > 0) L1.triangularView<Eigen::Lower>().transpose().solveInPlace(J1);  // J = L⁻ᵀ
  for (int i = nd; i < n_; ++i) J_(i, i) = 1.0 / L_(i, i);
  Eigen::VectorXd& x = xw_;
  x = -p.g;
  if (nd > 0) llt.solveInPlace(x.head(nd));
  for (int i = nd; i < n_; ++i) x[i] /= p.H(i, i);
  f_ = 0.5 * p.g.dot(x);

  // Equalities: all at once when independent, else in order, where a dependent one is
  // redundant when already satisfied and infeasible when not.
  const bool block = add_equalities_block(p, x);
  for (int i = 0; i < meq_ && !block; ++i) {
    d_.noalias() = J_.transpose() * p.A.row(i).transpose();
    step_direction();
    const double s = p.A.row(i).dot(x) - p.b[i];
    const double zn = z_.dot(p.A.row(i));
    double t2 = 0.0;
    if (std::fabs(zn) > kEps * std::max(1.0, p.A.row(i).squaredNorm())) t2 = -s / zn;
    x += t2 * z_;
    u_[q_] = t2;
    if (q_ > 0) u_.head(q_) -= t2 * r_.head(q_);
    f_ += 0.5 * t2 * t2 * zn;
    active_[q_] = -1 - i;
    if (!add_constraint()) {
      --q_;
      const double residual = p.A.row(i).dot(x) - p.b[i];
      if (std::fabs(residual) > 1e-9 * (1.0 + std::fabs(p.b[i]))) return QpStatus::Infeasible;
    }
    ++iterations_;
  }

  auto violation_tol = [&](int k) {
    const double rhs = k < mineq_ ? p.d[k] : k < mineq_ + n_ ? p.lb[k - mineq_] : p.ub[k - mineq_ - n_];
    return 1e-12 * (1.0 + std::fabs(rhs));
  };
  auto considered = [&](int k) {
    if (is_active_[k] || excluded_[k]) return false;
    if (k >= mineq_ + n_) return std::isfinite(p.ub[k - mineq_ - n_]);
    if (k >= mineq_) return std::isfinite(p.lb[k - mineq_]);
    return true;
  };
  size_t warm_next = 0;
  std::vector<int>& warm_set = warm_;
  if (!warm) warm_set.clear();

  while (true) {
    if (iterations_ > max_iterations) return QpStatus::IterationLimit;
    // The entering constraint: a violated one of the previous active set first (warm start),
    // else the most violated.
    int ip = -1;
    double sp = 0.0;
    for (; warm_next < warm_set.size() && ip < 0; ++warm_next) {
      const int k = warm_set[warm_next];
      if (k < mi_ && considered(k)) {
        const double s = slack(p, k, x);
        if (s < -violation_tol(k)) {
          ip = k;
          sp = s;
        }
      }
    }
    if (ip < 0)
      for (int k = 0; k < mi_; ++k) {
        if (!considered(k)) continue;
        const double s = slack(p, k, x);
        if (s < -violation_tol(k) && s < sp) {
          sp = s;
          ip = k;
        }
      }
    if (ip < 0) break;  // nothing violated: optimal
    u_[q_] = 0.0;
    active_[q_] = ip;

    while (true) {
      ++iterations_;
      if (iterations_ > max_iterations) return QpStatus::IterationLimit;
      normal_times_J(p, ip);
      step_direction();
      // Dual (partial) step: the active inequality whose multiplier reaches zero first.
      double t1 = kInf;
      int l = -1;
      for (int j = 0; j < q_; ++j)
        if (active_[j] >= 0 && r_[j] > 0.0 && u_[j] / r_[j] < t1) {
          t1 = u_[j] / r_[j];
          l = active_[j];
        }
      // Primal (full) step: makes constraint ip active.
      const double zn = normal_dot(p, ip, z_);
      const double t2 = std::fabs(z_.dot(z_)) > kEps ? -sp / zn : kInf;
      const double t = std::min(t1, t2);
      if (!std::isfinite(t)) {
        // ip depends on the active set and no multiplier can give way. Violated beyond rounding:
        // infeasible; at rounding level (degenerate vertex): satisfied, leave it out.
        if (sp < -1e-9 * (1.0 + std::fabs(sp) + x.cwiseAbs().maxCoeff())) return QpStatus::Infeasible;
        excluded_[ip] = 1;
        u_[q_] = 0.0;
        break;
      }
      if (!std::isfinite(t2)) {  // step in the dual only
        if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
        u_[q_] += t;
        is_active_[l] = 0;
        delete_constraint(l);
        continue;
      }
      x += t * z_;
      f_ += t * zn * (0.5 * t + u_[q_]);
      if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
      u_[q_] += t;
      if (t == t2) {
        if (!add_constraint()) {
          // Numerically dependent on the active set although violated: leave it out this solve.
          --q_;
          excluded_[ip] = 1;
        } else {
          is_active_[ip] = 1;
        }
        break;
      }
      is_active_[l] = 0;  // partial step: drop l, then try ip again
      delete_constraint(l);
      sp = slack(p, ip, x);
    }
    if (!x.allFinite()) return QpStatus::NumericalFailure;
  }
  x_out = x;
  collect_multipliers(p);
  warm_set.clear();
  for (int i = 0; i < q_; ++i)
    if (active_[i] >= 0) warm_set.push_back(active_[i]);
  return QpStatus::Optimal;
}

}  // namespace wbc
