// The impedance compensator alone (eq. 1-3): the filter's step response against the closed-form
// solution, the plan passing unchanged below the contact thresholds and before half the swing,
// the modification while in contact, its reset in support.
#include <Eigen/Geometry>
#include <cmath>

#include "impedance_filter.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/references.hpp"
#include "support/component_harness.hpp"
#include "wbc/parameter.hpp"
#include "wbc/summary.hpp"
#include "support/test_util.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

// M δ̈ + B δ̇ + K δ = λ0 from rest, closed form (underdamped).
double step_response(double M, double B, double K, double lambda0, double t) {
  const double wn = std::sqrt(K / M), zeta = B / (2 * std::sqrt(K * M));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return lambda0 / K * (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
}

TEST(ImpedanceFilter, StepResponseMatchesTheClosedForm) {
  const double M = 5, B = 100, K = 2000, dt = 1e-3, lambda0 = 150;  // ζ = 0.5
  ImpedanceFilter f;
  f.configure(M, B, K, dt);
  double worst = 0;
  for (int k = 1; k <= 1000; ++k) {
    f.step(lambda0);
    worst = std::max(worst, std::fabs(f.offset() - step_response(M, B, K, lambda0, k * dt)));
  }
  EXPECT_LT(worst, 1e-12);                        // exact discretisation: no integration error
  EXPECT_NEAR(f.offset(), lambda0 / K, 1e-3);     // settles at λ/K
  // The acceleration of eq. 2 at rest is λ/M.
  f.reset();
  EXPECT_NEAR(f.acceleration(lambda0), lambda0 / M, 1e-12);
  EXPECT_THROW(f.configure(0, B, K, dt), std::invalid_argument);
}

struct Compensator : ComponentHarness {
  ContactWrenches contact;
  Support support;
  SwingFootReference plan;
  explicit Compensator(bool hold = true) : ComponentHarness("ImpedanceCompensator", WBC_TEST_PLUGIN_DIR) {
    EXPECT_EQ(assign_param(*io.find_param("hold"), "hold", hold ? "true" : "false"), "");
    wire("contact", &contact);
    wire("support", &support);
    wire("plan", &plan);
    contact.valid = true;
    support.valid = true;
    support.in_support = {true, false};  // right foot swinging
    plan.foot = 1;
    plan.pos = {0.7, -0.09, 0.02};
    plan.vel = {0.5, 0, -0.1};
    plan.acc = {0, 0, 1};
    component->configure();
  }
  const SwingFootReference& out() const { return output<SwingFootReference>("swing_ref"); }
  std::string summary() const {
    Summary sum;
    component->summarize(sum);
    return sum.to_json();
  }
  const Support& task_support() const { return output<Support>("task_support"); }
  // The right sole turned by roll, pitch (rad) from flat, turning at rate (rad/s) about x, y.
  void sole(double roll, double pitch, double roll_rate, double pitch_rate) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
    contact.foot[1].sole_quat = {q.w(), q.x(), q.y(), q.z()};
    contact.foot[1].sole_ang_vel = {roll_rate, pitch_rate, 0};
  }
  void touch(double fz) {
    contact.foot[1].force = {0, 0, fz};
    contact.foot[1].contact = true;
  }
  // fz pushing at (x, y) on the sole (its centre of pressure).
  void edge_push(double fz, double x, double y) {
    touch(fz);
    contact.foot[1].torque = {fz * y, -fz * x, 0};
    contact.foot[1].cop = {x, y};
    contact.foot[1].cop_valid = true;
    // The right sole's footprint about its centre: x ±0.10, y ±0.05 (configs/robots/humanoid28.xml).
    contact.foot[1].cop_gap_lo = {x + 0.10, y + 0.05};
    contact.foot[1].cop_gap_hi = {0.10 - x, 0.05 - y};
  }
  // Flat on the ground at 200 N late in the swing (tick 0): held.
  void land_flat() {
    plan.phase = 0.7;
    touch(200);
    sole(0, 0, 0, 0);
    tick(0);
  }
  // Held (in support for the task set), then let go rolling past hold_tilt about x; returns the
  // next tick.
  int hold_then_roll_off() {
    // Let go, not held on its edge (impedance.edge_rate 0): the path these tests follow.
    EXPECT_EQ(set("edge_rate", "0"), "");
    component->configure();
    plan.phase = 0.7;
    touch(200);
    sole(0, 0, 0, 0);
    tick(0);
    int k = 1;
    for (double a = 0.004; task_support().in_support[1]; a += 0.004, ++k) {
      sole(a, 0, 2.0, 0);
      edge_push(200, 0, 0.05);
      tick(k);
    }
    return k + 1;
  }
};

