// libFuzzer target: arbitrary bytes as a walking-command timeline (configs/commands/*.xml). Any
// ConfigError is a correct answer; a crash, a sanitizer report or another exception is a bug, and
// so is a timeline that loads with times not strictly increasing or a non-finite command.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "command_file.hpp"
#include "fuzz_input_file.hpp"
#include "wbc/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/wbc_command_fuzz_" + std::to_string(::getpid()) + ".xml";
  if (!write_fuzz_input(path, data, size)) return 0;
  try {
    const std::vector<wbc::TimedCommand> entries = wbc::load_command_file(path);
    for (size_t i = 0; i < entries.size(); ++i) {
      const wbc::WalkCommand& c = entries[i].command;
      if (!std::isfinite(entries[i].t) || !std::isfinite(c.vx) || !std::isfinite(c.vy) || !std::isfinite(c.yaw_rate)) std::abort();
      if (i > 0 && !(entries[i].t > entries[i - 1].t)) std::abort();
    }
  } catch (const wbc::ConfigError&) {
  }
  return 0;
}
