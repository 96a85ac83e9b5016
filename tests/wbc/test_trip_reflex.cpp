// The compensator's trip reflex alone (plugins/impedance_compensator/trip_reflex.hpp) on a planned
// swing: nothing without a trip; a contact while the foot leaves the ground, or after detect_after,
// is no trip; a trip holds x, y (a little back, and while the foot still touches), lifts the foot
// by `lift`, catches up with the plan continuously and lands where and when the plan does.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swing_trajectory.hpp"
#include "trip_reflex.hpp"

using namespace wbc;

namespace {

constexpr double kDt = 0.001, kSwing = 0.56, kDetectAfter = 0.5;

// The planner's swing from (0, 0.09, 0) to (0.7, 0.09, 0): apex 0.12 m, touchdown at −0.1 m/s.
struct Swing {
  SwingTrajectory traj;
  Swing() { traj.plan({0, 0.09, 0}, {0.7, 0.09, 0}, kSwing, 0.12, -0.1); }
  SwingFootReference at(int tick) const {
    SwingFootReference r;
    r.foot = 0;
    const double t = tick * kDt;
    r.phase = t / kSwing;
    Eigen::Vector3d p, v, a;
    traj.eval(t, p, v, a);
    for (int i = 0; i < 3; ++i) r.pos[i] = p[i], r.vel[i] = v[i], r.acc[i] = a[i];
    return r;
  }
};

int ticks() { return static_cast<int>(std::lround(kSwing / kDt)); }

// Runs one swing with `contact(tick)`; returns the outputs.
template <class F>
std::vector<SwingFootReference> run(TripReflex& reflex, F contact) {
  Swing s;
  reflex.reset();
  std::vector<SwingFootReference> out;
  for (int k = 0; k <= ticks(); ++k) {
    const SwingFootReference plan = s.at(k);
    SwingFootReference o = plan;
    reflex.update(k * kDt, kDt, plan, contact(k, plan), kDetectAfter, o);
    out.push_back(o);
  }
  return out;
}

bool same(const SwingFootReference& a, const SwingFootReference& b) {
  return a.pos == b.pos && a.vel == b.vel && a.acc == b.acc && a.quat == b.quat;
}

}  // namespace

TEST(TripReflex, WithoutATripThePlanPassesUnchanged) {
  TripReflex reflex;
  reflex.configure({});
  Swing s;
  // In contact at lift-off (the first 10 ms), then in the air all the way down.
  const auto out = run(reflex, [](int k, const SwingFootReference&) { return k < 10; });
  for (int k = 0; k <= ticks(); ++k) ASSERT_TRUE(same(out[k], s.at(k))) << k;
  EXPECT_FALSE(reflex.tripped());
}

TEST(TripReflex, ContactsWhileLeavingTheGroundOrLateInTheSwingAreNoTrips) {
  TripReflex reflex;
  reflex.configure({});
  // Chatter at lift-off: off the ground for 5 ms, then back on while the reference is still
  // within kArmHeight of where it lifted off.
  auto chatter = run(reflex, [](int k, const SwingFootReference& p) {
    return (k < 10 || k > 15) && p.pos[2] < TripReflex::kArmHeight;
  });
  EXPECT_FALSE(reflex.tripped());
  // A contact carried from the lift-off past kArmHeight (a foot dragging over what it leaves).
  auto dragged = run(reflex, [](int, const SwingFootReference& p) { return p.pos[2] < 2 * TripReflex::kArmHeight; });
  EXPECT_FALSE(reflex.tripped());
  // A contact from detect_after on: a landing, the compensator's.
  auto late = run(reflex, [](int, const SwingFootReference& p) { return p.phase >= kDetectAfter; });
  EXPECT_FALSE(reflex.tripped());
  Swing s;
  for (int k = 0; k <= ticks(); ++k) {
    ASSERT_TRUE(same(chatter[k], s.at(k))) << k;
    ASSERT_TRUE(same(dragged[k], s.at(k))) << k;
    ASSERT_TRUE(same(late[k], s.at(k))) << k;
  }
  // Off (trip_lift = 0): a trip contact changes nothing.
  reflex.configure({0.0, 0.08, 0.12});
  auto off = run(reflex, [](int k, const SwingFootReference&) { return k >= 140 && k < 160; });
  for (int k = 0; k <= ticks(); ++k) ASSERT_TRUE(same(off[k], s.at(k))) << k;
}

