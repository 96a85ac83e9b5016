// The Goldfarb–Idnani solver on 1,000 random feasible QPs (KKT conditions to 1e-9), on infeasible,
// redundant and degenerate ones, with warm starts, and without allocating per solve.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <random>
#include <stdexcept>

#include "goldfarb_idnani.hpp"
#include "qp_record.hpp"

#include "support/counting_new.hpp"

using namespace wbc;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Random {
  std::mt19937_64 rng;
  explicit Random(unsigned seed) : rng(seed) {}
  double u(double a = -1, double b = 1) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
  Eigen::MatrixXd mat(int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int k = 0; k < m.size(); ++k) m.data()[k] = u();
    return m;
  }
  Eigen::VectorXd vec(int n, double a = -1, double b = 1) {
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) v[k] = u(a, b);
    return v;
  }
};

// A feasible QP around a random point x_f: equalities through it, inequalities and bounds with
// random slack, a third of them tight at x_f; the unconstrained minimum lies elsewhere.
QpProblem random_qp(Random& r, int n, int meq, int mineq) {
  QpProblem p;
  p.resize(n, meq, mineq, 0);
  p.A = r.mat(meq, n);
  Eigen::MatrixXd M = r.mat(n, n);
  p.H = M.transpose() * M / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  if (r.i(0, 1)) {
    // Half of them have the structure of a whole-body QP: a diagonal trailing block (the force
    // regularisation), which the solver factors separately, and equality rows of both kinds.
    const int nd = r.i(1, n - 1);
    p.H.rightCols(n - nd).setZero();
    p.H.bottomRows(n - nd).setZero();
    for (int i = nd; i < n; ++i) p.H(i, i) = r.u(0.01, 2.0);
    for (int i = 0; i < meq; ++i)
      if (r.i(0, 1)) p.A.row(i).tail(n - nd).setZero();
  }
  p.g = 2.0 * r.vec(n);
  Eigen::VectorXd xf = r.vec(n, -0.5, 0.5);
  p.b = p.A * xf;
  p.C = r.mat(mineq, n);
  p.d = p.C * xf;
  for (int k = 0; k < mineq; ++k)
    if (r.i(0, 2) > 0) p.d[k] -= r.u(0, 0.5);
  for (int k = 0; k < n; ++k) {
    if (r.i(0, 9) == 0) {  // a fixed variable (lb == ub), as the task set's off-support forces
      p.lb[k] = p.ub[k] = xf[k];
      continue;
    }
    int kind = r.i(0, 3);
    if (kind == 1 || kind == 3) p.lb[k] = xf[k] - (r.i(0, 2) ? r.u(0, 0.5) : 0.0);
    if (kind == 2 || kind == 3) p.ub[k] = xf[k] + (r.i(0, 2) ? r.u(0, 0.5) : 0.0);
  }
  return p;
}

struct Kkt {
  double stationarity, primal, complementarity, dual;
};

Kkt kkt(const QpProblem& p, const GoldfarbIdnani& s, const Eigen::VectorXd& x) {
  Eigen::VectorXd grad = p.H * x + p.g - p.A.transpose() * s.eq_multipliers() -
                         p.C.transpose() * s.ineq_multipliers() - s.lower_multipliers() +
                         s.upper_multipliers();
  const double scale = 1.0 + p.H.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff() + p.g.cwiseAbs().maxCoeff();
  Kkt k{grad.cwiseAbs().maxCoeff() / scale, 0, 0, 0};
  auto primal = [&](double v) { k.primal = std::max(k.primal, v); };
  if (p.A.rows()) primal((p.A * x - p.b).cwiseAbs().maxCoeff());
  Eigen::VectorXd sc = p.C * x - p.d;
  for (int i = 0; i < sc.size(); ++i) {
    primal(-sc[i]);
    k.complementarity = std::max(k.complementarity, std::fabs(s.ineq_multipliers()[i] * sc[i]));
    k.dual = std::max(k.dual, -s.ineq_multipliers()[i]);
  }
  for (int i = 0; i < p.n(); ++i) {
    if (std::isfinite(p.lb[i])) {
      primal(p.lb[i] - x[i]);
      k.complementarity = std::max(k.complementarity, std::fabs(s.lower_multipliers()[i] * (x[i] - p.lb[i])));
    }
    if (std::isfinite(p.ub[i])) {
      primal(x[i] - p.ub[i]);
      k.complementarity = std::max(k.complementarity, std::fabs(s.upper_multipliers()[i] * (p.ub[i] - x[i])));
    }
    k.dual = std::max({k.dual, -s.lower_multipliers()[i], -s.upper_multipliers()[i]});
  }
  return k;
}

