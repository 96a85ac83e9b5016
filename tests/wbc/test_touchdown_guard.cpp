// The touchdown guard alone (the real plugin, its ports wired by hand): a planned touchdown
// without contact keeps the foot descending; contact, the extension limit or the other foot's
// lift-off hand the plan's support back; on-time contacts pass unchanged.
#include <gtest/gtest.h>

#include <cmath>

#include "support/component_harness.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/references.hpp"

using namespace wbc;
using namespace wbc::test;

namespace {

struct Guard : ComponentHarness {
  ContactWrenches contact;
  Support support;
  SwingFootReference swing;
  Guard() : ComponentHarness("TouchdownGuard", WBC_TEST_PLUGIN_DIR) {
    wire("contact", &contact);
    contact.valid = true;
    wire("support_in", &support);
    wire("swing_in", &swing);
    component->configure();
    component->start();
    support.valid = true;
    // Right foot swinging towards z = 0.
    support.in_support = {true, false};
    support.phase = SupportPhase::LeftSupport;
    swing.foot = 1;
    swing.phase = 0.99;
    swing.pos = {0.7, -0.09, 0.001};
    swing.vel = {0.1, 0, -0.1};
    tick();
  }
  const Support& out_support() const { return output<Support>("support"); }
  const SwingFootReference& out_swing() const { return output<SwingFootReference>("swing_ref"); }
  // The plan puts the right foot down: double support, no swing foot.
  void touchdown() {
    support.in_support = {true, true};
    support.phase = SupportPhase::Double;
    swing.foot = -1;
  }
};

}  // namespace

TEST(TouchdownGuard, OnTimeContactPassesThePlan) {
  Guard g;
  g.contact.foot[1].contact = true;  // the foot is on the ground at the planned time
  g.touchdown();
  for (int i = 0; i < 20; ++i) {
    g.tick();
    EXPECT_TRUE(g.out_support().in_support[1]);
    EXPECT_EQ(g.out_swing().foot, -1);
  }
}

TEST(TouchdownGuard, LateContactKeepsTheFootDescendingUntilItTouches) {
  Guard g;
  g.contact.foot[1].contact = false;  // below the 10 N threshold: not down yet
  g.touchdown();
  for (int i = 0; i < 50; ++i) {
    g.tick();
    ASSERT_FALSE(g.out_support().in_support[1]) << i;
    EXPECT_EQ(g.out_support().phase, SupportPhase::LeftSupport);
    const SwingFootReference& r = g.out_swing();
    ASSERT_EQ(r.foot, 1);
    // Descends at 0.3 m/s from where the plan ended, x and y held.
    EXPECT_NEAR(r.pos[2], 0.001 - 0.3 * i * 1e-3, 1e-12) << i;
    EXPECT_EQ(r.pos[0], 0.7);
    EXPECT_EQ(r.vel[2], -0.3);
    EXPECT_EQ(r.vel[0], 0.0);
  }
  g.contact.foot[1].contact = true;  // contact
  g.tick();
  EXPECT_TRUE(g.out_support().in_support[1]);
  EXPECT_EQ(g.out_swing().foot, -1);
}

TEST(TouchdownGuard, GivesUpAtTheExtensionLimit) {
  Guard g;
  g.touchdown();
  int extended = 0;
  for (int i = 0; i < 400; ++i) {
    g.tick();
    if (!g.out_support().in_support[1]) ++extended;
  }
  // 5 cm at 0.3 m/s: 167 ms, then the plan's support, contact or not.
  EXPECT_NEAR(extended, 167, 1);
  EXPECT_TRUE(g.out_support().in_support[1]);
}

TEST(TouchdownGuard, EndsWhenTheOtherFootLifts) {
  Guard g;
  g.touchdown();
  for (int i = 0; i < 20; ++i) g.tick();
  ASSERT_FALSE(g.out_support().in_support[1]);
  // The plan's next step lifts the left foot: never leave no foot in support.
  g.support.in_support = {false, true};
  g.support.phase = SupportPhase::RightSupport;
  g.tick();
  EXPECT_TRUE(g.out_support().in_support[1]);
  EXPECT_FALSE(g.out_support().in_support[0]);
}
