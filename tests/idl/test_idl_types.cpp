// The fastddsgen-generated types round-trip through CDR serialization unchanged.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "wbc/msg/RobotStatePubSubTypes.h"

TEST(IdlTypes, RobotStateRoundTrip) {
  wbc::msg::RobotState s;
  s.step(123456789012ULL);
  s.time(61.7285);
  s.base_pose().position().v({0.1, -0.2, 0.8});
  s.base_pose().orientation().w(0.9);
  s.base_pose().orientation().z(-0.1);
  s.base_twist().angular().v({0.01, 0.02, -0.03});
  std::vector<double> q(22), qd(22);
  for (int i = 0; i < 22; ++i) {
    q[i] = 0.01 * i - 0.1;
    qd[i] = -0.5 + 0.03 * i;
  }
  s.q(q);
  s.qd(qd);
  s.foot_wrench()[1].force().v({1.5, -2.5, 280.25});
  s.foot_contact({true, false});

  wbc::msg::RobotStatePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&s)());
  ASSERT_TRUE(type.serialize(&s, &payload));
  EXPECT_GT(payload.length, 22u * 2 * 8);
  wbc::msg::RobotState back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.q()[21], q[21]);
  EXPECT_EQ(back.foot_wrench()[1].force().v()[2], 280.25);
  EXPECT_TRUE(back.foot_contact()[0]);
  EXPECT_FALSE(back.foot_contact()[1]);
}
