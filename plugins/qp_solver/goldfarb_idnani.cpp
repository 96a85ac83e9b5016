#include "goldfarb_idnani.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wbc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Every coefficient finite: x·0 is ±0 for a finite x and NaN for an infinite or NaN one, so the
// sum is 0 exactly when all are. A vectorised sum: Eigen's allFinite() tests the coefficients one
// by one (60 × 60 H: 1.1 µs against 0.2 µs).
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}
}  // namespace

void GoldfarbIdnani::resize(int n, int meq, int mineq) {
  cap_ = n_ = n;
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
  res_.setZero(std::max(meq, n) + 1);
  ineq_.setZero(std::max(mineq, 1));
  crow_max_.setZero(std::max(mineq, 1));
  screened_.setZero(std::max(mineq, 1));
  D_.setZero(n, std::max(meq, n) + 1);
  eq_rows_.reserve(meq);
  guess_.reserve(mi_);
  fixed_.reserve(mi_);
  add_fixed_.reserve(mi_);
  is_fixed_.assign(n, 0);
  in_guess_.assign(mi_, 0);
  fixed_mu_.setZero(mi_);
  x0f_.setZero(n);
  Sd_.setZero(n + 1, n + 1);
  warm_full_.clear();
  warm_full_.reserve(mi_);
  last_hard_ = false;
  crash_starts_ = crash_failures_ = 0;
  crash_block_ = false;
  active_.assign(n + 1, 0);
  is_active_.assign(mi_, 0);
  excluded_.assign(mi_, 0);
  warm_.clear();
  warm_.reserve(mi_);
  Sbuf_.setZero(n, n);
  xeq_.setZero(n);
  ueq_.setZero(n + 1);
  bres_.setZero(n + 1);
  acol_.setZero(std::max(meq, 1));
  hx_.setZero(n);
  lambda_eq_.setZero(meq);
  mu_.setZero(mineq);
  mu_lb_.setZero(n);
  mu_ub_.setZero(n);
  // Workspace of the reduced problem (fixed variables taken out).
  Hr_.setZero(n, n);
  Ar_.setZero(meq, n);
  Cr_.setZero(mineq, n);
  gr_.setZero(n);
  br_.setZero(meq);
  dr_.setZero(mineq);
  lbr_.setZero(n);
  ubr_.setZero(n);
  xr_.setZero(n);
  xfull_.setZero(n);
  free_of_.assign(n, 0);
  index_of_free_.assign(n, 0);
  free_runs_.clear();
  free_runs_.reserve(n);
}

template <class V>
double GoldfarbIdnani::normal_dot(const View& p, int k, const V& v) const {
  if (k < mineq_) return p.C.row(k).dot(v);
  if (k < mineq_ + n_) return v[k - mineq_];
  return -v[k - mineq_ - n_];
}

template <class V>
double GoldfarbIdnani::slack(const View& p, int k, const V& x) const {
  if (k < mineq_) return p.C.row(k).dot(x) - p.d[k];
  if (k < mineq_ + n_) return x[k - mineq_] - p.lb[k - mineq_];
  return p.ub[k - mineq_ - n_] - x[k - mineq_ - n_];
}

void GoldfarbIdnani::row_bounds(const View& p) {
  auto m = crow_max_.head(mineq_);
  m.setZero();
  for (int j = 0; j < n_; ++j) m = m.cwiseMax(p.C.col(j).cwiseAbs());
}

void GoldfarbIdnani::screen_rows(const View& p, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (mineq_ == 0) return;
  auto cx = ineq_.head(mineq_);
  cx.noalias() = p.C * x;  // as most_violated(); in another order than slack()'s dot products
  // Both sums lie within n u Σ|C_kj x_j| ≤ n u max|C_k·| ‖x‖₁ of the exact one (u the unit
  // roundoff), the subtractions of d within u of their results: the screened slack is lowered by
  // twice that, with room.
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  const double spread = 4.0 * (n_ + 2) * u * x.cwiseAbs().sum();
  auto sc = screened_.head(mineq_);
  for (int k = 0; k < mineq_; ++k) {
    const double a = cx[k] - p.d[k];
    sc[k] = a - (spread * crow_max_[k] + 4.0 * u * std::fabs(a));
  }
}

bool GoldfarbIdnani::finite_rhs(const View& p, int k) const {
  if (k >= mineq_ + n_) return std::isfinite(p.ub[k - mineq_ - n_]);
  if (k >= mineq_) return std::isfinite(p.lb[k - mineq_]);
  return std::isfinite(p.d[k]);
}

void GoldfarbIdnani::normal_times_J(const View& p, int k) {
  auto J = J_.topLeftCorner(n_, n_);
  auto d = d_.head(n_);
  if (k < mineq_) d.noalias() = J.transpose() * p.C.row(k).transpose();
  else if (k < mineq_ + n_) d = J.row(k - mineq_).transpose();
  else d = -J.row(k - mineq_ - n_).transpose();
}

