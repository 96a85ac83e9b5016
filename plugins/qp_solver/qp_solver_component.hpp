#pragma once
// The QP solver as a component: QpProblem in, QpSolution out, with the Goldfarb–Idnani solver,
// warm-started from the previous tick's active set. `record` (a file) writes every problem and
// its solution (qp_record.hpp) for offline comparisons; recording does I/O in the loop. A problem
// with no solution that its producer marked relaxable is solved again on its relaxed right-hand
// side, then bounds (`relax`; counted as `relaxed`, not as a failure).

#include <cstdio>
#include <string>

#include "executor/timing_histogram.hpp"
#include "goldfarb_idnani.hpp"
#include "wbc/component.hpp"

namespace wbc::plugins {

class QpSolver : public Component {
 public:
  ~QpSolver() override;
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;
  void stop() override;
  void summarize(Summary& s) const override;

 private:
  Input<QpProblem> problem_;
  Output<QpSolution> solution_;
  QpStatus solve_relaxed(const QpProblem& p, QpSolution& s, int& iterations);

  bool warm_start_ = true, fast_path_ = true, warm_block_ = true, crash_start_ = true, relax_ = true;
  int max_iterations_ = 500;
  std::string record_;
  GoldfarbIdnani solver_;
  std::FILE* record_file_ = nullptr;
  long long solves_ = 0, failures_ = 0, recorded_ = 0;
  long long first_failure_step_ = -1, relaxed_ = 0, relaxed_fully_ = 0, relaxed_bounds_ = 0;
  long long first_relaxed_step_ = -1;
  QpProblem relaxed_problem_;
  QpProblem warmup_;  // solved once in start(): the first tick's QP does not pay for cold code and data
  QpStatus first_failure_status_ = QpStatus::Optimal;
  TimingHistogram solve_ns_, iterations_;
};

}  // namespace wbc::plugins