bool same(const SwingFootReference& a, const SwingFootReference& b) {
  return a.foot == b.foot && a.pos == b.pos && a.vel == b.vel && a.acc == b.acc && a.quat == b.quat &&
         a.ang_vel == b.ang_vel && a.ang_acc == b.ang_acc;
}

TEST(ImpedanceCompensator, WithoutContactThePlanPassesUnchanged) {
  Compensator c;
  c.plan.phase = 0.8;
  c.contact.foot[1].force = {0, 0, 9.0};  // below the estimator's thresholds: no contact flag
  c.contact.foot[1].torque = {2.5, -2.5, 0};
  for (int k = 0; k < 50; ++k) {
    c.tick(k);
    EXPECT_TRUE(same(c.out(), c.plan)) << k;
  }
}

TEST(ImpedanceCompensator, ContactBeforeHalfTheSwingIsIgnored) {
  Compensator c;
  c.plan.phase = 0.3;
  c.contact.foot[1].force = {0, 0, 200};
  c.contact.foot[1].contact = true;
  c.tick(0);
  EXPECT_TRUE(same(c.out(), c.plan));
}

TEST(ImpedanceCompensator, ContactRaisesTheReferenceByTheImpedanceAndResetsInSupport) {
  Compensator c(false);  // the paper's compensator: the foot stays a swing foot
  c.plan.phase = 0.7;
  // A push up under the sole centre.
  c.contact.foot[1].force = {0, 0, 200};
  c.contact.foot[1].contact = true;
  ImpedanceFilter ref;
  ref.configure(5, 300, 2000, 1e-3);  // the defaults m_z, b_z, k_z
  for (int k = 0; k < 100; ++k) {
    c.tick(k);
    // Output at tick k: the offset before this tick's step.
    EXPECT_NEAR(c.out().pos[2], c.plan.pos[2] + ref.offset(), 1e-12) << k;
    EXPECT_NEAR(c.out().vel[2], c.plan.vel[2] + ref.rate(), 1e-12) << k;
    EXPECT_NEAR(c.out().acc[2], c.plan.acc[2] + ref.acceleration(200), 1e-9) << k;
    ref.step(200);
    EXPECT_EQ(c.out().pos[0], c.plan.pos[0]);  // x and y are not modified
  }
  EXPECT_GT(c.out().pos[2], c.plan.pos[2] + 0.01);  // the foot yields upward
  // A pure z force at the sole centre gives no roll or pitch.
  EXPECT_NEAR(c.out().quat[0], 1.0, 1e-12);
  // In support the modification resets to the plan...
  c.support.in_support = {true, true};
  c.tick(100);
  EXPECT_TRUE(same(c.out(), c.plan));
  // ...and the next swing starts from the plan again.
  c.support.in_support = {true, false};
  c.contact.foot[1] = FootContactEstimate{};
  c.tick(101);
  EXPECT_TRUE(same(c.out(), c.plan));
}

TEST(ImpedanceCompensator, TorqueAboutTheSoleTiltsTheFoot) {
  Compensator c(false);
  c.plan.phase = 0.9;
  c.contact.foot[1].torque = {0, -20, 0};  // a push under the toe pitches the foot toe-up
  c.contact.foot[1].contact = true;
  for (int k = 0; k < 50; ++k) c.tick(k);
  const SwingFootReference& o = c.out();
  const double pitch = 2 * std::atan2(o.quat[2], o.quat[0]);
  EXPECT_LT(pitch, -0.05);
  EXPECT_LT(o.ang_vel[1], 0);
}

