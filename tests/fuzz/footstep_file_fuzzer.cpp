// libFuzzer target: arbitrary bytes as a footstep plan file (configs/footsteps/*.xml), then, when
// it loads, the checks every plan passes before it runs (from the standing feet). Any ConfigError
// is a correct answer; a crash, a sanitizer report or another exception is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "footstep_check.hpp"
#include "footstep_file.hpp"
#include "fuzz_input_file.hpp"
#include "wbc/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/wbc_footstep_fuzz_" + std::to_string(::getpid()) + ".xml";
  if (!write_fuzz_input(path, data, size)) return 0;
  try {
    const std::vector<wbc::Footstep> plan = wbc::load_footstep_file(path, 0.7, 0.14);
    wbc::Footstep start[2];
    start[0].pos = {0.03, 0.09, 0};
    start[1].pos = {0.03, -0.09, 0};
    wbc::FootstepLimits limits;
    limits.sole_half_size = {0.11, 0.06};
    limits.sole_centre = {0.01, 0};
    wbc::check_footsteps(plan, start, limits, path);
  } catch (const wbc::ConfigError&) {
  }
  return 0;
}
