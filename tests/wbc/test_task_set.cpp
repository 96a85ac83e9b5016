// The task set alone on a hand-made robot state: the joint-limit bounds on ξ̈ and the joints'
// viscous damping in the torque map τ = T x + t (eq. 9); with the QP solver, a landing's rows
// and the joint-limit bounds relaxed when the QP as asked has no solution.
#include <cmath>
#include <cstdint>
#include <limits>

#include "support/component_harness.hpp"
#include "support/counting_new.hpp"
#include "support/standing_state.hpp"
#include "support/test_util.hpp"
#include "wbc/model/model.hpp"
#include "wbc/model/robot_description.hpp"
#include "wbc/parameter.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/qp.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

const std::string kRoot = WBC_TEST_SOURCE_DIR;

struct TaskSetRig : ComponentHarness {
  RobotDescription robot = load_robot_description(kRoot + "/configs/robots/humanoid28.xml");
  RobotState state;
  CentroidalReference com_ref;   // invalid: hold the initial CoM
  Support support;               // invalid: both feet in support
  SwingFootReference swing;      // no swing foot
  ContactWrenches contact;       // no estimate yet
  // `set`: one parameter (NAME=VALUE); `configure`: false for a test of what configure() refuses.
  explicit TaskSetRig(const std::string& set = "", bool configure = true)
      : ComponentHarness("TaskSet", WBC_TEST_PLUGIN_DIR) {
    EXPECT_EQ(ComponentHarness::set("robot", kRoot + "/configs/robots/humanoid28.xml"), "");
    if (!set.empty()) EXPECT_EQ(ComponentHarness::set(set), "");
    state = standing_state(robot);
    wire("state", &state);
    wire("com_ref", &com_ref);
    wire("support", &support);
    wire("swing_ref", &swing);
    wire("contact", &contact);
    if (configure) component->configure();
  }
  int joint(const std::string& name) const {
    for (int j = 0; j < state.nj; ++j)
      if (robot.joints[j].name == name) return j;
    return -1;
  }
  const QpProblem& problem() const { return output<QpProblem>("problem"); }
};

// The real QP solver on one problem, ticked by hand; `set` is one of its parameters (NAME=VALUE).
struct SolverRig {
  ComponentHarness h{"QpSolver", WBC_TEST_PLUGIN_DIR};
  explicit SolverRig(const QpProblem& p, const std::string& set = "") {
    if (!set.empty()) EXPECT_EQ(h.set(set), "");
    h.wire("problem", &p);
    h.component->configure();
  }
  const QpSolution& tick(std::uint64_t i) {
    h.tick(i);
    return h.output<QpSolution>("solution");
  }
  std::string summary() const {
    Summary sum;
    h.component->summarize(sum);
    return sum.to_json();
  }
};

}  // namespace

TEST(TaskSet, AJointAtItsLimitIsNotDrivenFurtherIn) {
  TaskSetRig rig;
  const int knee = rig.joint("right_knee");
  ASSERT_GE(knee, 0);
  const JointDesc& jd = rig.robot.joints[knee];
  const int r = jd.vadr;
  // At the stand pose, still: far from the limits, loose bounds on both sides.
  rig.tick(0);
  const double T = 0.1;  // tasks.limit_horizon
  const double q0 = rig.state.q[knee];
  EXPECT_NEAR(rig.problem().lb[r], 2 * (jd.lower - q0) / (T * T), 1e-9);
  EXPECT_NEAR(rig.problem().ub[r], 2 * (jd.upper - q0) / (T * T), 1e-9);
  EXPECT_LT(rig.problem().lb[r], -10);
  // Stretched onto its lower stop (0, straight) and still extending: q̈ must be positive.
  rig.state.q[knee] = jd.lower;
  rig.state.qd[knee] = -1.0;
  rig.tick(1);
  EXPECT_NEAR(rig.problem().lb[r], 2 * (0 - (-1.0) * T) / (T * T), 1e-9);  // 200 rad/s²: brake
  EXPECT_GT(rig.problem().lb[r], 0);
  EXPECT_LE(rig.problem().lb[r], rig.problem().ub[r]);
  // Racing toward it from inside: the bound brakes before the stop is reached.
  rig.state.q[knee] = 0.2;
  rig.state.qd[knee] = -4;
  rig.tick(2);
  EXPECT_NEAR(rig.problem().lb[r], 2 * (0 - 0.2 + 0.4) / (T * T), 1e-9);
  EXPECT_GT(rig.problem().lb[r], 0);
}