void GoldfarbIdnani::step_direction() {
  const int m = n_ - q_;
  z_.head(n_).noalias() = J_.block(0, q_, n_, m) * d_.segment(q_, m);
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
    auto c1 = J_.col(j - 1).head(n_).array();
    auto c2 = J_.col(j).head(n_).array();
    auto w = work_.head(n_).array();
    w = c * c1 + s * c2;
    c2 = s * c1 - c * c2;
    c1 = w;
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
    auto c1 = J_.col(j).head(n_).array();
    auto c2 = J_.col(j + 1).head(n_).array();
    auto w = work_.head(n_).array();
    w = c * c1 + s * c2;
    c2 = s * c1 - c * c2;
    c1 = w;
  }
}

bool GoldfarbIdnani::add_equalities_block(const View& p, Eigen::Ref<Eigen::VectorXd> x) {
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
  auto D = D_.topLeftCorner(n_, k);
  auto J = J_.topLeftCorner(n_, n_);
  // J is still L⁻ᵀ here: upper triangular on the dense block, diagonal after it.
  const int nd = dense_;
  for (int j = 0; j < k; ++j) {
    const auto a = p.A.row(eq_rows_[j]).transpose();
    D.col(j).head(nd).noalias() = J.topLeftCorner(nd, nd).triangularView<Eigen::Upper>().transpose() * a.head(nd);
    D.col(j).tail(n_ - nd) = J.diagonal().tail(n_ - nd).cwiseProduct(a.tail(n_ - nd));
  }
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
    J.middleCols(j, len).applyHouseholderOnTheRight(col.tail(len - 1), tau, work_.data());
    rmax = std::max(rmax, std::fabs(beta));
  }
  for (int j = 0; j < k; ++j)
    if (std::fabs(D(j, j)) <= 1e-12 * std::max(1.0, rmax)) {
      // Rank deficient: undo by refactoring J from scratch and let the sequential path decide.
      J.setZero();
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
  x.noalias() += J.leftCols(k) * res;
  R_.topLeftCorner(k, k).triangularView<Eigen::Upper>().solveInPlace(res);
  u_.head(k) = res;
  for (int j = 0; j < k; ++j) active_[j] = -1 - eq_rows_[j];
  q_ = k;
  r_norm_ = std::max(1.0, rmax);
  z_.head(n_).noalias() = p.H * x;
  f_ = 0.5 * x.dot(z_.head(n_)) + p.g.dot(x);
  iterations_ += k;
  return true;
}

// Columns j0..j1 of D_ hold constraint normals (rows of fixed variables zero); they become
// Y = H⁻¹ N (H = blockdiag(L Lᵀ, diag h): L⁻ᵀ L⁻¹ on the dense rows, diag(h)⁻¹ on the rest), and
// S gets N H⁻¹ Nᵀ's block of those columns with themselves: W = L⁻¹ N₁, S = WᵀW + N₂ᵀ diag(h)⁻¹ N₂.
// With j0 = 0 the dense part WᵀW is kept in Sd_ too.
void GoldfarbIdnani::to_y(const View& p, const Llt& llt, int j0, int j1) {
  const int nd = dense_;
  auto N = D_.block(0, j0, n_, j1 - j0);
  auto S = Sbuf_.block(j0, j0, j1 - j0, j1 - j0);
  auto W = N.topRows(nd);
  if (nd > 0) {
    llt.matrixL().solveInPlace(W);
    S.noalias() = W.transpose() * W;
    llt.matrixU().solveInPlace(W);
  } else {
    S.setZero();
  }
  if (j0 == 0) Sd_.topLeftCorner(j1, j1) = S;
  if (nd < n_) {
    auto N2 = N.bottomRows(n_ - nd);
    auto hs = work_.head(n_ - nd);
    hs = p.H.diagonal().tail(n_ - nd).cwiseSqrt();
    N2.array().colwise() /= hs.array();
    S.noalias() += N2.transpose() * N2;
    N2.array().colwise() /= hs.array();
  }
}

