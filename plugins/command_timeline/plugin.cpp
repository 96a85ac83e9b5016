#include "command_timeline.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("command_timeline", WBC_COMPONENT("CommandTimeline", wbc::plugins::CommandTimeline,
                                             "Walking commands from a timeline file"))
