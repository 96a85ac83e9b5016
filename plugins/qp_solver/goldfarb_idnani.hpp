#pragma once
// Goldfarb–Idnani dual active-set method for strictly convex QPs (H positive definite), as in
// quadprog / eiquadprog, written for the controller's loop: all workspace sized by resize(),
// simple bounds handled without forming their normals (a bound's normal is a unit vector, so
// Jᵀn is a row of J), warm start from the previous active set, explicit statuses.
//
// Starting from the unconstrained minimum, it adds the most violated constraint (equalities
// first), taking dual steps that drop constraints whose multipliers would turn negative, until no
// constraint is violated. The factorisation J = L⁻ᵀQ, R (with H = LLᵀ and L⁻¹N_A = Q[R; 0]) is
// updated with Givens rotations as constraints enter and leave.

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <vector>

#include "dense_qp_solver.hpp"

namespace wbc {

class GoldfarbIdnani : public DenseQpSolver {
 public:
  void resize(int n, int meq, int mineq) override;
  QpStatus solve(const QpProblem& p, Eigen::Ref<Eigen::VectorXd> x, bool warm_start) override;
  int iterations() const override { return iterations_; }
  double objective() const override { return f_; }

  // Multipliers of the last optimal solve: H x + g = Aᵀ λ_eq + Cᵀ μ + μ_lb − μ_ub, μ ≥ 0.
  const Eigen::VectorXd& eq_multipliers() const { return lambda_eq_; }
  const Eigen::VectorXd& ineq_multipliers() const { return mu_; }
  const Eigen::VectorXd& lower_multipliers() const { return mu_lb_; }
  const Eigen::VectorXd& upper_multipliers() const { return mu_ub_; }
  int active_count() const { return q_; }
  // Whether the last solve ended on the equality-only fast path.
  bool fast_path() const { return fast_; }
  int max_iterations = 1000;
  bool use_fast_path = true;  // try the equality-only optimum first (off: pure Goldfarb–Idnani)
  // Warm start as a block (the QpSolver component's default, qp.warm_block): the last active set,
  // kept by variable so that fixing or freeing variables does not lose it, is guessed by the fast
  // path — its bounds on the diagonal block's variables as fixed variables, the rest as columns,
  // a wrong guess repaired a few times — and, failing that, enters the dual method's
  // factorisation at once. Off: its constraints are only tried first by the dual method.
  bool warm_block = false;
  // A crash start (qp.crash_start): a solve with no previous active set (the first, a relaxed
  // retry, warm start off) guesses as active every inequality the equalities' optimum violates and
  // repairs that set (crash_guess); failing that, the dual method starts from the repaired set.
  bool crash_start = true;
  long long crash_starts() const { return crash_starts_; }    // crash guesses tried
  long long crash_failures() const { return crash_failures_; }  // of those, left to the dual method

