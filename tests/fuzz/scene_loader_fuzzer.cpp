// libFuzzer target: arbitrary bytes as a scene file (configs/scenes/*.xml), then, when the file
// loads, its first line as a scene override (sim.scene.BOX.ATTRIBUTE=value). Any ConfigError and
// any override message are correct answers; a crash, a sanitizer report or another exception is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_input_file.hpp"
#include "wbc/error.hpp"
#include "wbc/sim/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/wbc_scene_fuzz_" + std::to_string(::getpid()) + ".xml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!write_fuzz_input(path, data, size)) return 0;
  try {
    wbc::Scene s = wbc::load_scene(path);
    const std::string first = text.substr(0, text.find('\n'));
    const auto eq = first.find('=');
    if (eq != std::string::npos) (void)wbc::set_box_attribute(s, first.substr(0, eq), first.substr(eq + 1));
  } catch (const wbc::ConfigError&) {
  }
  return 0;
}