TEST(TaskSet, NoLimitsWithAZeroHorizon) {
  TaskSetRig rig("limit_horizon=0");
  const int knee = rig.joint("right_knee");
  rig.state.q[knee] = 0;
  rig.state.qd[knee] = -1;
  rig.tick(0);
  EXPECT_TRUE(std::isinf(rig.problem().lb[rig.robot.joints[knee].vadr]));
}

TEST(TaskSet, TheTorqueMapCarriesTheJointsDamping) {
  TaskSetRig with, without("damping_compensation=false");
  for (TaskSetRig* rig : {&with, &without})
    for (int j = 0; j < rig->state.nj; ++j) rig->state.qd[j] = 0.5 + 0.1 * j;
  with.tick(0);
  without.tick(0);
  for (int j = 0; j < with.state.nj; ++j) {
    const double d = with.robot.joints[j].damping;
    EXPECT_NEAR(with.problem().t[j] - without.problem().t[j], d * with.state.qd[j], 1e-9) << with.robot.joints[j].name;
  }
  EXPECT_GT(with.robot.joints[with.joint("right_knee")].damping, 0);
}

TEST(TaskSet, ASupportFootsNormalForceIsBoundedAboveWhenAsked) {
  // Support::max_force (a landed foot's ramp, impedance.hold_force_rate): the row
  // −Σ nᵀ U β ≥ −f_max, the negated row of the smallest force; no row without a bound.
  TaskSetRig rig;
  rig.support.valid = true;
  rig.support.in_support = {true, true};
  rig.support.min_force = {0, 10};
  rig.tick(0);
  const int nj = rig.state.nj;
  const QpProblem& p = rig.problem();
  ASSERT_EQ(p.C.rows(), 2 * nj + 4);
  EXPECT_EQ(p.C.row(2 * nj + 3).norm(), 0);  // infinite max_force: no bound
  EXPECT_EQ(p.d[2 * nj + 3], 0);
  EXPECT_GT(p.C.row(2 * nj + 1).norm(), 0);  // the floor of 10 N
  EXPECT_EQ(p.d[2 * nj + 1], 10);
  rig.support.max_force = {std::numeric_limits<double>::infinity(), 100};
  rig.tick(1);
  EXPECT_EQ(p.d[2 * nj + 3], -100);
  EXPECT_LT((p.C.row(2 * nj + 3) + p.C.row(2 * nj + 1)).norm(), 1e-12);
  EXPECT_EQ(p.C.row(2 * nj + 2).norm(), 0);  // the left foot's bound stays off
  // A foot out of support has neither.
  rig.support.in_support = {true, false};
  rig.tick(2);
  EXPECT_EQ(p.C.row(2 * nj + 3).norm(), 0);
  EXPECT_EQ(p.C.row(2 * nj + 1).norm(), 0);
}

TEST(TaskSet, TheContactRowsFollowTheSupportFeet) {
  // Rows 6 + 6k .. 6 + 6k + 5 of A: foot k's sole Jacobian on ξ̈ while it supports, all zero
  // (no constraint) while it swings, and the same rows again when it lands; never a force column.
  TaskSetRig rig;
  rig.support.valid = true;
  rig.support.in_support = {true, true};
  rig.tick(0);
  const QpProblem& p = rig.problem();
  const int nv = 6 + rig.state.nj, nb = static_cast<int>(p.A.cols()) - nv;  // ξ̈, then the forces β
  const Eigen::MatrixXd both = p.A;
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(both.middleRows(6 + 6 * k, 6).leftCols(nv).norm(), 0) << k;
    EXPECT_EQ(both.middleRows(6 + 6 * k, 6).rightCols(nb).norm(), 0) << k;
  }
  rig.support.in_support = {true, false};
  rig.tick(1);
  EXPECT_EQ(p.A.middleRows(12, 6).norm(), 0);
  EXPECT_EQ(p.b.segment<6>(12).norm(), 0);
  EXPECT_EQ(p.A.middleRows(6, 6), both.middleRows(6, 6));
  rig.support.in_support = {false, true};
  rig.tick(2);
  EXPECT_EQ(p.A.middleRows(6, 6).norm(), 0);
  EXPECT_EQ(p.A.middleRows(12, 6), both.middleRows(12, 6));
  rig.support.in_support = {true, true};
  rig.tick(3);
  EXPECT_EQ(p.A, both);  // the state has not moved: the same rows
}

