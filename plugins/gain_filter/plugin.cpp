#include "gain_filter.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("gain_filter",
           WBC_COMPONENT("GainFilter", wbc::plugins::GainFilter, "First-order low-pass, gain, bias, saturation"))
