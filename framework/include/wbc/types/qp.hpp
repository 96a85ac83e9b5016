#pragma once
// A dense convex QP as it travels between components, and its solution:
//   minimise ½ xᵀ H x + gᵀ x   s.t.   A x = b,   C x ≥ d,   lb ≤ x ≤ ub   (±inf: no bound)
// plus an affine output map y = T x + t with |y| ≤ y_limit (the joint torques of eq. 9 and their
// limits, for the task set). Sizes are set once in configure; copies of equal sizes do not
// allocate.
//
// A producer may mark rows it is willing to soften when the QP has no solution: with `relaxable`,
// (b_relaxed, d_relaxed) are a weaker right-hand side on the same A and C (a d_relaxed of −inf
// drops its row), which the solver takes only when (b, d) is infeasible. Likewise bounds: with
// `bounds_relaxable`, (lb_relaxed, ub_relaxed) are weaker bounds (±inf drops one), the last resort
// after the rows' relaxation.

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "wbc/port_type.hpp"

namespace wbc {

struct QpProblem {
  std::uint64_t step = 0;
  Eigen::MatrixXd H, A, C, T;
  Eigen::VectorXd g, b, d, lb, ub, t, y_limit;
  bool relaxable = false;
  Eigen::VectorXd b_relaxed, d_relaxed;
  bool bounds_relaxable = false;
  Eigen::VectorXd lb_relaxed, ub_relaxed;
  void resize(int n, int meq, int mineq, int nout);
  int n() const { return static_cast<int>(g.size()); }
};

enum class QpStatus : int { Optimal = 0, Infeasible = 1, IterationLimit = 2, NumericalFailure = 3, NotSolved = 4 };
const char* to_string(QpStatus s);

struct QpSolution {
  std::uint64_t step = 0;
  QpStatus status = QpStatus::NotSolved;
  int iterations = 0;
  double solve_us = 0;
  double objective = 0;
  Eigen::VectorXd x;
};

inline void QpProblem::resize(int n, int meq, int mineq, int nout) {
  H.setZero(n, n);
  g.setZero(n);
  A.setZero(meq, n);
  b.setZero(meq);
  C.setZero(mineq, n);
  d.setZero(mineq);
  relaxable = false;
  b_relaxed.setZero(meq);
  d_relaxed.setZero(mineq);
  lb.setConstant(n, -std::numeric_limits<double>::infinity());
  ub.setConstant(n, std::numeric_limits<double>::infinity());
  bounds_relaxable = false;
  lb_relaxed = lb;
  ub_relaxed = ub;
  T.setZero(nout, n);
  t.setZero(nout);
  y_limit.setConstant(nout, std::numeric_limits<double>::infinity());
}

inline const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::Optimal: return "optimal";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::IterationLimit: return "iteration limit";
    case QpStatus::NumericalFailure: return "numerical failure";
    case QpStatus::NotSolved: return "not solved";
  }
  return "?";
}

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::QpProblem> {
  static constexpr const char* name = "QpProblem";
};

template <>
struct wbc::PortTraits<wbc::QpSolution> {
  static constexpr const char* name = "QpSolution";
  static void columns(const wbc::QpSolution& s, std::vector<std::string>& c) {
    // solve_us is left out: logs stay bit-identical between runs.
    c.push_back("status");
    c.push_back("iterations");
    c.push_back("objective");
    for (int i = 0; i < s.x.size(); ++i) c.push_back("x" + std::to_string(i));
  }
  static void write(const wbc::QpSolution& s, double* o) {
    o[0] = static_cast<double>(s.status);
    o[1] = s.iterations;
    o[2] = s.objective;
    for (int i = 0; i < s.x.size(); ++i) o[3 + i] = s.x[i];
  }
};