TEST(TaskSet, AFootOnAnEdgeCarriesForceThereAndTurnsFreelyAboutIt) {
  // Support::edge: the right foot resting on its heel (x −1). Its toe corners carry no force; the
  // point between its heel corners does not move (A's linear rows: that point's Jacobian); the sole
  // does not turn about its x and z axes (rows: Rᵀ J_ω), it turns freely about y (a zero row).
  TaskSetRig plain, rig;
  for (TaskSetRig* r : {&plain, &rig}) {
    r->support.valid = true;
    r->support.in_support = {true, true};
  }
  rig.support.edge[1] = {-1, 0};
  plain.tick(0);
  rig.tick(0);
  const QpProblem& p = rig.problem();
  const Model m = build_model(rig.robot);
  Data d(m);
  Eigen::VectorXd q(m.nq), v(m.nv);
  state_to_configuration(rig.robot, rig.state, q, &v);
  compute_all(m, d, q, v);
  const FootDesc& f = rig.robot.feet[1];
  Eigen::Vector3d mid = Eigen::Vector3d::Zero(), heel = Eigen::Vector3d::Zero();
  for (const auto& c : f.contacts) mid += c / 4;
  for (const auto& c : f.contacts)
    if (c.x() < mid.x()) heel += c / 2;
  Matrix6Xd J(6, m.nv);
  frame_jacobian(m, d, FrameRef{f.body, heel, Eigen::Matrix3d::Identity()}, J);
  const Eigen::Matrix3d R = frame_rotation(m, d, m.frame(rig.robot.sites[f.sole_site].name));
  const Eigen::MatrixXd Jr = R.transpose() * J.bottomRows<3>();
  const auto rows = p.A.middleRows(12, 6).leftCols(m.nv);
  EXPECT_LT((rows.topRows(3) - J.topRows<3>()).norm(), 1e-9);
  EXPECT_LT((rows.row(3) - Jr.row(0)).norm(), 1e-9);
  EXPECT_EQ(rows.row(4).norm(), 0);
  EXPECT_EQ(p.b[16], 0);
  EXPECT_LT((rows.row(5) - Jr.row(2)).norm(), 1e-9);
  EXPECT_GT((rows.topRows(3) - plain.problem().A.middleRows(15, 3).leftCols(m.nv)).norm(), 1e-3);  // not the sole centre's
  EXPECT_EQ(p.A.middleRows(6, 6), plain.problem().A.middleRows(6, 6));  // the left foot: as ever
  const int edges = 4;
  for (int c = 0; c < 4; ++c) {
    const auto ub = p.ub.segment(m.nv + (4 + c) * edges, edges);
    if (f.contacts[c].x() > mid.x()) EXPECT_EQ(ub.norm(), 0) << c;
    else EXPECT_TRUE(std::isinf(ub.minCoeff())) << c;
  }
  // The heel's pyramids: tasks.edge_mu (0.25) instead of mu (0.7), in the floating-base rows.
  const auto heel_cols = p.A.topRows(3).middleCols(m.nv + 4 * edges, 4 * edges);
  for (int col = 0; col < 4 * edges; ++col) {
    const Eigen::Vector3d u = -heel_cols.col(col);  // the edge's direction, world (the sole flat)
    if (f.contacts[col / edges].x() > mid.x()) continue;
    EXPECT_NEAR(std::hypot(u.x(), u.y()) / u.z(), 0.25, 1e-3) << col;
  }
  // Back on the whole sole: the plain rows again.
  rig.support.edge[1] = {0, 0};
  rig.tick(1);
  EXPECT_EQ(p.A, plain.problem().A);
  EXPECT_EQ(p.ub, plain.problem().ub);
}

