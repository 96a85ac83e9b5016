#pragma once
// Converters between the port types (wbc/types) and the IDL messages (idl/). Writing into a
// message reuses its sequences' capacity, so after the first sample nothing allocates. Reading
// checks what the generated code does not: the joint count, and that every number is finite.

#include "wbc/msg/JointCommand.h"
#include "wbc/msg/RobotState.h"
#include "wbc/types/robot_state.hpp"

namespace wbc::dds {

enum class SampleCheck { Ok, WrongJointCount, NotFinite };
const char* to_string(SampleCheck c);

void to_message(const RobotState& s, msg::RobotState& m);
// expected_nj < 0: any count up to kMaxJoints. `out` is written only when the sample is Ok.
SampleCheck from_message(const msg::RobotState& m, int expected_nj, RobotState& out);

void to_message(const JointCommand& c, msg::JointCommand& m);
SampleCheck from_message(const msg::JointCommand& m, int expected_nj, JointCommand& out);

}  // namespace wbc::dds