// λ = S⁻¹ (rhs − N x₀) for the first k columns (the equalities, then guess_), xe = x₀ + Y λ;
// false when S is (near) singular or xe not finite. S's factor goes to R_ (Sbuf_ keeps S).
bool GoldfarbIdnani::solve_set(const View& p, const Eigen::Ref<const Eigen::VectorXd>& x0, int ke, int k,
                               bool refine) {
  auto xe = xr_.head(n_);
  // The set's residuals at v: rhs − N v.
  auto residuals = [&](const auto& v, auto&& out) {
    for (int j = 0; j < k; ++j)
      out[j] = j < ke ? p.b[eq_rows_[j]] - p.A.row(eq_rows_[j]).dot(v) : -slack(p, guess_[j - ke], v);
  };
  auto lam = res_.head(k);
  residuals(x0, lam);
  xe = x0;
  if (k == 0) return true;
  auto F = R_.topLeftCorner(k, k);
  F.triangularView<Eigen::Lower>() = Sbuf_.topLeftCorner(k, k).triangularView<Eigen::Lower>();
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> sllt(F);
  if (sllt.info() != Eigen::Success) return false;
  // A dependent set (S near singular) is left to the general path.
  const double dmin = F.diagonal().cwiseAbs().minCoeff(), dmax = F.diagonal().cwiseAbs().maxCoeff();
  if (!(dmin > 1e-7 * dmax)) return false;
  sllt.solveInPlace(lam);
  xe.noalias() += D_.topLeftCorner(n_, k) * lam;
  if (refine) {
    // One step of iterative refinement: the set's residuals at xe solved again (a large guessed
    // set, fixed variables and all, is solved to the pure method's accuracy).
    auto r = bres_.head(k);
    residuals(xe, r);
    sllt.solveInPlace(r);
    lam += r;
    xe.noalias() += D_.topLeftCorner(n_, k) * r;
  }
  return all_finite(xe);
}

// The most violated inequality at xe (−1: none beyond rounding), leaving out the guessed ones
// (in_guess_: they hold as equalities, to rounding) and the bounds of fixed variables; with split,
// the violated bounds of the diagonal block's variables go to add_fixed_ instead.
int GoldfarbIdnani::most_violated(const View& p, bool split) {
  const auto xe = xr_.head(n_);
  add_fixed_.clear();
  auto cx = ineq_.head(mineq_);
  cx.noalias() = p.C * xe;
  int worst = -1;
  double most = 0.0;
  auto consider = [&](int k, double s, double rhs) {
    if (!(s < -violation_tolerance(rhs))) return;
    if (split && bound_var(k) >= dense_) {
      add_fixed_.push_back(k);
    } else if (s < most) {
      most = s;
      worst = k;
    }
  };
  for (int c = 0; c < mineq_; ++c)
    if (!in_guess_[c]) consider(c, cx[c] - p.d[c], p.d[c]);
  for (int i = 0; i < n_; ++i) {
    if (is_fixed_[i]) continue;
    if (!in_guess_[mineq_ + i]) consider(mineq_ + i, xe[i] - p.lb[i], p.lb[i]);  // -inf passes
    if (!in_guess_[mineq_ + n_ + i]) consider(mineq_ + n_ + i, p.ub[i] - xe[i], p.ub[i]);
  }
  return worst;
}

// The guessed set (guess_ as columns, fixed_ as fixed variables) solved from the unconstrained
// optimum x; true when the KKT conditions hold (xr_ then holds the solution, res_ the columns'
// multipliers, fixed_mu_ the fixed bounds'). Repairs the set up to `repairs` times.
bool GoldfarbIdnani::solve_on_guess(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke,
                                    int repairs) {
  const bool ok = guess_loop(p, llt, x, ke, repairs);
  for (const int c : guess_) in_guess_[c] = 0;
  return ok;
}

