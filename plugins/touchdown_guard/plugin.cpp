#include "touchdown_guard.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("touchdown_guard",
           WBC_COMPONENT("TouchdownGuard", wbc::plugins::TouchdownGuard,
                         "Extends a late swing foot's descent until contact (step-downs)"))