TEST(GoldfarbIdnani, ThousandRandomFeasibleQps) {
  Random r(42);
  GoldfarbIdnani s;
  double worst[4] = {0, 0, 0, 0};
  int total_active = 0;
  long long crashes = 0, crash_failures = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = r.i(10, 80);
    const int meq = r.i(0, n / 3);
    const int mineq = r.i(0, 2 * n);
    QpProblem p = random_qp(r, n, meq, mineq);
    s.resize(n, meq, mineq);
    Eigen::VectorXd x(n);
    ASSERT_EQ(s.solve(p, x, false), QpStatus::Optimal) << "trial " << trial;
    crashes += s.crash_starts();  // cold: the crash start's guess first (resize() resets the count)
    crash_failures += s.crash_failures();
    Kkt k = kkt(p, s, x);
    worst[0] = std::max(worst[0], k.stationarity);
    worst[1] = std::max(worst[1], k.primal);
    worst[2] = std::max(worst[2], k.complementarity);
    worst[3] = std::max(worst[3], k.dual);
    EXPECT_NEAR(s.objective(), 0.5 * x.dot(p.H * x) + p.g.dot(x), 1e-8 * (1 + std::fabs(s.objective())));
    total_active += s.active_count() - meq;
  }
  EXPECT_LT(worst[0], 1e-9) << "stationarity";
  EXPECT_LT(worst[1], 1e-9) << "primal feasibility";
  EXPECT_LT(worst[2], 1e-9) << "complementarity";
  EXPECT_LT(worst[3], 1e-12) << "dual feasibility";
  EXPECT_GT(total_active, 5000);  // the inequalities do bind: the test exercises the active set
  // Both ends of the crash start: solved on its repaired guess, and left to the dual method.
  // (91 and 884 of 975: random QPs are far from their equality optimum; walking QPs are not,
  // WarmBlockOnRecordedWalkingQps.)
  EXPECT_GT(crashes - crash_failures, 50);
  EXPECT_GT(crash_failures, 50);
  std::printf("worst: stationarity %.2g, primal %.2g, complementarity %.2g; %d active inequalities; crash starts %lld "
              "(%lld left to the dual method)\n",
              worst[0], worst[1], worst[2], total_active, crashes, crash_failures);
}

TEST(GoldfarbIdnani, FastPathGivesTheSameSolution) {
  // The equality-only shortcut must agree with the full active-set method wherever it is taken.
  Random r(123);
  int taken = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = r.i(10, 60);
    QpProblem p = random_qp(r, n, n / 4, r.i(0, 1) ? 0 : n);
    if (r.i(0, 1)) {  // loose inequalities: the equality optimum often satisfies them
      p.d.array() -= 10.0;
      p.lb.array() -= 10.0;
      p.ub.array() += 10.0;
    }
    GoldfarbIdnani fast, full;
    fast.resize(n, n / 4, p.d.size());
    full.resize(n, n / 4, p.d.size());
    full.use_fast_path = false;
    Eigen::VectorXd xf(n), xg(n);
    ASSERT_EQ(fast.solve(p, xf, false), QpStatus::Optimal);
    ASSERT_EQ(full.solve(p, xg, false), QpStatus::Optimal);
    EXPECT_LT((xf - xg).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((fast.eq_multipliers() - full.eq_multipliers()).cwiseAbs().maxCoeff(), 1e-7) << trial;
    EXPECT_FALSE(full.fast_path());
    taken += fast.fast_path();
  }
  EXPECT_GT(taken, 50);
  EXPECT_LT(taken, 300);
}