bool GoldfarbIdnani::guess_loop(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke,
                                int repairs) {
  const int nd = dense_;
  auto x0 = x0f_.head(n_);
  for (const int c : guess_) in_guess_[c] = 1;
  for (int rep = 0;; ++rep) {
    const int kg = static_cast<int>(guess_.size()), nf = static_cast<int>(fixed_.size());
    const int k = ke + kg;
    if (k + nf > n_) return false;
    // The base point: x with the fixed variables at their bounds.
    x0 = x;
    std::fill(is_fixed_.begin(), is_fixed_.begin() + n_, 0);
    for (const int c : fixed_) {
      const int i = bound_var(c);
      if (is_fixed_[i]) return false;  // both bounds of one variable: not an active set
      if (!(p.lb[i] <= p.ub[i])) return false;  // crossed bounds: no point to fix it at (the dual method reports it)
      is_fixed_[i] = 1;
      x0[i] = c < mineq_ + n_ ? p.lb[i] : p.ub[i];
    }
    // The equalities' Y and S on the free variables: the dense rows as computed, the diagonal
    // block's rows of the free variables only.
    auto S = Sbuf_.topLeftCorner(ke, ke);
    S.triangularView<Eigen::Lower>() = Sd_.topLeftCorner(ke, ke);
    for (int i = nd; i < n_; ++i) {
      const double hi = p.H(i, i);
      for (int j = 0; j < ke; ++j) D_(i, j) = is_fixed_[i] ? 0.0 : p.A(eq_rows_[j], i) / hi;
      if (is_fixed_[i]) continue;
      // S(l, j) += A_li A_ji / h_i for l ≥ j: the column gathered once, then each S column's
      // update as one vector operation, element by element the same (a · a_j) / h_i.
      auto a = acol_.head(ke);
      for (int l = 0; l < ke; ++l) a[l] = p.A(eq_rows_[l], i);
      for (int j = 0; j < ke; ++j) {
        const double aj = a[j];
        if (aj == 0.0) continue;
        S.col(j).segment(j, ke - j).array() += (a.segment(j, ke - j).array() * aj) / hi;
      }
    }
    // The guessed columns: their normals without the fixed rows; S's block with the equalities
    // (N_gᵀ Y_e) before they become Y.
    for (int j = ke; j < k; ++j) {
      auto col = D_.col(j).head(n_);
      const int c = guess_[j - ke];
      if (c < mineq_) {
        col = p.C.row(c).transpose();
        for (int i = nd; i < n_; ++i)
          if (is_fixed_[i]) col[i] = 0.0;
      } else {
        col.setZero();
        col[bound_var(c)] = c < mineq_ + n_ ? 1.0 : -1.0;
      }
    }
    if (kg > 0) {
      Sbuf_.block(ke, 0, kg, ke).noalias() = D_.block(0, ke, n_, kg).transpose() * D_.block(0, 0, n_, ke);
      to_y(p, llt, ke, k);
    }
    if (!solve_set(p, x0, ke, k, true)) return false;
    const auto xe = xr_.head(n_);
    // Multipliers of the fixed bounds: the stationarity residual H x + g − Nᵀλ at the variable
    // (positive holds a lower bound, negative an upper one).
    for (int f = 0; f < nf; ++f) {
      const int c = fixed_[f], i = bound_var(c);
      double r = p.H(i, i) * xe[i] + p.g[i];
      for (int j = 0; j < ke; ++j) r -= p.A(eq_rows_[j], i) * res_[j];
      for (int j = ke; j < k; ++j)
        if (guess_[j - ke] < mineq_) r -= p.C(guess_[j - ke], i) * res_[j];
      fixed_mu_[f] = c < mineq_ + n_ ? r : -r;
    }
    // Dual feasibility: every fixed bound whose multiplier is negative is released at once (the
    // diagonal block's variables are independent in H: a primal-dual active-set step), and the
    // guessed column whose multiplier is most negative.
    int drop = -1;
    double most = 0.0;
    for (int j = ke; j < k; ++j)
      if (res_[j] < most) {
        most = res_[j];
        drop = j - ke;
      }
    bool release = false;
    for (int f = 0; f < nf; ++f) release = release || fixed_mu_[f] < 0.0;
    if (drop >= 0 || release) {
      if (rep >= repairs) return false;
      if (drop >= 0) {
        in_guess_[guess_[drop]] = 0;
        guess_.erase(guess_.begin() + drop);
      }
      int kept = 0;
      for (int f = 0; f < nf; ++f)
        if (fixed_mu_[f] >= 0.0) fixed_[kept++] = fixed_[f];
      fixed_.resize(kept);
      continue;
    }
    // Primal feasibility: every violated bound of the diagonal block fixed at once, and the most
    // violated of the other constraints added as a column.
    int add = most_violated(p, true);
    if (add < 0 && add_fixed_.empty()) return true;  // primal and dual feasible: optimal
    if (rep >= repairs) return false;
    if (k + nf + static_cast<int>(add_fixed_.size()) + (add >= 0) > n_) {
      // More than the free variables can hold: only the most violated one.
      double worst = add >= 0 ? slack(p, add, xr_.head(n_)) : 0.0;
      for (const int c : add_fixed_) {
        const double sc = slack(p, c, xr_.head(n_));
        if (sc < worst) {
          worst = sc;
          add = c;
        }
      }
      add_fixed_.clear();
      if (bound_var(add) >= nd) {
        add_fixed_.push_back(add);
        add = -1;
      }
    }
    for (const int c : add_fixed_) fixed_.push_back(c);
    if (add >= 0) {
      guess_.push_back(add);
      in_guess_[add] = 1;
    }
  }
}

