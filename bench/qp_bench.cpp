// The whole-body QP on real problems: the bench first runs configs/graphs/stand.xml (CoM sine,
// MuJoCo) in process for 1 s with qp.record, then times Goldfarb–Idnani cold and warm on those
// recorded problems, the task set's QP build, and the whole controller tick (all components but
// the simulator), on the graph's last state.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "executor/executor.hpp"
#include "goldfarb_idnani.hpp"
#include "qp_record.hpp"

namespace {

struct Recorded {
  std::vector<wbc::RecordedQp> qps;
  wbc::TypeRegistry reg;
  std::unique_ptr<wbc::PluginLoader> loader;
  std::unique_ptr<wbc::Graph> graph;
  Recorded() {
    const std::string file = (std::filesystem::temp_directory_path() / "wbc_bench_stand_qp.txt").string();
    loader = std::make_unique<wbc::PluginLoader>(reg);
    loader->load_dir(WBC_BENCH_PLUGIN_DIR, true);
    std::filesystem::current_path(WBC_BENCH_SOURCE_DIR);
    wbc::GraphSpec spec = wbc::load_graph_file("configs/graphs/stand.xml");
    wbc::apply_override(spec, "ref.amplitude=0.02");
    wbc::apply_override(spec, "qp.record=" + file);
    graph = std::make_unique<wbc::Graph>(wbc::build_graph(spec, reg));
    wbc::configure_graph(*graph);
    wbc::Executor ex(*graph, {});
    ex.start();
    ex.run(1000);
    ex.stop();
    qps = wbc::read_qp_records(file);
    std::filesystem::remove(file);
    // The controller-tick benchmarks use the same graph without recording.
    wbc::GraphSpec plain = wbc::load_graph_file("configs/graphs/stand.xml");
    wbc::apply_override(plain, "ref.amplitude=0.02");
    graph = std::make_unique<wbc::Graph>(wbc::build_graph(plain, reg));
    wbc::configure_graph(*graph);
    wbc::Executor ex2(*graph, {});
    ex2.start();
    ex2.run(1000);
    ex2.stop();
  }
};

Recorded& recorded() {
  static Recorded r;
  return r;
}

void BM_QpCold(benchmark::State& state) {
  auto& qps = recorded().qps;
  wbc::GoldfarbIdnani s;
  s.use_fast_path = state.range(0) != 0;
  const auto& p0 = qps[0].problem;
  s.resize(p0.n(), p0.b.size(), p0.d.size());
  Eigen::VectorXd x(p0.n());
  size_t k = 0;
  long iters = 0;
  for (auto _ : state) {
    s.solve(qps[k].problem, x, false);
    iters += s.iterations();
    k = (k + 1) % qps.size();
  }
  state.counters["iterations"] = static_cast<double>(iters) / state.iterations();
  state.counters["n"] = p0.n();
  state.SetLabel(s.use_fast_path ? "equality fast path on" : "fast path off (pure Goldfarb-Idnani)");
}
BENCHMARK(BM_QpCold)->Arg(1)->Arg(0);

void BM_QpWarm(benchmark::State& state) {
  auto& qps = recorded().qps;
  wbc::GoldfarbIdnani s;
  const auto& p0 = qps[0].problem;
  s.resize(p0.n(), p0.b.size(), p0.d.size());
  Eigen::VectorXd x(p0.n());
  s.solve(qps[0].problem, x, false);
  size_t k = 1;
  long iters = 0;
  for (auto _ : state) {  // in recorded order: each solve warm-starts from its predecessor
    s.solve(qps[k].problem, x, true);
    iters += s.iterations();
    k = k + 1 < qps.size() ? k + 1 : 1;
  }
  state.counters["iterations"] = static_cast<double>(iters) / state.iterations();
}
BENCHMARK(BM_QpWarm);

void run_components(benchmark::State& state, bool only_tasks) {
  auto& g = *recorded().graph;
  std::vector<wbc::Component*> comps;
  for (auto& inst : g.instances) {
    if (inst->io.is_plant()) continue;
    if (only_tasks && inst->name != "tasks") continue;
    comps.push_back(inst->component.get());
  }
  const char* reason = nullptr;
  wbc::Tick tick(&reason);
  tick.index = 1000;
  tick.time = 1.0;
  tick.dt = 1e-3;
  for (auto _ : state) {
    for (auto* c : comps) c->update(tick);
    benchmark::ClobberMemory();
  }
}
void BM_TaskSetBuild(benchmark::State& state) { run_components(state, true); }
void BM_ControllerTick(benchmark::State& state) { run_components(state, false); }
BENCHMARK(BM_TaskSetBuild);
BENCHMARK(BM_ControllerTick);

}  // namespace

BENCHMARK_MAIN();