TEST(GoldfarbIdnani, MatchesTheUnconstrainedAndEqualityOptimum) {
  Random r(3);
  const int n = 12, meq = 4;
  QpProblem p = random_qp(r, n, meq, 0);
  p.lb.setConstant(-kInf);
  p.ub.setConstant(kInf);
  GoldfarbIdnani s;
  s.resize(n, meq, 0);
  Eigen::VectorXd x(n);
  ASSERT_EQ(s.solve(p, x, false), QpStatus::Optimal);
  // KKT system solved directly.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + meq, n + meq);
  K.topLeftCorner(n, n) = p.H;
  K.topRightCorner(n, meq) = p.A.transpose();
  K.bottomLeftCorner(meq, n) = p.A;
  Eigen::VectorXd rhs(n + meq);
  rhs << -p.g, p.b;
  Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  EXPECT_LT((x - sol.head(n)).norm(), 1e-10);
}

TEST(GoldfarbIdnani, InfeasibleProblemsAreReported) {
  GoldfarbIdnani s;
  Eigen::VectorXd x(3);
  QpProblem p;
  // Inconsistent equalities.
  p.resize(3, 2, 0, 0);
  p.H.setIdentity();
  p.A << 1, 1, 0, 2, 2, 0;
  p.b << 1, 3;
  s.resize(3, 2, 0);
  EXPECT_EQ(s.solve(p, x, false), QpStatus::Infeasible);
  // Contradicting inequalities: x0 + x1 >= 1 and x0 + x1 <= -1.
  p.resize(3, 0, 2, 0);
  p.H.setIdentity();
  p.C << 1, 1, 0, -1, -1, 0;
  p.d << 1, 1;
  s.resize(3, 0, 2);
  EXPECT_EQ(s.solve(p, x, false), QpStatus::Infeasible);
  // Crossed bounds.
  p.resize(3, 0, 0, 0);
  p.H.setIdentity();
  p.lb[1] = 1;
  p.ub[1] = 0;
  s.resize(3, 0, 0);
  EXPECT_EQ(s.solve(p, x, false), QpStatus::Infeasible);
  // An equality against a bound.
  p.resize(3, 1, 0, 0);
  p.H.setIdentity();
  p.A << 0, 0, 1;
  p.b << 2;
  p.ub[2] = 1;
  s.resize(3, 1, 0);
  EXPECT_EQ(s.solve(p, x, false), QpStatus::Infeasible);
  // Not convex.
  p.resize(3, 0, 0, 0);
  s.resize(3, 0, 0);
  p.H.setIdentity();
  p.H(0, 0) = -1;
  EXPECT_EQ(s.solve(p, x, false), QpStatus::NumericalFailure);
  p.H.setIdentity();
  p.g[1] = std::nan("");
  EXPECT_EQ(s.solve(p, x, false), QpStatus::NumericalFailure);
  // Any non-finite coefficient of H or g, wherever it is (the check sums x·0).
  for (double bad : {std::nan(""), kInf, -kInf}) {
    for (int i = 0; i < 9; ++i) {
      p.H.setIdentity();
      p.g.setZero();
      p.H(i % 3, i / 3) = bad;
      EXPECT_EQ(s.solve(p, x, false), QpStatus::NumericalFailure) << bad << " at H(" << i % 3 << ", " << i / 3 << ")";
    }
    p.H.setIdentity();
    p.g[2] = bad;
    EXPECT_EQ(s.solve(p, x, false), QpStatus::NumericalFailure) << bad << " in g";
  }
  p.H.setIdentity();
  p.g << -1e308, 1e308, -1e-308;  // finite, however large or small
  EXPECT_EQ(s.solve(p, x, false), QpStatus::Optimal);
  // A problem of other sizes than the solver was resized to: an error, not a read out of bounds.
  s.resize(3, 1, 0);
  EXPECT_THROW(s.solve(p, x, false), std::invalid_argument);
}

