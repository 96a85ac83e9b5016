#include "dds_controller_link.hpp"
#include "dds_sim_link.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("dds_bridge",
           WBC_COMPONENT("DdsSimLink", wbc::dds::DdsSimLink,
                         "Simulator end of the lockstep Fast DDS link (dist_sim.xml)"),
           WBC_COMPONENT("DdsControllerLink", wbc::dds::DdsControllerLink,
                         "Controller end of the lockstep Fast DDS link (dist_controller.xml)"))