// The held landing (impedance.hold, the default).
TEST(ImpedanceCompensator, ALetGoFootThatComesToRestOnTheSurfaceIsHeldAgain) {
  Compensator c;
  int k = c.hold_then_roll_off();
  ASSERT_FALSE(c.task_support().in_support[1]);
  // It rolls on onto the surface (5°) and stops there, the ground now pushing inside the sole.
  for (double a = 0.03; a < 0.087; a += 0.004) {
    c.sole(a, 0, 2.0, 0);
    c.tick(k++);
    EXPECT_FALSE(c.task_support().in_support[1]) << a;  // still turning away
  }
  c.sole(0.087, 0, 0.0, 0);
  c.edge_push(200, 0.0, 0.01);
  c.tick(k++);
  c.tick(k++);
  EXPECT_FALSE(c.task_support().in_support[1]);  // at rest for 2 ticks: not yet
  c.tick(k++);
  EXPECT_TRUE(c.task_support().in_support[1]);   // 3: held again
  EXPECT_EQ(c.task_support().min_force[1], 40.0);
  EXPECT_NE(c.summary().find("\"impedance_holds_retaken\": 1"), std::string::npos) << c.summary();
  // Checked from now on against the orientation it came to rest in: 0.5° more is no edge...
  c.sole(0.087 + 0.0087, 0, 1.0, 0);
  c.tick(k++);
  EXPECT_TRUE(c.task_support().in_support[1]);
  // ...1.5° more, turning on, is.
  c.sole(0.087 + 0.026, 0, 1.0, 0);
  c.tick(k++);
  EXPECT_FALSE(c.task_support().in_support[1]);
}

TEST(ImpedanceCompensator, ALetGoFootAtRestOnAnEdgeIsNotHeldAgain) {
  // impedance.rehold_margin (1 cm): at rest, but pushed at the sole's border (or 5 mm inside it)
  // it still stands on an edge.
  for (double inside : {0.0, 0.005}) {
    Compensator c;
    int k = c.hold_then_roll_off();
    c.sole(0.05, 0, 0, 0);
    c.edge_push(200, 0, 0.05 - inside);
    for (int i = 0; i < 30; ++i) {
      c.tick(k++);
      EXPECT_FALSE(c.task_support().in_support[1]) << inside << " " << i;
    }
  }
  {
    Compensator c;  // rehold_rate 0: never held again
    EXPECT_EQ(assign_param(*c.io.find_param("rehold_rate"), "rehold_rate", "0"), "");
    c.component->configure();
    int k = c.hold_then_roll_off();
    c.sole(0.05, 0, 0, 0);
    c.edge_push(200, 0, 0.0);
    for (int i = 0; i < 30; ++i) c.tick(k++);
    EXPECT_FALSE(c.task_support().in_support[1]);
  }
}

TEST(ImpedanceCompensator, AHeldFootThatLosesItsGroundIsLetGoAndHeldAgainWhenItTouches) {
  Compensator c;
  c.plan.phase = 0.7;
  c.touch(200);
  c.tick(0);
  ASSERT_TRUE(c.task_support().in_support[1]);
  c.contact.foot[1] = FootContactEstimate{};  // slid off the edge it was held on
  c.tick(1);
  EXPECT_FALSE(c.task_support().in_support[1]);
  EXPECT_EQ(c.task_support().min_force[1], 0.0);
  EXPECT_NE(c.summary().find("\"impedance_holds_released\": 1"), std::string::npos) << c.summary();
  for (int k = 2; k < 20; ++k) {
    c.tick(k);
    EXPECT_FALSE(c.task_support().in_support[1]) << k;  // no ground: not held
  }
  // It touches again, at its edge: held again on the third tick (it was let go without ground,
  // not for an edge).
  c.edge_push(150, 0.10, 0);
  for (int k = 20; k < 22; ++k) {
    c.tick(k);
    EXPECT_FALSE(c.task_support().in_support[1]) << k;
  }
  c.tick(22);
  EXPECT_TRUE(c.task_support().in_support[1]);
}

