#include "qp_solver_component.hpp"

#include <chrono>
#include <cstring>
#include <limits>

#include "qp_record.hpp"
#include "wbc/error.hpp"

namespace wbc::plugins {

QpSolver::~QpSolver() {
  if (record_file_) std::fclose(record_file_);
}

void QpSolver::declare(Interface& io) {
  io.doc("Dense QP solver (Goldfarb-Idnani dual active set)");
  io.input("problem", problem_);
  io.output("solution", solution_);
  io.param("warm_start", warm_start_, true).doc("start from the previous tick's active set");
  io.param("max_iterations", max_iterations_, 500).range(1, 100000).doc("per solve");
  io.param("fast_path", fast_path_, true)
      .doc("try the equality-constrained optimum first; false: pure Goldfarb-Idnani");
  io.param("warm_block", warm_block_, true)
      .doc("warm start as a block: the last active set guessed by the fast path (the contact forces' bounds as "
           "fixed variables, a wrong guess repaired), else the dual method's start; false: its constraints are only "
           "tried first by the dual method");
  io.param("crash_start", crash_start_, true)
      .doc("with no previous active set (the first tick, a relaxed retry, warm_start false): guess as active the "
           "inequalities the equality-constrained optimum violates, repaired a few times, before the dual method");
  io.param("relax", relax_, true)
      .doc("a problem with no solution whose producer marked rows soft (a landing's damping and force bounds) is "
           "solved again with those rows softened, then without its soft bounds (joint-limit bounds), counted as relaxed; "
           "false: it is a failure (TaskTorque's fallback)");
  io.param("record", record_, "").doc("file to write every QP and its solution to (qp_record.hpp)");
}

void QpSolver::configure() {
  const QpProblem& p = *problem_;
  solver_.resize(p.n(), static_cast<int>(p.b.size()), static_cast<int>(p.d.size()));
  solver_.max_iterations = max_iterations_;
  solver_.use_fast_path = fast_path_;
  solver_.warm_block = warm_block_;
  solver_.crash_start = crash_start_;
  solution_->x.setZero(p.n());
  relaxed_problem_ = p;  // sized once: the relaxed retry copies into it without allocating
  // A problem of the same size whose solve runs the dual method through every variable's bound
  // (H's leading half dense, the unconstrained optimum below every lower bound of 0).
  warmup_ = p;
  const int n = p.n();
  warmup_.H.setIdentity();
  warmup_.H.topLeftCorner(n / 2, n / 2).array() += 0.1;
  warmup_.g.setOnes();
  warmup_.A.setZero();
  warmup_.b.setZero();
  warmup_.C.setZero();
  warmup_.d.setConstant(-1.0);
  warmup_.lb.setZero();
  warmup_.ub.setConstant(std::numeric_limits<double>::infinity());
  if (!record_.empty()) {
    record_file_ = std::fopen(record_.c_str(), "w");
    if (!record_file_) throw ParamError("record", "cannot write '" + record_ + "': " + std::strerror(errno));
  }
}

void QpSolver::start() {
  // Before the loop, a solve that brings the solver's code and workspace into the caches; then
  // the solver is reset, so the first tick's solve is the one it would have been.
  solution_->x.setZero();
  solver_.crash_start = false;  // the dual method's code ...
  solver_.solve(warmup_, solution_->x, false);
  solver_.crash_start = crash_start_;  // ... and the crash start's
  solution_->x.setZero();
  solver_.solve(warmup_, solution_->x, false);
  solver_.resize(warmup_.n(), static_cast<int>(warmup_.b.size()), static_cast<int>(warmup_.d.size()));
  solution_->x.setZero();
}

void QpSolver::update(const Tick&) {
  const QpProblem& p = *problem_;
  QpSolution& s = *solution_;
  const auto t0 = std::chrono::steady_clock::now();
  s.status = solver_.solve(p, s.x, warm_start_);
  int iterations = solver_.iterations();
  if (s.status != QpStatus::Optimal && relax_ && (p.relaxable || p.bounds_relaxable))
    s.status = solve_relaxed(p, s, iterations);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
  s.step = p.step;
  s.iterations = iterations;
  s.objective = solver_.objective();
  s.solve_us = static_cast<double>(ns) * 1e-3;
  ++solves_;
  solve_ns_.add(ns);
  iterations_.add(s.iterations * 1000);  // the histogram's unit is ns; read back as "µs" = count
  if (s.status != QpStatus::Optimal) {
    ++failures_;
    if (first_failure_step_ < 0) {
      first_failure_step_ = static_cast<long long>(p.step);
      first_failure_status_ = s.status;
    }
  }
  if (record_file_) {
    write_qp_record(record_file_, p, s);
    if (std::ferror(record_file_)) throw RunError("qp.record " + record_ + ": cannot write: " + std::strerror(errno));
    ++recorded_;
  }
}

// No solution with every row as asked: the rows the producer marked soft are softened and the QP
// solved again, cold (the failed active set is no guide). First their right-hand side moved
// halfway, a quarter, an eighth of the way towards the relaxed one (b_relaxed; the inequalities as
// asked), keeping as much of what was asked as the robot can give; then fully (b_relaxed, d_relaxed).
// Last, if that is not enough either, the bounds too (lb_relaxed, ub_relaxed).
QpStatus QpSolver::solve_relaxed(const QpProblem& p, QpSolution& s, int& iterations) {
  relaxed_problem_ = p;
  QpStatus status = QpStatus::NotSolved;
  const auto solve = [&] {
    status = solver_.solve(relaxed_problem_, s.x, false);
    iterations += solver_.iterations();
  };
  if (p.relaxable) {
    for (double keep = 0.5; keep > 0.1 && status != QpStatus::Optimal; keep *= 0.5) {
      relaxed_problem_.b = p.b_relaxed + keep * (p.b - p.b_relaxed);
      solve();
    }
    if (status != QpStatus::Optimal) {
      relaxed_problem_.b = p.b_relaxed;
      relaxed_problem_.d = p.d_relaxed;
      solve();
      if (status == QpStatus::Optimal) ++relaxed_fully_;
    }
  }
  if (status != QpStatus::Optimal && p.bounds_relaxable) {
    relaxed_problem_.lb = p.lb_relaxed;
    relaxed_problem_.ub = p.ub_relaxed;
    solve();
    if (status == QpStatus::Optimal) ++relaxed_bounds_;
  }
  if (status == QpStatus::Optimal) {
    ++relaxed_;
    if (first_relaxed_step_ < 0) first_relaxed_step_ = static_cast<long long>(p.step);
  }
  return status;
}

void QpSolver::stop() {
  if (!record_file_) return;
  std::FILE* f = record_file_;
  record_file_ = nullptr;
  const bool ok = std::fflush(f) == 0 && !std::ferror(f);
  const std::string why = ok ? "" : std::strerror(errno);
  if (std::fclose(f) != 0 || !ok)
    throw RunError("qp.record " + record_ + ": cannot write: " + (ok ? std::strerror(errno) : why.c_str()));
}

void QpSolver::summarize(Summary& s) const {
  std::string qp = "{\"solves\": " + std::to_string(solves_) + ", \"failures\": " + std::to_string(failures_) +
                   ", \"solve_us_median\": " + Summary::number(solve_ns_.quantile_us(0.5)) +
                   ", \"solve_us_p99\": " + Summary::number(solve_ns_.quantile_us(0.99)) +
                   ", \"iterations_median\": " + Summary::number(std::round(iterations_.quantile_us(0.5))) +
                   ", \"relaxed\": " + std::to_string(relaxed_) + ", \"relaxed_fully\": " + std::to_string(relaxed_fully_) +
                   ", \"relaxed_bounds\": " + std::to_string(relaxed_bounds_) +
                   ", \"crash_starts\": " + std::to_string(solver_.crash_starts()) +
                   ", \"crash_starts_failed\": " + std::to_string(solver_.crash_failures()) +
                   ", \"warm_start\": " + (warm_start_ ? "true" : "false");
  if (first_relaxed_step_ >= 0) qp += ", \"first_relaxed_step\": " + std::to_string(first_relaxed_step_);
  if (first_failure_step_ >= 0)
    qp += ", \"first_failure\": {\"step\": " + std::to_string(first_failure_step_) + ", \"status\": " +
          Summary::quote(to_string(first_failure_status_)) + "}";
  if (!record_.empty()) qp += ", \"recorded\": " + std::to_string(recorded_);
  s.set_json("qp", qp + "}");
}

}  // namespace wbc::plugins
