// Walking in one process (configs/graphs/walk_qp_only.xml, 6 steps, MuJoCo): the closed-loop
// real-time factor, the controller tick (every component but the simulator) median and p99, and
// the planner's own tick, from the executor's per-tick timing.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>

#include "executor/executor.hpp"

namespace {

void BM_WalkQpOnlyClosedLoop(benchmark::State& state) {
  wbc::TypeRegistry reg;
  wbc::PluginLoader loader(reg);
  loader.load_dir(WBC_BENCH_PLUGIN_DIR, true);
  std::filesystem::current_path(WBC_BENCH_SOURCE_DIR);
  double rtf = 0, control_median = 0, control_p99 = 0, planner_median = 0, qp_median = 0;
  for (auto _ : state) {
    wbc::Graph g = wbc::build_graph(wbc::load_graph_file("configs/graphs/walk_qp_only.xml"), reg);
    wbc::configure_graph(g);
    wbc::Executor ex(g, {});
    ex.start();
    const auto t0 = std::chrono::steady_clock::now();
    ex.run(0);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ex.stop();
    rtf = ex.sim_time() / wall;
    control_median = ex.control_timing().quantile_us(0.5);
    control_p99 = ex.control_timing().quantile_us(0.99);
    for (size_t i = 0; i < g.instances.size(); ++i) {
      if (g.instances[i]->name == "planner") planner_median = ex.timing(i).quantile_us(0.5);
      if (g.instances[i]->name == "qp") qp_median = ex.timing(i).quantile_us(0.5);
    }
  }
  state.counters["realtime_factor"] = rtf;
  state.counters["control_tick_median_us"] = control_median;
  state.counters["control_tick_p99_us"] = control_p99;
  state.counters["planner_tick_median_us"] = planner_median;
  state.counters["qp_median_us"] = qp_median;
}
BENCHMARK(BM_WalkQpOnlyClosedLoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
