#include "stand_reference.hpp"
#include "task_set.hpp"
#include "task_torque.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("task_set",
           WBC_COMPONENT("TaskSet", wbc::plugins::TaskSet, "Whole-body QP of eq. 10 (builds the problem)"),
           WBC_COMPONENT("TaskTorque", wbc::plugins::TaskTorque, "Joint torques of eq. 9 with a safe fallback"),
           WBC_COMPONENT("StandReference", wbc::plugins::StandReference, "Standing CoM reference (with an optional sine)"))