// A crash start: every inequality that the equalities' optimum violates taken as active (its
// bounds on the diagonal block's variables fixed, the rest as columns) and repaired up to
// kCrashRepairs times — for a solve without a previous active set (the first tick, a relaxed
// retry, warm start off). The repairs end on a KKT point (the solution), or the repaired set is
// the dual method's starting block (crash_block_). Called after the equalities' solve and
// most_violated(): xr_ is their optimum, ineq_ its C x, guess_ and fixed_ empty. (An infinite
// right-hand side is never violated: its tolerance is infinite.)
bool GoldfarbIdnani::crash_guess(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke) {
  const auto xe = xr_.head(n_);
  const auto cx = ineq_.head(mineq_);
  auto violated = [](double s, double rhs) { return s < -violation_tolerance(rhs); };
  for (int c = 0; c < mineq_; ++c)
    if (violated(cx[c] - p.d[c], p.d[c])) guess_.push_back(c);
  for (int i = 0; i < n_; ++i) {
    int c = -1;
    if (violated(xe[i] - p.lb[i], p.lb[i])) c = mineq_ + i;
    else if (violated(p.ub[i] - xe[i], p.ub[i])) c = mineq_ + n_ + i;
    if (c < 0) continue;
    if (i >= dense_) fixed_.push_back(c);
    else guess_.push_back(c);
  }
  if (guess_.empty() && fixed_.empty()) return false;
  const bool ok = solve_on_guess(p, llt, x, ke, kCrashRepairs);
  ++crash_starts_;
  if (!ok) {
    // The repaired guess enters the dual method's factorisation at once (add_warm_block), so the
    // repairs are not lost: cold walking QPs' p99 1.5 → 1.1 × pure Goldfarb–Idnani's.
    ++crash_failures_;
    warm_.clear();
    for (const int c : guess_) warm_.push_back(c);
    for (const int c : fixed_) warm_.push_back(c);
    crash_block_ = true;
  }
  return ok;
}

bool GoldfarbIdnani::solve_equalities_only(const View& p, const Llt& llt, Eigen::Ref<Eigen::VectorXd> x,
                                           bool with_warm, bool cold) {
  eq_rows_.clear();
  if (meq_ > 0) {
    auto rowmax = res_.head(meq_);
    rowmax = p.A.cwiseAbs().rowwise().maxCoeff();
    for (int i = 0; i < meq_; ++i) {
      if (rowmax[i] > 0.0) eq_rows_.push_back(i);
      else if (p.b[i] != 0.0) return false;
    }
  }
  const int ke = static_cast<int>(eq_rows_.size());
  if (ke > n_) return false;
  guess_.clear();
  fixed_.clear();
  std::fill(is_fixed_.begin(), is_fixed_.begin() + n_, 0);
  for (int j = 0; j < ke; ++j) D_.col(j).head(n_) = p.A.row(eq_rows_[j]).transpose();
  to_y(p, llt, 0, ke);
  // After a tick whose optimum had active inequalities the next one almost always has them too
  // (on a walk hard ticks come in runs: 3,243 of 3,261 follow another): the guessed set first.
  const bool guess_first = with_warm && last_hard_ && !warm_.empty();
  bool equalities_only = false;
  if (!guess_first) {
    if (!solve_set(p, x, ke, ke, false)) return false;
    equalities_only = most_violated(p, false) < 0;
  }
  if (!equalities_only) {
    // The previous active inequalities taken as equalities too, bounds on the diagonal block's
    // variables (the contact forces' β ≥ 0) as fixed variables (solve_on_guess); without a
    // previous set, the crash start's guess. Failing that the dual method takes over (a failed warm
    // guess gets no crash guess: where the set churns a second guess cost more than it saved).
    bool ok = false;
    if (with_warm && !warm_.empty()) {
      for (const int c : warm_) {
        if (c >= mi_ || !finite_rhs(p, c)) continue;
        if (bound_var(c) >= dense_) fixed_.push_back(c);
        else guess_.push_back(c);
      }
      ok = (!guess_.empty() || !fixed_.empty()) && solve_on_guess(p, llt, x, ke, kGuessRepairs);
    } else if (cold && crash_start) {
      ok = crash_guess(p, llt, x, ke);
    }
    if (!ok) return false;
  }
  const int k = ke + static_cast<int>(guess_.size());
  x = xr_.head(n_);
  q_ = k;
  for (int j = 0; j < k; ++j) {
    active_[j] = j < ke ? -1 - eq_rows_[j] : guess_[j - ke];
    u_[j] = res_[j];
  }
  for (size_t f = 0; f < fixed_.size(); ++f) {
    active_[q_] = fixed_[f];
    u_[q_++] = fixed_mu_[f];
  }
  if (view_objective_) {
    z_.head(n_).noalias() = p.H * x;
    f_ = 0.5 * x.dot(z_.head(n_)) + p.g.dot(x);
  }
  fast_ = true;
  // With the block warm start the last active set stays the warm start through ticks the
  // equalities alone solve (a foot's weight shift ends, the next landing starts the same way).
  last_hard_ = q_ > ke;
  if (warm_block) {
    if (q_ > ke) {
      warm_.clear();
      for (int j = ke; j < q_; ++j) warm_.push_back(active_[j]);
      store_warm_full();
    }
  } else {
    warm_.clear();
  }
  warm_n_ = n_;
  return true;
}

