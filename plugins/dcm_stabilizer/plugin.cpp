#include "dcm_stabilizer.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("dcm_stabilizer", WBC_COMPONENT("DcmStabilizer", wbc::plugins::DcmStabilizer,
                                           "DCM stabiliser with step adjustment"))
