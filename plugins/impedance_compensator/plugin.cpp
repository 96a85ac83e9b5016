#include "impedance_compensator.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("impedance_compensator",
           WBC_COMPONENT("ImpedanceCompensator", wbc::plugins::ImpedanceCompensator,
                         "Soft-landing impedance on the swing foot (eq. 1-3)"))