void GoldfarbIdnani::add_warm_block(const View& p, Eigen::Ref<Eigen::VectorXd> x) {
  const int qeq = q_;
  for (const int k : warm_) {
    if (k >= mi_ || is_active_[k] || excluded_[k]) continue;
    if (!finite_rhs(p, k)) continue;
    if (q_ >= n_) break;
    normal_times_J(p, k);
    if (!add_constraint()) {  // depends on the set so far: left to the dual method
      --q_;
      continue;
    }
    active_[q_ - 1] = k;
    is_active_[k] = 1;
  }
  if (q_ == qeq) return;
  xeq_.head(n_) = x;
  ueq_.head(qeq) = u_.head(qeq);
  while (true) {
    // r = rhs − Nᵀ x_eq; x = x_eq + J₁ R⁻ᵀ r, u = [u_eq; 0] + R⁻¹ R⁻ᵀ r.
    auto r = bres_.head(q_);
    for (int j = 0; j < q_; ++j) {
      const int a = active_[j];
      r[j] = a < 0 ? p.b[-1 - a] - p.A.row(-1 - a).dot(xeq_.head(n_)) : -slack(p, a, xeq_.head(n_));
    }
    const auto R = R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>();
    R.transpose().solveInPlace(r);
    x = xeq_.head(n_);
    x.noalias() += J_.topLeftCorner(n_, q_) * r;
    R.solveInPlace(r);
    u_.head(q_) = r;
    u_.head(qeq) += ueq_.head(qeq);
    int worst = -1;
    double most = 0.0;
    for (int j = qeq; j < q_; ++j)
      if (u_[j] < most) {
        most = u_[j];
        worst = active_[j];
      }
    if (worst < 0) break;
    is_active_[worst] = 0;
    delete_constraint(worst);
  }
  z_.head(n_).noalias() = p.H * x;
  f_ = 0.5 * x.dot(z_.head(n_)) + p.g.dot(x);
}

// warm_ (this view's numbering) as warm_full_ (the full problem's: a bound by its variable), so
// that it outlives a change of the fixed variables (a foot lifting off or landing). A variable
// fixed in this view goes in as at its lower bound: freed later (the foot lands, its forces ≥ 0)
// it is guessed to stay there until its multiplier says otherwise.
void GoldfarbIdnani::store_warm_full() {
  warm_full_.clear();
  for (const int c : warm_)
    warm_full_.push_back(renumber(c, n_, cap_, [&](int i) { return nfixed_ > 0 ? index_of_free_[i] : i; }));
  if (nfixed_ > 0)
    for (int j = 0; j < cap_; ++j)
      if (free_of_[j] < 0) warm_full_.push_back(mineq_ + j);
}

void GoldfarbIdnani::load_warm() {
  warm_.clear();
  for (const int c : warm_full_) {
    // A bound of a variable fixed in this view is gone.
    const int k = renumber(c, cap_, n_, [&](int j) { return nfixed_ > 0 ? free_of_[j] : j; });
    if (k >= 0) warm_.push_back(k);
  }
}

