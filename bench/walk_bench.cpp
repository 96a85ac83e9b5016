// Walking in one process (MuJoCo, 6 steps): the closed-loop real-time factor, the controller tick
// (every component but the simulator) median and p99, and the planner's, the QP's and (in
// walk_stabilized.xml) the DCM stabiliser's own tick, from the executor's per-tick timing. The
// paper's baseline (walk_qp_only.xml), the paper's controller (walk_impedance.xml, with
// --threads 1 and 2) and the same with the stabiliser, run one after the other in this process,
// and the simulator alone (pd_hold.xml: joint PD, the same MuJoCo robot) as the bound a
// controller's real-time factor is held against. walk_impedance once more with the QP's warm
// start as before the block warm start became the default (qp.warm_block=false), for the tail's
// ratio in this process; and the machine's own stalls, the floor under any p99 measured here.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include "executor/executor.hpp"

namespace {

void walk(benchmark::State& state, const char* graph, int threads = 1, const char* set = nullptr) {
  wbc::TypeRegistry reg;
  wbc::PluginLoader loader(reg);
  loader.load_dir(WBC_BENCH_PLUGIN_DIR, true);
  std::filesystem::current_path(WBC_BENCH_SOURCE_DIR);
  double rtf = 0, control_median = 0, control_p99 = 0, control_max = 0, planner_median = 0, qp_median = 0,
         qp_p99 = 0, stabilizer_median = 0;
  for (auto _ : state) {
    wbc::GraphSpec spec = wbc::load_graph_file(graph);
    if (set) wbc::apply_override(spec, set);
    wbc::Graph g = wbc::build_graph(spec, reg);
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
    control_max = ex.control_timing().max_us();
    for (size_t i = 0; i < g.instances.size(); ++i) {
      if (g.instances[i]->name == "planner") planner_median = ex.timing(i).quantile_us(0.5);
      if (g.instances[i]->name == "qp") {
        qp_median = ex.timing(i).quantile_us(0.5);
        qp_p99 = ex.timing(i).quantile_us(0.99);
      }
      if (g.instances[i]->name == "stabilizer") stabilizer_median = ex.timing(i).quantile_us(0.5);
    }
  }
  state.counters["realtime_factor"] = rtf;
  state.counters["control_tick_median_us"] = control_median;
  state.counters["control_tick_p99_us"] = control_p99;
  state.counters["control_tick_max_us"] = control_max;
  state.counters["planner_tick_median_us"] = planner_median;
  state.counters["qp_median_us"] = qp_median;
  state.counters["qp_p99_us"] = qp_p99;
  if (stabilizer_median > 0) state.counters["stabilizer_tick_median_us"] = stabilizer_median;
}

void BM_SimulatorOnly(benchmark::State& state) { walk(state, "configs/graphs/pd_hold.xml"); }
void BM_WalkQpOnlyClosedLoop(benchmark::State& state) { walk(state, "configs/graphs/walk_qp_only.xml"); }
void BM_WalkImpedanceClosedLoop(benchmark::State& state) {
  walk(state, "configs/graphs/walk_impedance.xml", static_cast<int>(state.range(0)));
}
void BM_WalkStabilizedClosedLoop(benchmark::State& state) { walk(state, "configs/graphs/walk_stabilized.xml"); }
void BM_WalkImpedanceConstraintsFirst(benchmark::State& state) {
  walk(state, "configs/graphs/walk_impedance.xml", 1, "qp.warm_block=false");
}

// The machine's stalls: a thread that only reads the clock for a second sees gaps where it did not
// run (timer interrupts, the hypervisor). Any computation of T µs is hit with the probability
// T × rate; on a 2-core VM that, not the code, can be a p99.
void BM_MachineStalls(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> gaps;
  gaps.reserve(1 << 20);
  for (auto _ : state) {
    gaps.clear();
    const auto start = Clock::now();
    auto prev = start;
    for (;;) {
      const auto t = Clock::now();
      const double us = std::chrono::duration<double, std::micro>(t - prev).count();
      if (us > 3.0 && gaps.size() < gaps.capacity()) gaps.push_back(us);
      prev = t;
      if (t - start > std::chrono::seconds(1)) break;
    }
  }
  std::sort(gaps.begin(), gaps.end());
  double total = 0;
  for (const double g : gaps) total += g;
  state.counters["stalls_per_s"] = static_cast<double>(gaps.size());
  state.counters["stall_median_us"] = gaps.empty() ? 0.0 : gaps[gaps.size() / 2];
  state.counters["stall_p90_us"] = gaps.empty() ? 0.0 : gaps[gaps.size() * 9 / 10];
  state.counters["stolen_fraction"] = total * 1e-6;
}
BENCHMARK(BM_SimulatorOnly)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkQpOnlyClosedLoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkImpedanceClosedLoop)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkStabilizedClosedLoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_WalkImpedanceConstraintsFirst)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_MachineStalls)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace

BENCHMARK_MAIN();
