// Executor overhead per component per tick, for a 10-component graph (a counter and a chain of
// nine adders), against calling the same components' update() directly in a loop (the baseline:
// the work itself). Overhead per component = (executor - direct) / 10.
#include <benchmark/benchmark.h>

#include "executor/executor.hpp"
#include "support/test_components.hpp"

namespace {

wbc::Graph make_graph() {
  static wbc::TypeRegistry reg = [] {
    wbc::TypeRegistry r;
    wbc::test::register_test_types(r);
    return r;
  }();
  std::string xml = "<graph>\n  <component name=\"c0\" type=\"Counter\"/>\n";
  for (int i = 1; i < 10; ++i) {
    xml += "  <component name=\"c" + std::to_string(i) + "\" type=\"Adder\"/>\n";
    xml += "  <connect from=\"c" + std::to_string(i - 1) + ".out\" to=\"c" + std::to_string(i) +
           ".in\"/>\n";
  }
  xml += "</graph>\n";
  wbc::Graph g = wbc::build_graph(wbc::load_graph_text(xml, "bench.xml", "."), reg);
  wbc::configure_graph(g);
  return g;
}

void BM_DirectUpdates10(benchmark::State& state) {
  wbc::Graph g = make_graph();
  const char* reason = nullptr;
  wbc::Tick tick(&reason);
  tick.dt = 1e-3;
  for (auto _ : state) {
    for (auto& inst : g.instances) inst->component->update(tick);
    ++tick.index;
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DirectUpdates10);

void BM_ExecutorTick10(benchmark::State& state) {
  wbc::Graph g = make_graph();
  wbc::ExecutorOptions o;
  o.profile = state.range(0) != 0;
  wbc::Executor ex(g, o);
  ex.start();
  for (auto _ : state) {
    ex.step();
    benchmark::ClobberMemory();
  }
  state.SetLabel(o.profile ? "profiling on" : "profiling off");
}
BENCHMARK(BM_ExecutorTick10)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
