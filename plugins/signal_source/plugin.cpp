#include "signal_source.hpp"
#include "wbc/plugin.hpp"

WBC_PLUGIN("signal_source",
           WBC_COMPONENT("SignalSource", wbc::plugins::SignalSource, "Test signal generator (sine, square, step, chirp)"))