TEST(GoldfarbIdnani, AnInequalityAtMinusInfinityIsNoConstraint) {
  // QpProblem::d_relaxed drops a row by its right-hand side alone (the matrix C is shared with
  // the unrelaxed problem): C x ≥ −inf never enters the active set, with or without the fast path.
  QpProblem p;
  p.resize(2, 0, 2, 0);
  p.H.setIdentity();
  p.g << -1, -1;  // unconstrained minimum (1, 1)
  p.C << -1, 0, 0, -1;
  p.d << -0.5, -0.25;  // x0 ≤ 0.5, x1 ≤ 0.25
  for (const bool fast : {true, false}) {
    GoldfarbIdnani s;
    s.use_fast_path = fast;
    s.resize(2, 0, 2);
    Eigen::VectorXd x(2);
    ASSERT_EQ(s.solve(p, x, false), QpStatus::Optimal);
    EXPECT_NEAR(x[0], 0.5, 1e-12);
    EXPECT_NEAR(x[1], 0.25, 1e-12);
    QpProblem q = p;
    q.d[1] = -kInf;
    ASSERT_EQ(s.solve(q, x, true), QpStatus::Optimal);  // warm: the dropped row was active
    EXPECT_NEAR(x[0], 0.5, 1e-12);
    EXPECT_NEAR(x[1], 1.0, 1e-12);
    EXPECT_EQ(s.ineq_multipliers()[1], 0);
  }
}

