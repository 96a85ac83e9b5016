// libFuzzer target: arbitrary bytes as a command-line override (--set NAME.PARAM=VALUE) on a
// fixture graph, through building and configuring it against the test component types. Any
// ConfigError is a correct answer; a crash, a sanitizer report or another exception is a bug.
#include <cstdint>
#include <string>

#include "fuzz_registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const wbc::TypeRegistry& registry = fuzz_registry();
  try {
    wbc::GraphSpec spec = wbc::load_graph_file(std::string(WBC_FUZZ_BASE_DIR) + "/counter_top.xml");
    wbc::apply_override(spec, std::string(reinterpret_cast<const char*>(data), size));
    wbc::Graph g = wbc::build_graph(spec, registry);
    wbc::configure_graph(g);
  } catch (const wbc::ConfigError&) {
  } catch (const wbc::RunError&) {
  }
  return 0;
}
