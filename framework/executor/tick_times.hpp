#pragma once
// Each component's update time in the last tick (µs; NaN for a component whose divider skipped
// the tick), in execution order: what `wbc_host --log DIR --log-tick-times` writes per tick, so that a
// slow tick can be found, and runs of the same graph compared tick by tick (tools/tick_tail.py: the
// per-tick minimum over runs separates the code's tail from the machine's stalls).

#include <string>
#include <vector>

#include "wbc/port_type.hpp"

namespace wbc {

struct TickTimes {
  std::vector<std::string> names;  // the instances, in execution order
  std::vector<double> us;          // sized once; written every tick
};

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::TickTimes> {
  static constexpr const char* name = "TickTimes";
  static void columns(const wbc::TickTimes& t, std::vector<std::string>& c) {
    for (const auto& n : t.names) c.push_back(n + "_us");
  }
  static void write(const wbc::TickTimes& t, double* o) {
    for (const double v : t.us) *o++ = v;
  }
};