TEST(GoldfarbIdnani, RedundantAndDegenerateConstraints) {
  Random r(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 20;
    QpProblem base = random_qp(r, n, 5, 20);
    // Duplicate every equality (scaled) and every inequality; add a dependent equality.
    QpProblem p;
    p.resize(n, 11, 40, 0);
    p.H = base.H;
    p.g = base.g;
    p.A << base.A, 2.0 * base.A, base.A.row(0) + base.A.row(1);
    p.b << base.b, 2.0 * base.b, base.b[0] + base.b[1];
    p.C << base.C, base.C;
    p.d << base.d, base.d;
    p.lb = base.lb;
    p.ub = base.ub;
    GoldfarbIdnani s1, s2;
    s1.resize(n, 5, 20);
    s2.resize(n, 11, 40);
    Eigen::VectorXd x1(n), x2(n);
    QpStatus st1 = s1.solve(base, x1, false);
    if (st1 != QpStatus::Optimal) {
      int zero_tail = 0, nd = n;
      while (nd > 1 && base.H.col(nd - 1).head(nd - 1).cwiseAbs().maxCoeff() == 0) --nd;
      for (int i = 0; i < 5; ++i) zero_tail += base.A.row(i).tail(n - nd).cwiseAbs().maxCoeff() == 0;
      std::printf("trial %d: nd %d, zero-tail rows %d, iterations %d, active %d\n", trial, nd, zero_tail,
                  s1.iterations(), s1.active_count());
    }
    ASSERT_EQ(st1, QpStatus::Optimal) << "base, trial " << trial;
    ASSERT_EQ(s2.solve(p, x2, false), QpStatus::Optimal) << trial;
    EXPECT_LT((x1 - x2).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
  // Degenerate vertex: many constraints through one point, all binding.
  const int n = 4;
  QpProblem p;
  p.resize(n, 0, 12, 0);
  p.H.setIdentity();
  p.g.setConstant(-10);  // pulls x towards (10, 10, 10, 10)
  Random r2(5);
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd a = -r2.vec(n, 0.1, 1.0);  // a·x >= a·1: all pass through x = 1
    p.C.row(k) = a.transpose();
    p.d[k] = a.sum();
  }
  p.ub.setConstant(1.0);  // and the bounds too
  GoldfarbIdnani s;
  s.resize(n, 0, 12);
  Eigen::VectorXd x(n);
  ASSERT_EQ(s.solve(p, x, false), QpStatus::Optimal);
  EXPECT_LT((x - Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-9);
  Kkt k = kkt(p, s, x);
  EXPECT_LT(k.stationarity, 1e-9);
}

TEST(GoldfarbIdnani, WarmStartSameSolutionFewerIterations) {
  Random r(77);
  long cold_total = 0, warm_total = 0;
  int warm_not_worse = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    const int n = r.i(20, 60);
    QpProblem p = random_qp(r, n, n / 5, n);
    GoldfarbIdnani warm, cold;
    warm.crash_start = cold.crash_start = false;  // the dual method's own iterations, warm vs cold
    warm.resize(n, n / 5, n);
    cold.resize(n, n / 5, n);
    Eigen::VectorXd xw(n), xc(n);
    ASSERT_EQ(warm.solve(p, xw, false), QpStatus::Optimal);
    // The next "tick": a slightly different cost.
    p.g += 0.01 * r.vec(n);
    ASSERT_EQ(warm.solve(p, xw, true), QpStatus::Optimal);
    ASSERT_EQ(cold.solve(p, xc, false), QpStatus::Optimal);
    EXPECT_LT((xw - xc).cwiseAbs().maxCoeff(), 1e-9);
    cold_total += cold.iterations();
    warm_total += warm.iterations();
    warm_not_worse += warm.iterations() <= cold.iterations();
  }
  std::printf("iterations: cold %ld, warm %ld; warm not worse in %d of %d\n", cold_total, warm_total,
              warm_not_worse, trials);
  EXPECT_LT(warm_total, cold_total);
  EXPECT_GE(warm_not_worse, trials * 9 / 10);
}

TEST(GoldfarbIdnani, WarmBlockSameSolutionAsPureGoldfarbIdnani) {
  // warm_block: sequences of slowly changing QPs, each solved warm from the last; every solution
  // and multiplier as pure Goldfarb–Idnani's (cold, no fast path) to 1e-9, and the block taken
  // (the fast path ending on the guessed active set) on most of those with active inequalities.
  Random r(91);
  int with_active = 0, guessed = 0;
  for (int seq = 0; seq < 40; ++seq) {
    const int n = r.i(20, 60);
    QpProblem p = random_qp(r, n, n / 5, n);
    GoldfarbIdnani block, pure;
    block.warm_block = true;
    pure.use_fast_path = false;
    block.resize(n, n / 5, n);
    pure.resize(n, n / 5, n);
    Eigen::VectorXd xb(n), xp(n);
    const Eigen::VectorXd g0 = p.g;
    for (int tick = 0; tick < 20; ++tick) {
      p.g = g0 + 0.002 * tick * Eigen::VectorXd::Ones(n);
      ASSERT_EQ(block.solve(p, xb, tick > 0), QpStatus::Optimal);
      ASSERT_EQ(pure.solve(p, xp, false), QpStatus::Optimal);
      ASSERT_LT((xb - xp).cwiseAbs().maxCoeff(), 1e-9) << seq << " " << tick;
      ASSERT_LT((block.ineq_multipliers() - pure.ineq_multipliers()).cwiseAbs().maxCoeff(), 1e-7) << seq << " " << tick;
      const bool active = pure.ineq_multipliers().maxCoeff() > 0 || pure.lower_multipliers().maxCoeff() > 0 ||
                          pure.upper_multipliers().maxCoeff() > 0;
      if (tick > 0 && active) {
        ++with_active;
        guessed += block.fast_path();
      }
    }
  }
  std::printf("ticks with active inequalities: %d, solved on the guessed set: %d\n", with_active, guessed);
  EXPECT_GT(with_active, 300);
  EXPECT_GT(guessed, with_active / 2);
}

TEST(GoldfarbIdnani, WarmBlockOnRecordedWalkingQps) {
  // The QPs of walk_impedance over a 4 cm box (2.6 s: the walk's start, steps, the box landing),
  // recorded by qp.record, solved in order warm with warm_block: the solutions of pure
  // Goldfarb–Idnani to 1e-9, and most hard ones (the equality optimum violates an inequality) end
  // on the fast path's guess.
  const std::string file = (std::filesystem::temp_directory_path() / "wbc_test_qp_record.txt").string();
  const std::string cmd = std::string("cd ") + WBC_TEST_SOURCE_DIR + " && " + WBC_TEST_HOST +
                          " configs/graphs/walk_impedance.xml --set sim.scene=configs/scenes/step_obstacle.xml"
                          " --set qp.record=" + file + " --duration 2.6 --quiet > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::vector<RecordedQp> qps = read_qp_records(file);
  std::filesystem::remove(file);
  ASSERT_EQ(qps.size(), 2600u);
  const QpProblem& p0 = qps[0].problem;
  GoldfarbIdnani block, pure, eq, crash;
  block.warm_block = true;
  pure.use_fast_path = false;
  eq.crash_start = false;  // hard: the equality optimum itself violates an inequality
  for (GoldfarbIdnani* s : {&block, &pure, &eq, &crash}) s->resize(p0.n(), p0.b.size(), p0.d.size());
  Eigen::VectorXd xb(p0.n()), xp(p0.n()), xe(p0.n()), xc(p0.n());
  int hard = 0, guessed = 0, crashed = 0;
  long long iterations_cold = 0, iterations_crash = 0;
  double worst = 0, worst_crash = 0;
  for (size_t k = 0; k < qps.size(); ++k) {
    ASSERT_EQ(block.solve(qps[k].problem, xb, true), QpStatus::Optimal) << k;
    ASSERT_EQ(pure.solve(qps[k].problem, xp, false), QpStatus::Optimal) << k;
    eq.solve(qps[k].problem, xe, false);
    // Cold (no warm set): the crash start's guess, the violated inequalities, repaired.
    ASSERT_EQ(crash.solve(qps[k].problem, xc, false), QpStatus::Optimal) << k;
    worst = std::max(worst, (xb - xp).cwiseAbs().maxCoeff() / (1.0 + xp.cwiseAbs().maxCoeff()));
    worst_crash = std::max(worst_crash, (xc - xp).cwiseAbs().maxCoeff() / (1.0 + xp.cwiseAbs().maxCoeff()));
    if (!eq.fast_path()) {
      ++hard;
      guessed += block.fast_path();
      crashed += crash.fast_path();
      iterations_cold += eq.iterations();
      iterations_crash += crash.iterations();
    }
  }
  std::printf("recorded QPs: %zu, hard %d, solved on the guessed active set %d; largest difference %.2g\n", qps.size(), hard,
              guessed, worst);
  std::printf("cold: the crash start solves %d of the hard ones on its guess (dual iterations %lld -> %lld); largest "
              "difference %.2g\n",
              crashed, iterations_cold, iterations_crash, worst_crash);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_crash, 1e-9);
  EXPECT_GT(hard, 500);
  EXPECT_GT(crashed, hard * 9 / 10);
  EXPECT_LT(iterations_crash * 5, iterations_cold);  // 3,677 against 34,153
  // With the contact forces' bounds fixed instead of added as columns and a wrong guess repaired
  // in place, nearly all of them (1,600 of 1,613; 1,359 when the bounds were columns and a wrong
  // guess went straight to the dual method).
  EXPECT_GT(guessed, hard * 95 / 100);
}