 private:
  // The problem the core works on: the caller's, or the free variables' when some are fixed.
  using MatRef = Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  using VecRef = Eigen::Ref<const Eigen::VectorXd>;
  struct View {
    MatRef H, A, C;
    VecRef g, b, d, lb, ub;
  };
  QpStatus solve_view(const View& p, Eigen::Ref<Eigen::VectorXd> x, bool warm_start);
  // Inequality k: 0..mineq-1 rows of C; mineq + i: x_i ≥ lb_i; mineq + n + i: x_i ≤ ub_i.
  template <class V>
  double slack(const View& p, int k, const V& x) const;
  template <class V>
  double normal_dot(const View& p, int k, const V& v) const;
  void normal_times_J(const View& p, int k);  // d = Jᵀ n_k
  bool finite_rhs(const View& p, int k) const;  // a bound at ±inf is no constraint
  // The dual method's choice of the entering constraint: each row of C's largest |coefficient|
  // (once per solve), and every row's slack screened from one C x (screened_, at
  // most the true slack: a row above its violation tolerance there is not violated).
  void row_bounds(const View& p);
  void screen_rows(const View& p, const Eigen::Ref<const Eigen::VectorXd>& x);
  // How far below 0 a slack must be for the constraint to count as violated.
  static double violation_tolerance(double rhs) { return 1e-12 * (1.0 + std::fabs(rhs)); }
  void step_direction();                           // z = J2 d2, r = R⁻¹ d1
  using Llt = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>;
  // The fast path's pieces (goldfarb_idnani.cpp says what each does).
  void to_y(const View& p, const Llt& llt, int j0, int j1);
  bool solve_set(const View& p, const Eigen::Ref<const Eigen::VectorXd>& x0, int ke, int k, bool refine);
  int most_violated(const View& p, bool split);
  bool solve_on_guess(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke, int repairs);
  bool guess_loop(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke, int repairs);
  bool crash_guess(const View& p, const Llt& llt, const Eigen::Ref<const Eigen::VectorXd>& x, int ke);
  // The variable a bound constraint k is on (−1: a row of C).
  int bound_var(int k) const { return k < mineq_ ? -1 : k < mineq_ + n_ ? k - mineq_ : k - mineq_ - n_; }
  // Constraint k of a view with `from` variables in one with `to`: rows of C keep their index, a
  // bound moves with its variable (var_map; −1: the variable is not in the other view, k gone).
  template <class Map>
  int renumber(int k, int from, int to, Map var_map) const {
    if (k < mineq_) return k;
    const bool upper = k >= mineq_ + from;
    const int i = var_map(upper ? k - mineq_ - from : k - mineq_);
    return i < 0 ? -1 : mineq_ + (upper ? to : 0) + i;
  }
  void store_warm_full();
  void load_warm();
  static constexpr int kGuessRepairs = 4;  // changes to a wrong guessed set before the dual method
  static constexpr int kCrashRepairs = 8;  // to a crash guess (with 4, 2 of a walk's 12 were left to the dual method)
  bool add_constraint();
  // The equality-constrained optimum by a Schur complement on H's factor; true (and x set) when
  // it satisfies every inequality.
  // cold: the solve has no previous set at all (warm start off, or none yet): the crash start's case.
  bool solve_equalities_only(const View& p, const Llt& llt, Eigen::Ref<Eigen::VectorXd> x, bool with_warm, bool cold);
  // All equalities at once: QR of Jᵀ Aᵀ by Householder reflections (J follows); false when they
  // are rank deficient, and the caller falls back to adding them one by one.
  bool add_equalities_block(const View& p, Eigen::Ref<Eigen::VectorXd> x);
  void delete_constraint(int constraint);
  // The previous active inequalities appended at once to the equalities' factorisation, x and the
  // multipliers solved on that set from the equality optimum x; those whose multiplier comes out
  // negative dropped, most negative first, until the set is dual feasible: the dual method goes
  // on from there (a start it accepts from any active set with x optimal on it and μ ≥ 0).
  void add_warm_block(const View& p, Eigen::Ref<Eigen::VectorXd> x);
  void collect_multipliers();

  int cap_ = 0, n_ = 0, meq_ = 0, mineq_ = 0, mi_ = 0;  // n_: variables of the current view
  int nfixed_ = 0, warm_n_ = -1;
  bool fast_ = false;
  Eigen::MatrixXd Hr_, Ar_, Cr_;
  Eigen::VectorXd gr_, br_, dr_, lbr_, ubr_, xr_, xfull_;
  std::vector<int> free_of_, index_of_free_;
  std::vector<std::array<int, 3>> free_runs_;  // (first full index, first free index, length)
  Eigen::MatrixXd L_, J_, R_;
  Eigen::VectorXd xw_, d_, z_, r_, u_, work_, res_, ineq_, crow_max_, screened_;
  Eigen::MatrixXd D_;  // n x (max(meq, n) + 1): Jᵀ Aᵀ, then its QR; in the fast path H⁻¹ Nᵀ of its set
  std::vector<int> eq_rows_;
  std::vector<int> guess_;  // the fast path's inequalities taken as active (the warm set), as columns
  std::vector<int> fixed_;  // and its bounds on the diagonal block's variables, those fixed
  std::vector<int> add_fixed_;  // violated bounds of the diagonal block, to be fixed
  std::vector<char> is_fixed_, in_guess_;
  Eigen::VectorXd fixed_mu_, x0f_;  // the fixed bounds' multipliers; the base point with them
  Eigen::MatrixXd Sd_;      // the equalities' S without the diagonal block's part
  std::vector<int> warm_full_;  // warm_ in the full problem's numbering (warm_block)
  bool last_hard_ = false;      // the last solve ended with active inequalities
  long long crash_starts_ = 0, crash_failures_ = 0;
  bool crash_block_ = false;  // a failed crash guess is the dual method's starting block (warm_)
  std::vector<int> active_;       // active set, in order; equality i is -1 - i
  std::vector<char> is_active_, excluded_;
  std::vector<int> warm_;         // the previous optimal active set (inequalities)
  Eigen::VectorXd lambda_eq_, mu_, mu_lb_, mu_ub_;
  Eigen::MatrixXd Sbuf_;  // the fast path's N H⁻¹ Nᵀ (lower triangle)
  Eigen::VectorXd xeq_, ueq_, bres_;  // the warm block's equality optimum, its multipliers, residuals
  Eigen::VectorXd acol_;  // guess_loop: one column of the equalities' rows, gathered
  Eigen::VectorXd hx_;    // H x of the full problem (fixed variables' multipliers and the objective)
  int q_ = 0, iterations_ = 0, dense_ = 0;
  double f_ = 0, r_norm_ = 1;
  bool view_objective_ = true;  // false: solve() computes the objective on the full problem afterwards
};

}  // namespace wbc
