// Walking in one process (MuJoCo, 6 steps): the closed-loop real-time factor, the controller tick
// (every component but the simulator) median and p99, and the planner's, the QP's and (in
// walk_stabilized.xml) the DCM stabiliser's own tick, from the executor's per-tick timing. The
// paper's baseline (walk_qp_only.xml), the paper's controller (walk_impedance.xml, with
// --threads 1 and 2) and the same with the stabiliser, run one after the other in this process,
// and the simulator alone (pd_hold.xml: joint PD, the same MuJoCo robot) as the bound a
// controller's real-time factor is held against.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>

#include "executor/executor.hpp"

namespace {

void walk(benchmark::State& state, const char* graph, int threads = 1) {
  wbc::TypeRegistry reg;
  wbc::PluginLoader loader(reg);
  loader.load_dir(WBC_BENCH_PLUGIN_DIR, true);
  std::filesystem::current_path(WBC_BENCH_SOURCE_DIR);
  double rtf = 0, control_median = 0, control_p99 = 0, planner_median = 0, qp_median = 0, stabilizer_median = 0;
  for (auto _ : state) {
    wbc::Graph g = wbc::build_graph(wbc::load_graph_file(graph), reg);
    wbc::configure_graph(g);
    wbc::ExecutorOptions o;
    o.threads = threads;
    wbc::Executor ex(g, o);
    ex.start();
    const auto t0 = std::chrono::steady_clock::now();
    ex.run(g.duration_s ? wbc::ticks_of(*g.duration_s, g.rate_hz) : 0);  // pd_hold ends by its duration
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ex.stop();
    rtf = ex.sim_time() / wall;
    control_median = ex.control_timing().quantile_us(0.5);
    control_p99 = ex.control_timing().quantile_us(0.99);
    for (size_t i = 0; i < g.instances.size(); ++i) {
      if (g.instances[i]->name == "planner") planner_median = ex.timing(i).quantile_us(0.5);
      if (g.instances[i]->name == "qp") qp_median = ex.timing(i).quantile_us(0.5);
      if (g.instances[i]->name == "stabilizer") stabilizer_median = ex.timing(i).quantile_us(0.5);
    }
  }
  state.counters["realtime_factor"] = rtf;
  state.counters["control_tick_median_us"] = control_median;
  state.counters["control_tick_p99_us"] = control_p99;
  state.counters["planner_tick_median_us"] = planner_median;
  state.counters["qp_median_us"] = qp_median;
  if (stabilizer_median > 0) state.counters["stabilizer_tick_median_us"] = stabilizer_median;
}

void BM_SimulatorOnly(benchmark::State& state) { walk(state, "configs/graphs/pd_hold.xml"); }
void BM_WalkQpOnlyClosedLoop(benchmark::State& state) { walk(state, "configs/graphs/walk_qp_only.xml"); }
void BM_WalkImpedanceClosedLoop(benchmark::State& state) {
  walk(state, "configs/graphs/walk_impedance.xml", static_cast<int>(state.range(0)));
}
void BM_WalkStabilizedClosedLoop(benchmark::State& state) { walk(state, "configs/graphs/walk_stabilized.xml"); }
BENCHMARK(BM_SimulatorOnly)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkQpOnlyClosedLoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkImpedanceClosedLoop)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkStabilizedClosedLoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