TEST(TaskSet, ACopMarginMovesTheContactPointsInsideTheSole) {
  // tasks.cop_margin: the QP's corner points sit that far inside the sole in x and y. A corner
  // force's moment about the floating base changes by δ × f (δ the corner's move), its linear part
  // not at all: checked on A's floating-base rows for every corner and pyramid edge, whatever the
  // frame the base's angular velocity is expressed in (a norm).
  const double m = 0.01, mu = 0.7;
  TaskSetRig plain, inset("cop_margin=0.01");
  for (TaskSetRig* r : {&plain, &inset}) {
    r->support.valid = true;
    r->support.in_support = {true, true};
    r->tick(0);
  }
  const int nv = 6 + plain.state.nj, edges = 4;
  const Eigen::MatrixXd dA = inset.problem().A.topRows(6).rightCols(8 * edges) - plain.problem().A.topRows(6).rightCols(8 * edges);
  EXPECT_LT(dA.topRows(3).norm(), 1e-12);
  for (int k = 0; k < 2; ++k) {
    const auto& contacts = plain.robot.feet[k].contacts;
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (const auto& c : contacts) mid += c / 4;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d delta(-std::copysign(m, contacts[c].x() - mid.x()), -std::copysign(m, contacts[c].y() - mid.y()), 0);
      for (int e = 0; e < edges; ++e) {
        const double th = 2 * std::acos(-1.0) * e / edges;
        const Eigen::Vector3d u = Eigen::Vector3d(mu * std::cos(th), mu * std::sin(th), 1).normalized();
        const int col = (4 * k + c) * edges + e;
        EXPECT_NEAR(dA.col(col).tail(3).norm(), delta.cross(u).norm(), 1e-4) << "foot " << k << " corner " << c << " edge " << e;
      }
    }
  }
  EXPECT_EQ(inset.problem().A.leftCols(nv), plain.problem().A.leftCols(nv));  // the ξ̈ part: the same
  // A margin that leaves nothing of the sole is refused, naming the parameter.
  TaskSetRig wide("cop_margin=0.05", false);  // the soles are 0.1 m wide
  try {
    wide.component->configure();
    ADD_FAILURE() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.param(), "cop_margin");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("leaves nothing of the left sole"));
  }
}

TEST(TaskSet, AStraightSwingKneeIsBentWhileTheFootRises) {
  // tasks.swing_knee_bend (swing_knee.hpp): the right foot swinging, its reference rising, its
  // knee nearly straight and still extending. The task adds w to the knee's diagonal and
  // −w (kp (bend − b) − kd ḃ) to the gradient, w = 4 · (bend − b) / bend; nothing when off.
  TaskSetRig on, off("swing_knee_bend=0");
  const int knee = on.joint("right_knee");
  ASSERT_GE(knee, 0);
  const int r = on.robot.joints[knee].vadr;
  ASSERT_EQ(on.robot.joints[knee].lower, 0);
  const auto tick = [&](double q, double qd, double vz, bool right_in_support, int t) {
    for (TaskSetRig* rig : {&on, &off}) {
      rig->support.valid = true;
      rig->support.in_support = {true, right_in_support};
      rig->swing.foot = 1;
      rig->swing.phase = 0.2;
      rig->swing.vel = {0.5, 0, vz};
      rig->state.q[knee] = q;
      rig->state.qd[knee] = qd;
      rig->tick(t);
    }
  };
  tick(0.05, -0.5, 0.3, false, 0);
  const double w = 4 * (0.2 - 0.05) / 0.2;
  EXPECT_NEAR(on.problem().H(r, r) - off.problem().H(r, r), w, 1e-9);
  EXPECT_NEAR(on.problem().g[r] - off.problem().g[r], -w * (200 * 0.15 - 20 * -0.5), 1e-9);
  EXPECT_EQ(on.problem().H(r + 1, r + 1), off.problem().H(r + 1, r + 1));  // the ankle: untouched
  // Bending already: no damping of the bending, the pull toward the bend only.
  tick(0.05, 0.5, 0.3, false, 1);
  EXPECT_NEAR(on.problem().g[r] - off.problem().g[r], -w * (200 * 0.15), 1e-9);
  // At the bend the weight is 0: the task fades out continuously.
  tick(0.2, 0.0, 0.3, false, 2);
  EXPECT_EQ(on.problem().H(r, r), off.problem().H(r, r));
  EXPECT_EQ(on.problem().g[r], off.problem().g[r]);
  // A falling reference (the descent: the leg may reach down straight), or the foot in support: nothing.
  tick(0.05, -0.5, -0.3, false, 3);
  EXPECT_EQ(on.problem().H(r, r), off.problem().H(r, r));
  tick(0.05, -0.5, 0.3, true, 4);
  EXPECT_EQ(on.problem().H(r, r), off.problem().H(r, r));
}

