#include "landing_monitor.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("landing_metrics",
           WBC_COMPONENT("LandingMonitor", wbc::plugins::LandingMonitor,
                         "Landing metrics of every touchdown: peak ground force, contact losses, slip"))
