#include "viewer.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("viewer", WBC_COMPONENT("Viewer", wbc::plugins::Viewer,
                                   "A live window on the run: the simulator's state drawn with the overlays of wbc_render"))