TEST(TaskSet, KneesMustNameJointsOfTheRobot) {
  TaskSetRig rig("knees=left_knee,right_kne", false);
  try {
    rig.component->configure();
    ADD_FAILURE() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.param(), "knees");
    EXPECT_STREQ(e.what(), "'right_kne' is not a joint of the robot with a lower limit (expected LEFT,RIGHT)");
  }
}

TEST(TaskSet, ALandingsWishesAreTheRelaxableRows) {
  // QpProblem::relaxable: a held foot's extra damping (Support::damping) and its force floor and
  // ceiling (min_force, max_force) are what the solver may soften when the QP has no solution;
  // the floating-base rows, the contact rows' own damping and the torque limits stay as they are.
  TaskSetRig rig;
  for (int j = 0; j < rig.state.nj; ++j) rig.state.qd[j] = 0.3 * std::sin(j);
  rig.state.base_linvel[2] = -0.4;  // landing: the feet move
  rig.tick(0);
  const QpProblem& p = rig.problem();
  EXPECT_FALSE(p.relaxable);  // nothing asked beyond the physics
  const Eigen::VectorXd b_plain = p.b;
  rig.support.valid = true;
  rig.support.in_support = {true, true};
  rig.support.damping = {0, 60};
  rig.support.min_force = {0, 40};
  rig.support.max_force = {std::numeric_limits<double>::infinity(), 140};
  rig.tick(1);
  const int nj = rig.state.nj;
  ASSERT_TRUE(p.relaxable);
  // The right foot's rows (6 + 6 .. 17) ask for 60 more damping; relaxed, they are the plain ones.
  EXPECT_GT((p.b.segment<6>(12) - b_plain.segment<6>(12)).norm(), 1e-3);
  EXPECT_LT((p.b_relaxed - b_plain).norm(), 1e-9 * (1 + b_plain.norm()));
  EXPECT_EQ(p.d[2 * nj + 1], 40);
  EXPECT_EQ(p.d[2 * nj + 3], -140);
  EXPECT_EQ(p.d_relaxed[2 * nj + 1], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.d_relaxed[2 * nj + 3], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.d_relaxed.head(2 * nj), p.d.head(2 * nj));  // torque limits kept
  EXPECT_EQ(p.d_relaxed[2 * nj], 0);                       // the left foot asked nothing
}

TEST(TaskSet, AnInfeasibleLandingIsSolvedOnItsRelaxedRows) {
  // The real task set and the real solver: a right foot held on the ground with a ceiling of 5 N
  // while the left swings. Nothing else can carry the robot's weight, so the QP as asked has no
  // solution; QpSolver solves it again without the landing's wishes (counted as relaxed, not as a
  // failure), and the forces it finds are those of the relaxed rows.
  TaskSetRig rig;
  SolverRig qp(rig.problem());
  rig.support.valid = true;
  rig.support.in_support = {false, true};
  rig.support.phase = SupportPhase::RightSupport;
  rig.support.damping = {0, 60};
  rig.support.min_force = {0, 40};
  rig.support.max_force = {std::numeric_limits<double>::infinity(), 5};
  rig.tick(0);
  const QpSolution& s = qp.tick(0);
  EXPECT_EQ(s.status, QpStatus::Optimal);
  const QpProblem& p = rig.problem();
  const int nj = rig.state.nj;
  const double fz = -(p.C.row(2 * nj + 3).dot(s.x));  // the right foot's normal force
  EXPECT_GT(fz, 300);  // the weight, far above the 5 N asked
  EXPECT_LT((p.A * s.x - p.b_relaxed).norm(), 1e-6 * (1 + p.b_relaxed.norm()));
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"failures\": 0, \"solve_us_median\""));
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"relaxed\": 1, \"relaxed_fully\": 1"));

  // Not relaxable (the same ceiling, but nothing marked soft: QpProblem::relaxable false): a failure.
  QpProblem hard = p;
  hard.relaxable = false;
  EXPECT_NE(SolverRig(hard).tick(0).status, QpStatus::Optimal);
}

