#pragma once
// The interface of a dense QP solver (see wbc/types/qp.hpp for the problem). Sized once with
// resize(); solve() must not allocate afterwards. A second solver implements this and is wrapped
// in its own component (same ports: QpProblem in, QpSolution out).

#include <Eigen/Core>

#include "wbc/types/qp.hpp"

namespace wbc {

class DenseQpSolver {
 public:
  virtual ~DenseQpSolver() = default;
  virtual void resize(int n, int meq, int mineq) = 0;
  // Solves p into x. warm_start: begin from the active set of the previous optimal solve.
  virtual QpStatus solve(const QpProblem& p, Eigen::Ref<Eigen::VectorXd> x, bool warm_start) = 0;
  virtual int iterations() const = 0;  // of the last solve (constraint additions and drops)
  virtual double objective() const = 0;
};

}  // namespace wbc