TEST(ImpedanceCompensator, TheFootTurnsAboutItsCentreOfPressure) {
  // The ground pushes the right sole's outer edge (y = −5 cm) while it is let go (the paper's
  // compensator: hold false): the roll impedance turns the foot about that edge, which stays where
  // the plan has it but for the z impedance's offset; the opposite edge comes down. About the sole
  // centre (impedance.pivot false) the edge in contact rises.
  for (bool pivot : {true, false}) {
    Compensator c(false);
    EXPECT_EQ(assign_param(*c.io.find_param("pivot"), "pivot", pivot ? "true" : "false"), "");
    c.component->configure();
    c.plan.phase = 0.9;
    c.plan.vel = {0, 0, 0};
    c.plan.acc = {0, 0, 0};
    ImpedanceFilter z;
    z.configure(5, 300, 2000, 1e-3);
    const Eigen::Vector3d edge(0, -0.05, 0), other(0, 0.05, 0);
    for (int k = 0; k < 60; ++k) {
      c.edge_push(100, 0, -0.05);
      c.tick(k);
      const SwingFootReference& o = c.out();
      const Eigen::Quaterniond q(o.quat[0], o.quat[1], o.quat[2], o.quat[3]);
      const Eigen::Vector3d p(o.pos[0], o.pos[1], o.pos[2]), p0(c.plan.pos[0], c.plan.pos[1], c.plan.pos[2]);
      const Eigen::Vector3d lifted = p + q * edge - (p0 + edge) - Eigen::Vector3d(0, 0, z.offset());
      if (pivot) EXPECT_LT(lifted.norm(), 1e-12) << k;
      if (k == 59) {
        const double roll = 2 * std::atan2(o.quat[1], o.quat[0]);
        EXPECT_LT(roll, -0.02) << pivot;  // the +y side comes down, the −y edge lifted by the torque
        const double other_z = (p + q * other).z() - (p0 + other).z() - z.offset();
        if (pivot) {
          EXPECT_NEAR(other_z, 0.1 * std::sin(roll), 1e-9);  // the far edge comes down by the turn
        } else {
          EXPECT_GT(lifted.z(), 0.001);  // turned about the centre: the edge in contact rises
          EXPECT_NEAR(other_z, 0.05 * std::sin(roll), 1e-9);
        }
      }
      z.step(100);
    }
  }
}

TEST(ImpedanceCompensator, AFootInContactIsHeldInSupportPressedAndDamped) {
  Compensator c;
  c.plan.phase = 0.7;
  c.tick(0);
  EXPECT_FALSE(c.task_support().in_support[1]);  // no contact yet: the plan's support
  EXPECT_EQ(c.task_support().min_force[1], 0);
  c.touch(200);
  c.tick(1);
  const Support& s = c.task_support();
  EXPECT_TRUE(s.in_support[0] && s.in_support[1]);
  EXPECT_EQ(s.phase, SupportPhase::Double);
  EXPECT_EQ(s.min_force[1], 40.0);  // impedance.hold_force
  EXPECT_EQ(s.damping[1], 60.0);    // impedance.hold_damping
  EXPECT_EQ(s.min_force[0], 0.0);
}

TEST(ImpedanceCompensator, AHeldFootSettlingOntoTheGroundStaysHeld) {
  // Heel first (toe up 3°) and rolling flat: turning toward the orientation it was to land with.
  Compensator c;
  c.plan.phase = 0.7;
  c.touch(200);
  for (int k = 0; k < 30; ++k) {
    const double pitch = -0.05 + 0.0015 * k;
    c.sole(0, pitch, 0, 1.5);
    c.tick(k);
    EXPECT_TRUE(c.task_support().in_support[1]) << k;
  }
}

TEST(ImpedanceCompensator, AHeldFootTurningAwayOnAnEdgeIsLetGo) {
  // Rolling away from flat past hold_tilt (1°): an edge of a tilted surface.
  for (int axis = 0; axis < 2; ++axis) {
    Compensator c;
    c.land_flat();
    ASSERT_TRUE(c.task_support().in_support[1]);
    int k = 1;
    for (double angle = 0.002; angle < 0.04 && c.task_support().in_support[1]; angle += 0.002, ++k) {
      if (axis == 0) c.sole(angle, 0, 2.0, 0);
      else c.sole(0, -angle, 0, -2.0);
      c.tick(k);
      if (angle < 0.0174) EXPECT_TRUE(c.task_support().in_support[1]) << axis << " " << angle;
    }
    EXPECT_FALSE(c.task_support().in_support[1]) << axis;  // let go past 1°
    EXPECT_EQ(c.task_support().min_force[1], 0) << axis;
    // It stays let go while it is on the edge (the ground pushing it at its border), with the
    // impedance-modified reference.
    c.sole(0, 0, 0, 0);
    c.edge_push(200, axis == 0 ? 0.0 : 0.10, axis == 0 ? 0.05 : 0.0);
    for (int i = 0; i < 20; ++i) {
      c.tick(k + i);
      EXPECT_FALSE(c.task_support().in_support[1]) << axis << " " << i;
    }
    EXPECT_GT(c.out().pos[2], c.plan.pos[2]) << axis;
  }
}