TEST(TaskSet, AJointThatCannotStopBeforeItsLimitIsSolvedWithoutItsBound) {
  // The real task set and the real solver: the left elbow racing at 150 rad/s towards its stop
  // (0, straight), 0.05 rad away. Stopping it there within tasks.limit_horizon asks for more
  // deceleration than its 60 N·m give: as asked the QP has no solution. The joint-limit bounds are
  // QpProblem's relaxable bounds (dropped: ±inf; β ≥ 0 kept), the last resort of qp.relax: the
  // joint then meets its mechanical stop, the rest of the QP (torque limits, contacts) holds.
  TaskSetRig rig;
  const int elbow = rig.joint("left_elbow");
  ASSERT_GE(elbow, 0);
  const int r = rig.robot.joints[elbow].vadr;
  rig.state.q[elbow] = -0.05;
  rig.state.qd[elbow] = 150;
  rig.tick(0);
  const QpProblem& p = rig.problem();
  ASSERT_TRUE(p.bounds_relaxable);
  EXPECT_FALSE(p.relaxable);  // no landing: nothing else is soft
  EXPECT_LT(p.ub[r], -1000);  // brake hard
  EXPECT_EQ(p.ub_relaxed[r], std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.lb_relaxed[r], -std::numeric_limits<double>::infinity());
  const int nb = p.n() - (6 + rig.state.nj);  // the contact forces β after ξ̈
  EXPECT_EQ(p.lb_relaxed.tail(nb), p.lb.tail(nb));  // β ≥ 0 kept
  EXPECT_EQ(p.ub_relaxed.tail(nb), p.ub.tail(nb));

  SolverRig qp(p);
  const QpSolution& s = qp.tick(0);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_GT(s.x[r], p.ub[r]);  // the bound as asked could not be met
  const Eigen::VectorXd tau = p.T * s.x + p.t;
  EXPECT_LE(tau.cwiseAbs().maxCoeff() - p.y_limit.maxCoeff(), 1e-6);  // the torque limits held
  EXPECT_GE(s.x.tail(nb).minCoeff(), -1e-9);                           // β ≥ 0 held
  // Relaxing allocates nothing (the 1 kHz loop): the same tick again, allocations counted.
  g_allocs = 0;
  g_count_allocs = true;
  qp.tick(1);
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"failures\": 0, \"solve_us_median\""));
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"relaxed\": 2, \"relaxed_fully\": 0, \"relaxed_bounds\": 2"));

  // The bounds not marked soft: a failure (TaskTorque's fallback).
  QpProblem hard = p;
  hard.bounds_relaxable = false;
  EXPECT_NE(SolverRig(hard).tick(0).status, QpStatus::Optimal);
}

TEST(QpSolver, ARelaxedProblemKeepsAsMuchOfWhatWasAskedAsIsFeasible) {
  // min ½ x² s.t. x = 2 (relaxed: x = 0), x ≤ 1.5 (relaxed: dropped). As asked, infeasible; the
  // solver moves the equality halfway to its relaxed value (x = 1) before it drops anything.
  QpProblem p;
  p.resize(1, 1, 1, 0);
  p.H(0, 0) = 1;
  p.A(0, 0) = 1;
  p.b[0] = 2;
  p.C(0, 0) = -1;
  p.d[0] = -1.5;
  p.relaxable = true;
  p.b_relaxed[0] = 0;
  p.d_relaxed[0] = -std::numeric_limits<double>::infinity();
  SolverRig qp(p);
  const QpSolution& s = qp.tick(0);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_NEAR(s.x[0], 1.0, 1e-12);
  // A bound the halved rows cannot meet either (x ≤ −1): the relaxation goes all the way.
  p.d[0] = 1;
  qp.tick(1);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_NEAR(s.x[0], 0.0, 1e-12);
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"failures\": 0,"));
  EXPECT_THAT(qp.summary(), ::testing::HasSubstr("\"relaxed\": 2, \"relaxed_fully\": 1"));
  // qp.relax=false: the same problem is a failure.
  EXPECT_EQ(SolverRig(p, "relax=false").tick(0).status, QpStatus::Infeasible);
}