TEST(TripReflex, ATrippedFootStopsRisesCatchesUpAndLandsAsPlanned) {
  const TripReflexParams p{0.05, 0.08, 0.12};
  TripReflex reflex;
  reflex.configure(p);
  const int trip = 140;  // a quarter of the swing, the foot ~5 cm up: its toe meets something
  const auto out = run(reflex, [&](int k, const SwingFootReference&) { return k >= trip && k < trip + 30; });
  EXPECT_TRUE(reflex.tripped());
  Swing s;
  const SwingFootReference at_trip = s.at(trip);
  const int hold = static_cast<int>(std::lround(p.time / kDt)), catch_up = static_cast<int>(std::lround(p.catch_up / kDt));
  for (int k = 0; k < trip; ++k) ASSERT_TRUE(same(out[k], s.at(k))) << k;
  // Held across while it rises: x, y kBackOff behind where the plan was at the trip (it was moving
  // along +x), at rest.
  for (int k = trip; k < trip + hold; ++k) {
    EXPECT_NEAR(out[k].pos[0], at_trip.pos[0] - TripReflex::kBackOff, 1e-12) << k;
    EXPECT_NEAR(out[k].pos[1], at_trip.pos[1], 1e-12) << k;
    EXPECT_EQ(out[k].vel[0], 0.0) << k;
  }
  EXPECT_GT(out[trip + hold + 1].vel[0], 0.0);  // and then goes on (from rest: continuous)
  // Risen by `lift` once the hold is over, and still until the descent's fade.
  const SwingFootReference after = s.at(trip + hold);
  EXPECT_NEAR(out[trip + hold].pos[2] - after.pos[2], p.lift, 1e-12);
  // Caught up with the plan across after catch_up.
  for (int k = trip + hold + catch_up; k <= ticks(); ++k) {
    EXPECT_NEAR(out[k].pos[0], s.at(k).pos[0], 1e-12) << k;
    EXPECT_NEAR(out[k].vel[0], s.at(k).vel[0], 1e-12) << k;
  }
  // The lift gone by kFadeEnd: it lands where and when the plan does, at the plan's velocity.
  const int fade_end = static_cast<int>(std::ceil(TripReflex::kFadeEnd * kSwing / kDt));
  for (int k = fade_end + 1; k <= ticks(); ++k) {
    EXPECT_NEAR(out[k].pos[2], s.at(k).pos[2], 1e-12) << k;
    EXPECT_NEAR(out[k].vel[2], s.at(k).vel[2], 1e-12) << k;
  }
  // Continuous: each tick's move is the mean velocity times dt (to second order), velocity
  // changes by the mean acceleration, except at the trip itself, where the foot is stopped (and
  // set kBackOff back).
  for (int k = 1; k <= ticks(); ++k) {
    if (k == trip) continue;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(out[k].pos[i] - out[k - 1].pos[i], 0.5 * (out[k].vel[i] + out[k - 1].vel[i]) * kDt, 2e-6) << k << " " << i;
      if (k != trip + hold)  // the hold's end: the acceleration resumes from 0 (a step, not a jump in velocity)
        EXPECT_NEAR(out[k].vel[i] - out[k - 1].vel[i], 0.5 * (out[k].acc[i] + out[k - 1].acc[i]) * kDt, 2e-3) << k << " " << i;
    }
  }
  // Still touching when the rise is over: held on until the contact ends (here 40 ms later), then
  // the same catch-up from there.
  TripReflex stuck;
  stuck.configure(p);
  const int touching = hold + 40;
  const auto st = run(stuck, [&](int k, const SwingFootReference&) { return k >= trip && k < trip + touching; });
  for (int k = trip; k < trip + touching; ++k) ASSERT_NEAR(st[k].pos[0], at_trip.pos[0] - TripReflex::kBackOff, 1e-12) << k;
  EXPECT_GT(st[trip + touching + 1].vel[0], 0.0);
  for (int k = trip + touching + catch_up; k <= ticks(); ++k) ASSERT_NEAR(st[k].pos[0], s.at(k).pos[0], 1e-12) << k;
  // Once per swing: a second contact later in the first half does not trip again; a new swing
  // (reset) re-arms.
  TripReflex twice;
  twice.configure(p);
  const auto two = run(twice, [&](int k, const SwingFootReference&) { return (k >= trip && k < trip + 10) || (k >= 250 && k < 260); });
  for (int k = 0; k <= ticks(); ++k) ASSERT_TRUE(same(two[k], out[k])) << k;
}