TEST(GoldfarbIdnani, WarmBlockKeepsItsSetWhenVariablesAreFixedOrFreed) {
  // A foot lifting off or landing fixes or frees its force variables (lb == ub), which renumbers
  // the solver's view of the problem. The block warm start keeps its set by variable, so the tick
  // of the change still starts from the last active set. Sequences of slowly changing structured
  // QPs (a diagonal trailing block, its variables ≥ 0); at tick 8 the trailing variables at their
  // bound are fixed there (as the plan lifts a foot whose forces it has taken to zero), at tick 16
  // freed again. Every solution is pure Goldfarb–Idnani's to 1e-9; on the change ticks the fast
  // path ends on the carried set (without the carrying: on none, the warm set was dropped).
  Random r(57);
  int changes[2] = {0, 0}, guessed[2] = {0, 0};
  for (int seq = 0; seq < 60; ++seq) {
    const int n = r.i(24, 48), meq = n / 6, mineq = n / 2;
    QpProblem p = random_qp(r, n, meq, mineq);
    const int nd = n / 2;
    p.H.rightCols(n - nd).setZero();
    p.H.bottomRows(n - nd).setZero();
    for (int i = nd; i < n; ++i) {
      p.H(i, i) = r.u(0.01, 2.0);
      p.lb[i] = 0.0;
      p.ub[i] = kInf;
    }
    GoldfarbIdnani block, pure;
    block.warm_block = true;
    pure.use_fast_path = false;
    block.resize(n, meq, mineq);
    pure.resize(n, meq, mineq);
    Eigen::VectorXd xb(n), xp(n);
    const Eigen::VectorXd g0 = p.g;
    std::vector<int> at_zero;
    for (int tick = 0; tick < 24; ++tick) {
      p.g = g0 + 0.002 * tick * Eigen::VectorXd::Ones(n);
      if (tick == 8)
        for (const int i : at_zero) p.ub[i] = 0.0;
      if (tick == 16)
        for (const int i : at_zero) p.ub[i] = kInf;
      if (pure.solve(p, xp, false) != QpStatus::Optimal) break;  // this sequence left the feasible set
      ASSERT_EQ(block.solve(p, xb, tick > 0), QpStatus::Optimal) << seq << " " << tick;
      ASSERT_LT((xb - xp).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + xp.cwiseAbs().maxCoeff())) << seq << " " << tick;
      if (tick == 7) {
        at_zero.clear();
        for (int i = nd; i < n; ++i)
          if (pure.lower_multipliers()[i] > 0) at_zero.push_back(i);
      }
      const bool active = pure.ineq_multipliers().maxCoeff() > 0 || pure.lower_multipliers().maxCoeff() > 0 ||
                          pure.upper_multipliers().maxCoeff() > 0;
      if ((tick == 8 || tick == 16) && active && !at_zero.empty()) {
        ++changes[tick == 16];
        guessed[tick == 16] += block.fast_path();
      }
    }
  }
  std::printf("change ticks with active inequalities: fixing %d (solved on the carried set %d), freeing %d (%d)\n",
              changes[0], guessed[0], changes[1], guessed[1]);
  EXPECT_GT(changes[0], 40);
  EXPECT_GT(changes[1], 40);
  EXPECT_GT(guessed[0], changes[0] * 9 / 10);
  EXPECT_GT(guessed[1], changes[1] * 3 / 4);
}