TEST(ImpedanceCompensator, AHeldFootTurningAwayOnItsEdgeIsHeldOnThatEdgeAndRollsOntoTheSurface) {
  // Rolling away from flat past hold_tilt with the ground pushing its left edge (the centre of
  // pressure on the sole's border): held on that edge (impedance.edge_rate, 60°/s), its reference
  // rolling about the sole's x axis from where it came onto it; once the ground pushes it 1 cm
  // inside the border (rehold_margin) for 3 ticks it lies on the surface: held, the edge let go.
  Compensator c;
  c.land_flat();
  ASSERT_TRUE(c.task_support().in_support[1]);
  int k = 1;
  double angle = 0;
  while (c.task_support().edge[1] == std::array<int, 2>{0, 0} && angle < 0.04) {
    angle += 0.004;
    c.sole(angle, 0, 2.0, 0);
    c.edge_push(200, 0, 0.05);
    c.tick(k++);
    ASSERT_TRUE(c.task_support().in_support[1]) << angle;  // never let go
  }
  EXPECT_GT(angle, 0.0174);  // not before hold_tilt (1°)
  EXPECT_EQ(c.task_support().edge[1], (std::array<int, 2>{0, 1}));
  EXPECT_EQ(c.task_support().edge[0], (std::array<int, 2>{0, 0}));
  EXPECT_EQ(c.task_support().min_force[1], 40.0);
  EXPECT_NE(c.summary().find("\"impedance_edge_holds\": 1"), std::string::npos) << c.summary();
  EXPECT_NE(c.summary().find("\"impedance_holds_released\": 0"), std::string::npos) << c.summary();
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
  const double rate = 60 * M_PI / 180;
  for (int i = 1; i <= 20; ++i) {
    c.sole(angle + 0.002 * i, 0, 2.0, 0);
    c.tick(k++);
    ASSERT_EQ(c.task_support().edge[1], (std::array<int, 2>{0, 1})) << i;
    // The reference: from where it came onto the edge, turned about the sole's x by rate × time.
    const auto& o = c.out();
    const Eigen::Quaterniond qr(o.quat[0], o.quat[1], o.quat[2], o.quat[3]);
    const Eigen::AngleAxisd turned(q0.inverse() * qr);
    EXPECT_NEAR(turned.angle(), rate * 1e-3 * i, 1e-9) << i;
    EXPECT_NEAR(std::fabs(turned.axis().x()), 1.0, 1e-9) << i;
    EXPECT_NEAR(o.ang_vel[0], rate, 1e-9) << i;
  }
  // Flat on the surface: pushed inside its border.
  c.edge_push(200, 0, 0.03);
  c.sole(angle + 0.04, 0, 0.1, 0);
  c.tick(k++);
  c.tick(k++);
  EXPECT_EQ(c.task_support().edge[1], (std::array<int, 2>{0, 1}));  // 2 ticks: not yet
  c.tick(k++);
  EXPECT_EQ(c.task_support().edge[1], (std::array<int, 2>{0, 0}));
  EXPECT_TRUE(c.task_support().in_support[1]);
  // A corner: both borders.
  Compensator d;
  d.land_flat();
  for (int i = 1; i < 12; ++i) {
    d.sole(0.004 * i, -0.004 * i, 2.0, -2.0);
    d.edge_push(200, 0.10, 0.05);
    d.tick(i);
  }
  EXPECT_EQ(d.task_support().edge[1], (std::array<int, 2>{1, 1}));
}

