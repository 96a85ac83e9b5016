// The whole-body QP on real problems: the bench first runs configs/graphs/stand.xml (CoM sine,
// MuJoCo) in process for 1 s with qp.record, then times Goldfarb–Idnani cold and warm on those
// recorded problems, the task set's QP build, and the whole controller tick (all components but
// the simulator), on the graph's last state; and the tail on recorded walking QPs (BM_WalkingQpTail).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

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

// Walking QPs, the tail: walk_impedance over the 4 cm box (MuJoCo; walk=0) or walk_uneven, 16
// steps over tilted boxes where the active set churns (walk=1), every QP recorded at bench time,
// then each solved in recorded order by each configuration, 5 passes; a QP's time is its median
// over the passes. Reported: median, p99 and max over all QPs and over the hard ones (those the
// equality-only fast path does not solve: touchdowns, weight shifts, the start), the hard ones'
// iterations, and the figures as ratios to pure Goldfarb–Idnani (cold, no fast path) and to the
// warm start that only tries the last active set first (vs_tried_first_*), timed in the same
// passes in this process.
struct WalkingQps {
  std::vector<wbc::RecordedQp> qps;
  std::vector<char> hard;
  explicit WalkingQps(int walk) {
    const std::string file = (std::filesystem::temp_directory_path() / "wbc_bench_walk_qp.txt").string();
    wbc::TypeRegistry reg;
    wbc::PluginLoader loader(reg);
    loader.load_dir(WBC_BENCH_PLUGIN_DIR, true);
    std::filesystem::current_path(WBC_BENCH_SOURCE_DIR);
    wbc::GraphSpec spec =
        wbc::load_graph_file(walk == 0 ? "configs/graphs/walk_impedance.xml" : "configs/graphs/walk_uneven.xml");
    if (walk == 0) {
      wbc::apply_override(spec, "sim.scene=configs/scenes/step_obstacle.xml");
      wbc::apply_override(spec, "sim.scene.obstacle.height=0.04");
    }
    wbc::apply_override(spec, "qp.record=" + file);
    wbc::Graph g = wbc::build_graph(spec, reg);
    wbc::configure_graph(g);
    wbc::Executor ex(g, {});
    ex.start();
    ex.run(0);
    ex.stop();
    g.instances.clear();  // closes the record
    qps = wbc::read_qp_records(file);
    std::filesystem::remove(file);
    wbc::GoldfarbIdnani s;
    s.crash_start = false;  // hard: the equality-constrained optimum violates an inequality
    s.resize(qps[0].problem.n(), qps[0].problem.b.size(), qps[0].problem.d.size());
    Eigen::VectorXd x(qps[0].problem.n());
    for (const auto& q : qps) {
      s.solve(q.problem, x, false);
      hard.push_back(!s.fast_path());
    }
  }
};

struct Tail {
  double median = 0, p99 = 0, max = 0;
};
Tail tail(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(v.size())))], v.back()};
}

enum class Config { PureGi, Cold, Warm, WarmBlock, ColdNoCrash, WarmBlockNoCrash };

wbc::GoldfarbIdnani make_solver(const WalkingQps& w, Config c) {
  wbc::GoldfarbIdnani s;
  s.use_fast_path = c != Config::PureGi;
  s.warm_block = c == Config::WarmBlock || c == Config::WarmBlockNoCrash;
  s.crash_start = c != Config::ColdNoCrash && c != Config::WarmBlockNoCrash;
  const auto& p0 = w.qps[0].problem;
  s.resize(p0.n(), p0.b.size(), p0.d.size());
  return s;
}

// Per-QP median time (µs) over `passes` in recorded order for the config and, interleaved QP by
// QP (the same moments of the machine), for pure Goldfarb–Idnani (us[0]) and the warm start that
// only tries the last active set first (us[1], qp.warm_block=false and qp.crash_start=false: the
// controller's before the block warm start); the config's in us[2]; per-QP iterations likewise.
void time_qps(const WalkingQps& w, Config c, int passes, std::vector<double> us[3], std::vector<double> iters[3]) {
  wbc::GoldfarbIdnani s[3] = {make_solver(w, Config::PureGi), make_solver(w, Config::Warm), make_solver(w, c)};
  s[1].crash_start = false;  // the baseline as it was: the last set tried first, nothing else
  const bool warm[3] = {false, true, c == Config::Warm || c == Config::WarmBlock || c == Config::WarmBlockNoCrash};
  Eigen::VectorXd x(w.qps[0].problem.n());
  std::vector<std::vector<double>> t[3];
  for (int j = 0; j < 3; ++j) {
    t[j].assign(w.qps.size(), {});
    iters[j].assign(w.qps.size(), 0);
  }
  for (int pass = 0; pass < passes; ++pass)
    for (size_t k = 0; k < w.qps.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        const int j = static_cast<int>((i + k + pass) % 3);  // who goes first rotates: the later ones find the QP in cache
        const auto a = std::chrono::steady_clock::now();
        s[j].solve(w.qps[k].problem, x, warm[j]);
        t[j][k].push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
        iters[j][k] = s[j].iterations();
        benchmark::DoNotOptimize(x.data());
      }
  for (int j = 0; j < 3; ++j) {
    us[j].resize(w.qps.size());
    for (size_t k = 0; k < w.qps.size(); ++k) us[j][k] = tail(t[j][k]).median;
  }
}

