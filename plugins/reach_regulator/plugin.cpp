#include "reach_regulator.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("reach_regulator",
           WBC_COMPONENT("ReachRegulator", wbc::plugins::ReachRegulator,
                         "Lowers the CoM reference while a support knee nears straight"))
