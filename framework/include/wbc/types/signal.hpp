#pragma once
// A small fixed-capacity vector of samples: the port type of the example plugins, and of any
// scalar or few-channel signal (references, gains, test inputs). Copying never allocates.

#include <array>
#include <string>
#include <vector>

#include "wbc/port_type.hpp"

namespace wbc {

struct Signal {
  static constexpr int kMaxChannels = 16;
  int size = 0;
  std::array<double, kMaxChannels> v{};
};

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::Signal> {
  static constexpr const char* name = "Signal";
  static void columns(const wbc::Signal& s, std::vector<std::string>& names) {
    for (int i = 0; i < s.size; ++i) names.push_back("v" + std::to_string(i));
  }
  static void write(const wbc::Signal& s, double* out) {
    for (int i = 0; i < s.size; ++i) out[i] = s.v[i];
  }
};