TEST(ImpedanceCompensator, AHeelStrikeRollingBackToFlatIsHeldWithoutAnEdge) {
  // Landing on its heel, toe up (the planner's heel_pitch), the foot rolls back toward the
  // orientation it was to land with: held as it is, on the whole sole.
  Compensator c;
  c.plan.phase = 0.7;
  const double p0 = -0.07;
  c.sole(0, p0, 0, 0);
  c.edge_push(300, -0.10, 0);
  c.tick(0);
  for (int i = 1; i < 30; ++i) {
    c.sole(0, p0 + 0.002 * i, 0, 2.0);
    c.edge_push(300, -0.10, 0);
    c.tick(i);
    EXPECT_TRUE(c.task_support().in_support[1]) << i;
    EXPECT_EQ(c.task_support().edge[1], (std::array<int, 2>{0, 0})) << i;
  }
}

TEST(ImpedanceCompensator, TheFootThatLandedStaysPressedThroughTheDoubleSupport) {
  Compensator c;
  c.plan.phase = 0.9;
  c.tick(0);
  // The plan puts the right foot down: double support, no swing foot.
  c.support.in_support = {true, true};
  c.plan.foot = -1;
  c.tick(1);
  EXPECT_EQ(c.task_support().min_force[1], 40.0);
  EXPECT_EQ(c.task_support().min_force[0], 0.0);
  // The left foot lifts: the right one is the stance foot, no floor any more.
  c.support.in_support = {false, true};
  c.plan.foot = 0;
  c.plan.phase = 0.1;
  c.tick(2);
  EXPECT_EQ(c.task_support().min_force[1], 0.0);
  EXPECT_EQ(c.task_support().min_force[0], 0.0);
}

TEST(ImpedanceCompensator, ALandedFootTakesTheWeightOverARamp) {
  // impedance.hold_force_rate (10,000 N/s): from its first contact a landed foot's normal force is
  // bounded by hold_force + rate × time, held in swing and through the double support after it.
  const double inf = std::numeric_limits<double>::infinity();
  {
    Compensator c;  // early contact, in swing
    c.plan.phase = 0.9;
    c.tick(0);
    EXPECT_EQ(c.task_support().max_force[1], inf);  // no contact yet: no bound
    c.touch(100);
    c.tick(1);
    EXPECT_DOUBLE_EQ(c.task_support().max_force[1], 40.0);
    c.tick(11);
    EXPECT_DOUBLE_EQ(c.task_support().max_force[1], 40.0 + 10000 * 0.010);
    c.support.in_support = {true, true};  // the plan puts it down: the ramp goes on
    c.plan.foot = -1;
    c.tick(21);
    EXPECT_DOUBLE_EQ(c.task_support().max_force[1], 40.0 + 10000 * 0.020);
    EXPECT_EQ(c.task_support().max_force[0], inf);  // the stance foot is never bounded
    c.support.in_support = {false, true};  // the next swing: the bound is gone
    c.plan.foot = 0;
    c.plan.phase = 0.1;
    c.contact.foot[0].contact = false;
    c.tick(22);
    EXPECT_EQ(c.task_support().max_force[1], inf);
    EXPECT_EQ(c.task_support().max_force[0], inf);
  }
  {
    Compensator c;  // late contact: the plan puts the foot down first, the ground comes after
    c.plan.phase = 0.9;
    c.tick(0);
    c.support.in_support = {true, true};
    c.plan.foot = -1;
    c.tick(1);
    EXPECT_EQ(c.task_support().max_force[1], inf);
    c.touch(30);
    c.tick(6);
    EXPECT_DOUBLE_EQ(c.task_support().max_force[1], 40.0);
    c.tick(16);
    EXPECT_DOUBLE_EQ(c.task_support().max_force[1], 40.0 + 10000 * 0.010);
  }
  {
    Compensator c;  // rate 0: no bound
    EXPECT_EQ(assign_param(*c.io.find_param("hold_force_rate"), "hold_force_rate", "0"), "");
    c.plan.phase = 0.9;
    c.touch(100);
    c.tick(0);
    EXPECT_EQ(c.task_support().max_force[1], inf);
  }
}

TEST(ImpedanceCompensator, WithoutHoldTheSupportIsThePlans) {
  Compensator c(false);
  c.plan.phase = 0.7;
  c.touch(200);
  for (int k = 0; k < 20; ++k) {
    c.tick(k);
    EXPECT_FALSE(c.task_support().in_support[1]) << k;
    EXPECT_EQ(c.task_support().min_force[1], 0.0) << k;
  }
}

}  // namespace