TEST(GoldfarbIdnani, ResizeForgetsEverythingSolvedBefore) {
  // The QpSolver component solves a warm-up problem in start() and then resizes the solver, so
  // that the first tick's QP meets warm caches but the same solver state as without it: after
  // resize(), a sequence of warm block solves gives the same bits as on a fresh solver.
  Random r(23);
  const int n = 40, meq = 8, mineq = 20;
  QpProblem p = random_qp(r, n, meq, mineq);
  GoldfarbIdnani used, fresh;
  for (GoldfarbIdnani* s : {&used, &fresh}) {
    s->warm_block = true;
    s->resize(n, meq, mineq);
  }
  Eigen::VectorXd xu(n), xf(n);
  QpProblem other = random_qp(r, n, meq, mineq);
  for (int k = 0; k < 5; ++k) used.solve(other, xu, k > 0);
  used.resize(n, meq, mineq);
  const Eigen::VectorXd g0 = p.g;
  for (int tick = 0; tick < 20; ++tick) {
    p.g = g0 + 0.003 * tick * Eigen::VectorXd::Ones(n);
    const QpStatus su = used.solve(p, xu, tick > 0), sf = fresh.solve(p, xf, tick > 0);
    ASSERT_EQ(su, sf) << tick;
    ASSERT_EQ(used.iterations(), fresh.iterations()) << tick;
    ASSERT_EQ(used.fast_path(), fresh.fast_path()) << tick;
    for (int i = 0; i < n; ++i) ASSERT_EQ(xu[i], xf[i]) << tick << " " << i;  // bit for bit
  }
}

TEST(GoldfarbIdnani, NoAllocationPerSolve) {
  Random r(9);
  QpProblem p = random_qp(r, 60, 18, 44);
  GoldfarbIdnani s;
  s.resize(60, 18, 44);
  Eigen::VectorXd x(60);
  ASSERT_EQ(s.solve(p, x, false), QpStatus::Optimal);
  g_allocs = 0;
  g_count_allocs = true;
  QpStatus a = s.solve(p, x, true);
  QpStatus b = s.solve(p, x, false);
  s.warm_block = true;  // the guessed active set and the block start
  QpStatus c = s.solve(p, x, true);
  p.g *= 1.01;
  QpStatus d = s.solve(p, x, true);
  g_count_allocs = false;
  EXPECT_EQ(a, QpStatus::Optimal);
  EXPECT_EQ(b, QpStatus::Optimal);
  EXPECT_EQ(c, QpStatus::Optimal);
  EXPECT_EQ(d, QpStatus::Optimal);
  EXPECT_EQ(g_allocs.load(), 0);
}

}  // namespace