void BM_WalkingQpTail(benchmark::State& state) {
  static std::unique_ptr<WalkingQps> walks[2];
  const int walk = static_cast<int>(state.range(1));
  if (!walks[walk]) walks[walk] = std::make_unique<WalkingQps>(walk);
  const WalkingQps& w = *walks[walk];
  const Config c = static_cast<Config>(state.range(0));
  std::vector<double> us[3], iters[3];
  for (auto _ : state) time_qps(w, c, 5, us, iters);
  auto pick = [&](const std::vector<double>& v, bool hard_only) {
    std::vector<double> out;
    for (size_t k = 0; k < v.size(); ++k)
      if (!hard_only || w.hard[k]) out.push_back(v[k]);
    return out;
  };
  const Tail all = tail(pick(us[2], false)), hard = tail(pick(us[2], true));
  const Tail ball = tail(pick(us[0], false)), bhard = tail(pick(us[0], true));
  const Tail wall = tail(pick(us[1], false)), whard = tail(pick(us[1], true));
  state.counters["qps"] = static_cast<double>(w.qps.size());
  state.counters["hard_qps"] = static_cast<double>(pick(us[2], true).size());
  state.counters["median_us"] = all.median;
  state.counters["p99_us"] = all.p99;
  state.counters["max_us"] = all.max;
  state.counters["hard_median_us"] = hard.median;
  state.counters["hard_p99_us"] = hard.p99;
  state.counters["hard_iterations_median"] = tail(pick(iters[2], true)).median;
  state.counters["pure_gi_median_us"] = ball.median;
  state.counters["pure_gi_p99_us"] = ball.p99;
  state.counters["pure_gi_hard_median_us"] = bhard.median;
  state.counters["vs_pure_gi_median"] = all.median / ball.median;
  state.counters["vs_pure_gi_p99"] = all.p99 / ball.p99;
  state.counters["vs_pure_gi_hard_median"] = hard.median / bhard.median;
  state.counters["vs_tried_first_p99"] = all.p99 / wall.p99;
  state.counters["vs_tried_first_hard_median"] = hard.median / whard.median;
  state.counters["vs_tried_first_hard_iterations"] =
      tail(pick(iters[2], true)).median / std::max(1.0, tail(pick(iters[1], true)).median);
  state.SetLabel(std::string(walk == 1 ? "walk_uneven: " : "") +
                 (c == Config::PureGi        ? "pure Goldfarb-Idnani"
                  : c == Config::Cold        ? "cold, fast path and crash start"
                  : c == Config::ColdNoCrash ? "cold, fast path (qp.crash_start=false)"
                  : c == Config::Warm        ? "warm, the last set tried first (qp.warm_block=false)"
                  : c == Config::WarmBlock   ? "warm as a block, crash start (the controller's default)"
                                             : "warm as a block (qp.crash_start=false)"));
}
BENCHMARK(BM_WalkingQpTail)
    ->ArgNames({"config", "walk"})
    ->ArgsProduct({{0, 1, 4, 2, 3, 5}, {0}})
    ->Args({3, 1})
    ->Args({5, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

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
    for (auto* c : comps) {
      c->early_update(tick);  // the task set's state part; the others have none
      c->update(tick);
    }
    benchmark::ClobberMemory();
  }
}
void BM_TaskSetBuild(benchmark::State& state) { run_components(state, true); }
void BM_ControllerTick(benchmark::State& state) { run_components(state, false); }
BENCHMARK(BM_TaskSetBuild);
BENCHMARK(BM_ControllerTick);

}  // namespace

BENCHMARK_MAIN();
