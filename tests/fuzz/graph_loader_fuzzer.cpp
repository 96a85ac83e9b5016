// libFuzzer target: arbitrary bytes as a graph file, through reading, building and configuring
// against the in-process test component types. Any ConfigError is a correct answer; a crash, a
// sanitizer report or another exception type is a bug.
#include <cstdint>
#include <string>

#include "fuzz_registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const wbc::TypeRegistry& registry = fuzz_registry();
  try {
    wbc::GraphSpec spec = wbc::load_graph_text(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.xml", WBC_FUZZ_BASE_DIR);
    wbc::Graph g = wbc::build_graph(spec, registry);
    wbc::configure_graph(g);
  } catch (const wbc::ConfigError&) {
  } catch (const wbc::RunError&) {  // a Thrower told to fail in configure
  }
  return 0;
}