void GoldfarbIdnani::collect_multipliers() {
  // In the view's numbering (bounds of free variable i at index i); solve() maps them back.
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

QpStatus GoldfarbIdnani::solve(const QpProblem& full, Eigen::Ref<Eigen::VectorXd> x_out, bool warm) {
  iterations_ = 0;
  if (full.H.rows() != cap_ || full.H.cols() != cap_ || full.A.rows() != meq_ || full.C.rows() != mineq_ ||
      full.g.size() != cap_ || full.b.size() != meq_ || full.d.size() != mineq_ || full.lb.size() != cap_ ||
      full.ub.size() != cap_ || (meq_ > 0 && full.A.cols() != cap_) || (mineq_ > 0 && full.C.cols() != cap_))
    throw std::invalid_argument("GoldfarbIdnani::solve: a problem of " + std::to_string(full.H.rows()) + " variables, " +
                                std::to_string(full.A.rows()) + " equalities, " + std::to_string(full.C.rows()) +
                                " inequalities for a solver resized to " + std::to_string(cap_) + ", " +
                                std::to_string(meq_) + ", " + std::to_string(mineq_));
  if (!all_finite(full.H) || !all_finite(full.g)) return QpStatus::NumericalFailure;
  // Variables with lb == ub are fixed: solve for the others (a smaller problem, and no bound
  // additions for them), then recover their bound multipliers from the stationarity residual.
  nfixed_ = 0;
  for (int i = 0; i < cap_; ++i) {
    const bool fixed = full.lb[i] == full.ub[i];
    if (fixed) {
      ++nfixed_;
      free_of_[i] = -1;
    }
  }
  if (nfixed_ == cap_) {  // nothing to optimise
    x_out = full.lb;
    xr_.noalias() = full.H * x_out;
    f_ = 0.5 * x_out.dot(xr_) + full.g.dot(x_out);
    if (meq_ > 0 && (full.A * x_out - full.b).cwiseAbs().maxCoeff() > 1e-9) return QpStatus::Infeasible;
    return QpStatus::Optimal;
  }
  QpStatus st;
  view_objective_ = nfixed_ == 0;  // with fixed variables the objective is the full problem's, below
  if (nfixed_ == 0) {
    n_ = cap_;
    mi_ = mineq_ + 2 * n_;
    View v{full.H, full.A, full.C, full.g, full.b, full.d, full.lb, full.ub};
    st = solve_view(v, x_out.head(n_), warm);
    if (st == QpStatus::Optimal) collect_multipliers();
    return st;
  }
  // Gather the free variables' problem.
  int nf = 0;
  for (int i = 0; i < cap_; ++i)
    if (full.lb[i] != full.ub[i]) {
      free_of_[i] = nf;
      index_of_free_[nf++] = i;
    }
  n_ = nf;
  mi_ = mineq_ + 2 * n_;
  bool fixed_at_zero = true;
  for (int i = 0; i < cap_; ++i) {
    xfull_[i] = free_of_[i] < 0 ? full.lb[i] : 0.0;
    fixed_at_zero = fixed_at_zero && xfull_[i] == 0.0;
  }
  // The free variables come in runs of consecutive indices (a foot's forces are fixed together):
  // H, A and C are copied block by block.
  free_runs_.clear();
  for (int c = 0; c < nf;) {
    const int start = c;
    while (c + 1 < nf && index_of_free_[c + 1] == index_of_free_[c] + 1) ++c;
    free_runs_.push_back({index_of_free_[start], start, c - start + 1});
    ++c;
  }
  // One run from the first variable (the last foot's forces fixed): the problem's own leading
  // blocks are what the gather would copy, in the same layout (the same outer strides), so they are
  // read in place.
  const bool leading = free_runs_.size() == 1 && free_runs_[0][0] == 0;
  if (!leading) {
    for (const auto& cr : free_runs_) {
      Ar_.block(0, cr[1], meq_, cr[2]) = full.A.middleCols(cr[0], cr[2]);
      Cr_.block(0, cr[1], mineq_, cr[2]) = full.C.middleCols(cr[0], cr[2]);
      for (const auto& rr : free_runs_) Hr_.block(rr[1], cr[1], rr[2], cr[2]) = full.H.block(rr[0], cr[0], rr[2], cr[2]);
    }
  }
  for (int c = 0; c < nf; ++c) {
    const int jc = index_of_free_[c];
    // H's row times the fixed values; when they are all 0 that product is +0 exactly (the row's
    // positive diagonal meets a +0), so it is not formed: the same bits, without a strided row.
    gr_[c] = full.g[jc] + (fixed_at_zero ? 0.0 : full.H.row(jc).dot(xfull_));
    lbr_[c] = full.lb[jc];
    ubr_[c] = full.ub[jc];
  }
  br_.head(meq_).noalias() = full.b - full.A * xfull_;
  dr_.head(mineq_).noalias() = full.d - full.C * xfull_;
  View v{leading ? MatRef(full.H.topLeftCorner(nf, nf)) : MatRef(Hr_.topLeftCorner(nf, nf)),
         leading ? MatRef(full.A.leftCols(nf)) : MatRef(Ar_.topLeftCorner(meq_, nf)),
         leading ? MatRef(full.C.leftCols(nf)) : MatRef(Cr_.topLeftCorner(mineq_, nf)),
         gr_.head(nf), br_.head(meq_), dr_.head(mineq_), lbr_.head(nf), ubr_.head(nf)};
  st = solve_view(v, xr_.head(nf), warm);
  if (st != QpStatus::Optimal) return st;
  for (int c = 0; c < nf; ++c) xfull_[index_of_free_[c]] = xr_[c];
  x_out = xfull_;
  collect_multipliers();
  // Multipliers in the full problem's numbering; a fixed variable's bound multiplier is its
  // stationarity residual, H x + g − Aᵀλ − Cᵀμ (positive: the lower bound holds it).
  Eigen::VectorXd& res = xr_;  // reuse as scratch (cap_ long)
  hx_.noalias() = full.H * xfull_;
  res = hx_;
  res += full.g;
  res.noalias() -= full.A.transpose() * lambda_eq_;
  res.noalias() -= full.C.transpose() * mu_;
  for (int i = cap_ - 1; i >= 0; --i) {
    if (free_of_[i] >= 0) {
      mu_lb_[i] = mu_lb_[free_of_[i]];
      mu_ub_[i] = mu_ub_[free_of_[i]];
    }
  }
  for (int i = 0; i < cap_; ++i)
    if (free_of_[i] < 0) {
      mu_lb_[i] = std::max(0.0, res[i]);
      mu_ub_[i] = std::max(0.0, -res[i]);
    }
  f_ = 0.5 * xfull_.dot(hx_) + full.g.dot(xfull_);
  return st;
}

QpStatus GoldfarbIdnani::solve_view(const View& p, Eigen::Ref<Eigen::VectorXd> x_out, bool warm) {
  q_ = 0;
  r_norm_ = 1.0;
  std::fill(is_active_.begin(), is_active_.begin() + mi_, 0);
  std::fill(excluded_.begin(), excluded_.begin() + mi_, 0);

  // H = L Lᵀ, J = L⁻ᵀ, x = −H⁻¹ g. Cost structures of whole-body QPs have a diagonal trailing
  // block (force regularisation): factor only the dense leading block nd x nd.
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
  auto L1 = L_.topLeftCorner(nd, nd);
  L1 = p.H.topLeftCorner(nd, nd);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(L1);
  if (nd > 0 && llt.info() != Eigen::Success) return QpStatus::NumericalFailure;
  for (int i = nd; i < n_; ++i) L_(i, i) = std::sqrt(p.H(i, i));
  auto x = xw_.head(n_);
  auto z = z_.head(n_);
  x = -p.g;
  if (nd > 0) llt.solveInPlace(x.head(nd));
  for (int i = nd; i < n_; ++i) x[i] /= p.H(i, i);
  f_ = 0.5 * p.g.dot(x);

  // Fast path: the equality-constrained optimum. When it violates no inequality it is the
  // solution (all inequality multipliers zero satisfy the KKT conditions); standing and most
  // walking ticks end here.
  fast_ = false;
  crash_block_ = false;
  // The block warm start's set is kept by variable (warm_full_): mapped to this view, it survives
  // a change of the fixed variables.
  if (warm_block) {
    if (warm) load_warm();
    else warm_.clear();
  }
  if (use_fast_path && solve_equalities_only(p, llt, x, warm && warm_block, !warm || warm_.empty())) {
    x_out = x;
    return QpStatus::Optimal;
  }
  // The active-set method proper: J = L⁻ᵀ (L_ and R_ are only read where written).
  J_.topLeftCorner(n_, n_).setZero();
  auto J1 = J_.topLeftCorner(nd, nd);
  J1.setIdentity();
  if (nd > 0) L1.triangularView<Eigen::Lower>().transpose().solveInPlace(J1);
  for (int i = nd; i < n_; ++i) J_(i, i) = 1.0 / L_(i, i);

  // Equalities: all at once when independent, else in order, where a dependent one is
  // redundant when already satisfied and infeasible when not.
  const bool block = add_equalities_block(p, x);
  for (int i = 0; i < meq_ && !block; ++i) {
    d_.head(n_).noalias() = J_.topLeftCorner(n_, n_).transpose() * p.A.row(i).transpose();
    step_direction();
    const double s = p.A.row(i).dot(x) - p.b[i];
    const double zn = z.dot(p.A.row(i));
    double t2 = 0.0;
    if (std::fabs(zn) > kEps * std::max(1.0, p.A.row(i).squaredNorm())) t2 = -s / zn;
    x += t2 * z;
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
    return violation_tolerance(k < mineq_ ? p.d[k] : k < mineq_ + n_ ? p.lb[k - mineq_] : p.ub[k - mineq_ - n_]);
  };
  auto considered = [&](int k) {
    return !is_active_[k] && !excluded_[k] && finite_rhs(p, k);
  };
  row_bounds(p);
  size_t warm_next = 0;
  std::vector<int>& warm_set = warm_;
  if (!crash_block_ && (!warm || (!warm_block && warm_n_ != n_))) warm_set.clear();
  if ((warm_block || crash_block_) && !warm_set.empty()) {
    add_warm_block(p, x);
    warm_next = warm_set.size();  // taken, or left to the dual method's own choice
  }
  crash_block_ = false;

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
    if (ip < 0) {
      // The rows of C screened first with one C x (a vectorised product, summed in another order
      // than slack()'s dot products): a row whose screened slack clears the violation
      // tolerance by more than the two sums can differ is not violated, and only the others get
      // slack() — the same choice, to the bit, for a fraction of the strided dot products.
      screen_rows(p, x);
      for (int k = 0; k < mi_; ++k) {
        if (!considered(k)) continue;
        if (k < mineq_ && screened_[k] >= -violation_tol(k)) continue;
        const double s = slack(p, k, x);
        if (s < -violation_tol(k) && s < sp) {
          sp = s;
          ip = k;
        }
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
      const double zn = normal_dot(p, ip, z);
      const double t2 = std::fabs(z.dot(z)) > kEps ? -sp / zn : kInf;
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
      x += t * z;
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
    if (!all_finite(x)) return QpStatus::NumericalFailure;
  }
  x_out = x;
  fast_ = false;
  warm_set.clear();
  warm_n_ = n_;
  for (int i = 0; i < q_; ++i)
    if (active_[i] >= 0) warm_set.push_back(active_[i]);
  if (warm_block) store_warm_full();
  last_hard_ = !warm_set.empty();
  return QpStatus::Optimal;
}

}  // namespace wbc
