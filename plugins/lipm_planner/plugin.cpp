#include "lipm_planner.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("lipm_planner", WBC_COMPONENT("LipmPlanner", wbc::plugins::LipmPlanner,
                                         "LIPM preview-control walking pattern generator"))
