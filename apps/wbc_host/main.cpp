// wbc_host: loads plugins and a graph, validates everything, runs it, writes summary and logs.
// Exit 0: the run ended (a fall is a result); 1: a failure while running; 2: invalid input.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "build_version.hpp"
#include "executor/executor.hpp"
#include "graph/graph.hpp"
#include "host_options.hpp"
#include "loader/plugin_loader.hpp"
#include "log/port_logger.hpp"
#include "output/log_dir.hpp"
#include "output/output_file.hpp"
#include "wbc/data_path.hpp"

namespace {

// The run's summary in its --log directory.
constexpr const char* kLogSummary = "summary.json";
constexpr const char* kTickTimesPort = "executor.tick_times";  // --log-tick-times: DIR/executor.tick_times.csv

std::atomic<bool> g_interrupt{false};
extern "C" void on_signal(int) { g_interrupt.store(true); }

using namespace wbc;

void load_plugins(PluginLoader& loader, const HostOptions& o, const GraphSpec* spec) {
  loader.load_dir(PluginLoader::default_dir(), false);
  if (const char* env = std::getenv("WBC_PLUGIN_PATH")) {
    std::string s = env;
    size_t start = 0;
    while (start <= s.size()) {
      size_t c = s.find(':', start);
      std::string p = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
      if (!p.empty()) {
        if (std::filesystem::is_directory(p)) loader.load_dir(p, false);
        else loader.load_file(p);
      }
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  for (const auto& p : o.plugin_paths) {
    try {
      if (std::filesystem::is_directory(p)) loader.load_dir(p, true);
      else loader.load_file(p);
    } catch (const ConfigError& e) {
      throw ConfigError(SourceLoc{"", 0, "--plugin-path " + p}, e.what());
    }
  }
  if (spec)
    for (const auto& p : spec->plugins) {
      try {
        if (std::filesystem::is_directory(p.path)) loader.load_dir(p.path, true);
        else loader.load_file(p.path);
      } catch (const ConfigError& e) {
        throw ConfigError(p.loc, e.what());
      }
    }
}

int list_types(const TypeRegistry& reg, const PluginLoader& loader) {
  std::printf("component types (plugin paths searched: %s):\n", loader.searched_text().c_str());
  for (const auto* t : reg.list())
    std::printf("  %-24s %s\n      from %s [%s]\n", t->name.c_str(), t->doc.c_str(),
                t->origin.c_str(), t->build_type.c_str());
  return 0;
}

int describe_type(const TypeRegistry& reg, const PluginLoader& loader, const std::string& name) {
  const ComponentType* t = reg.find(name);
  if (!t) {
    std::string known;
    for (auto* k : reg.list()) known += (known.empty() ? "" : ", ") + k->name;
    std::fprintf(stderr, "--describe: unknown component type '%s' (known: %s; plugin paths searched: %s)\n",
                 name.c_str(), known.c_str(), loader.searched_text().c_str());
    return 2;
  }
  ComponentPtr c = reg.create(*t);
  Interface io;
  c->declare(io);
  std::printf("%s: %s\n  plugin: %s [%s]\n", t->name.c_str(),
              io.doc().empty() ? t->doc.c_str() : io.doc().c_str(), t->origin.c_str(),
              t->build_type.c_str());
  std::printf("inputs:\n");
  for (const auto& p : io.ports())
    if (p.is_input)
      std::printf("  %-20s %-20s %s%s\n", p.name.c_str(), p.type->name,
                  p.required ? "" : "(optional) ", p.doc.c_str());
  std::printf("outputs:\n");
  for (const auto& p : io.ports())
    if (!p.is_input) std::printf("  %-20s %-20s %s\n", p.name.c_str(), p.type->name, p.doc.c_str());
  std::printf("parameters:\n");
  for (const auto& p : io.params()) {
    std::string range;
    if (std::isfinite(p.min) || std::isfinite(p.max))
      range = " range [" + (std::isfinite(p.min) ? Summary::number(p.min) : std::string("-inf")) + ", " +
              (std::isfinite(p.max) ? Summary::number(p.max) : std::string("inf")) + "]";
    std::string choices;
    for (const auto& ch : p.choices) choices += (choices.empty() ? " one of {" : ", ") + ch;
    if (!choices.empty()) choices += "}";
    std::string name = p.kind == ParamKind::Family ? p.name + "*" : p.name;
    std::printf("  %-20s %-7s default=%s%s%s%s\n      %s\n", name.c_str(), to_string(p.kind),
                p.default_text.empty() ? "\"\"" : p.default_text.c_str(),
                p.unit.empty() ? "" : (" " + p.unit).c_str(), range.c_str(), choices.c_str(),
                p.doc.c_str());
  }
  return 0;
}

void add_timing(Summary& s, const std::string& key, const TimingHistogram& h) {
  s.set(key, std::vector<std::pair<std::string, double>>{
                 {"median", h.quantile_us(0.5)}, {"p99", h.quantile_us(0.99)}, {"max", h.max_us()}});
}

// The files this run reads: the graph files (top level and includes), the plugins it loads, and
// every file a string parameter names (robots, scenes, ...). No output may be one of them.
// --viewer: a Viewer instance on the simulator's state, in the simulator's world (its robot, scene
// and scene overrides).
void add_viewer(GraphSpec& spec) {
  const ComponentSpec* sim = nullptr;
  for (const auto& c : spec.components)
    if (c.type == "Simulator") sim = &c;
  if (!sim)
    throw ConfigError(SourceLoc{"", 0, "--viewer"}, "the graph has no Simulator to show (in a distributed run, give "
                                                    "--viewer to the simulator's process)");
  const ComponentSpec* planner = nullptr;
  for (const auto& c : spec.components)
    if (c.type == "LipmPlanner") planner = &c;
  ComponentSpec v;
  v.name = "viewer";
  v.type = "Viewer";
  v.loc = SourceLoc{"", 0, "--viewer"};
  for (const auto& [name, value] : sim->params)
    if (name == "robot" || name == "scene" || name.rfind("scene.", 0) == 0) v.params[name] = value;
  const std::string from = sim->name, plan = planner ? planner->name : "";
  spec.components.push_back(std::move(v));
  ConnectionSpec c;
  c.from = PortRef{from, "state"};
  c.to = PortRef{"viewer", "state"};
  c.loc = SourceLoc{"", 0, "--viewer"};
  spec.connections.push_back(c);
  if (!plan.empty())  // the plan's footprints, CoM / ZMP and phase
    for (const char* port : {"footstep_plan", "com_ref", "support"}) {
      c.from = PortRef{plan, port};
      c.to = PortRef{"viewer", port};
      spec.connections.push_back(c);
    }
}

std::vector<std::string> input_files(const GraphSpec& spec, const Graph& graph, const HostOptions& o) {
  std::vector<std::string> in;
  auto add = [&](const std::string& p) {
    std::error_code ec;
    if (!p.empty() && std::filesystem::is_regular_file(p, ec)) in.push_back(p);
  };
  add(spec.file);
  for (const auto& c : spec.components) add(c.loc.file);
  for (const auto& c : spec.connections) add(c.loc.file);
  for (const auto& p : spec.plugins) add(p.path);
  for (const auto& p : o.plugin_paths) add(p);
  for (const auto& inst : graph.instances)
    for (const auto& p : inst->io.params())
      if (p.kind == ParamKind::String && p.target) add(find_data_file(*static_cast<const std::string*>(p.target)));
  return in;
}

// A run stopped by SIGINT / SIGTERM before its loop started: the summary says so, exit 0 as for an
// interrupted loop.
int interrupted_at_startup(const HostOptions& o, const char* during) {
  Summary s;
  s.set("version", build_version());
  s.set("graph", o.graph);
  s.set("sim_time_s", 0.0);
  s.set("wall_time_s", 0.0);
  s.set("realtime_factor", 0.0);
  s.set("ticks", 0LL);
  s.set("stop_reason", "interrupted");
  s.set_json("error", "null");
  s.set("interrupted_during", during);
  if (!o.summary_file.empty()) write_file_atomically(o.summary_file, s.to_json(), "--summary");
  if (!o.quiet) std::fprintf(stderr, "[wbc_host] interrupted during %s\n", during);
  return 0;
}

int run(const HostOptions& o) {
  const auto t_launch = std::chrono::steady_clock::now();
  // From the start: a signal sets the flag (the loop and every long wait stop on it) instead of
  // killing the process without a summary.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A relative graph path not under the working directory is looked up like data files (the
  // install's share/wbc, the source tree), so an installed wbc_host runs the shipped graphs anywhere.
  const std::string found = find_data_file(o.graph);
  GraphSpec spec = load_graph_file(found.empty() ? o.graph : found);
  // --viewer: added after the simulator's overrides (it copies its world), before its own.
  const auto is_viewer_set = [&](const std::string& set) { return o.viewer && set.rfind("viewer.", 0) == 0; };
  for (const auto& s : o.sets)
    if (!is_viewer_set(s)) apply_override(spec, s);
  if (o.viewer) add_viewer(spec);
  for (const auto& s : o.sets)
    if (is_viewer_set(s)) apply_override(spec, s);
  TypeRegistry reg;
  PluginLoader loader(reg);
  load_plugins(loader, o, &spec);
  Graph graph = build_graph(spec, reg, loader.searched_text());
  for (auto& inst : graph.instances) set_component_interrupt(*inst->component, &g_interrupt);
  if (g_interrupt.load()) return interrupted_at_startup(o, "loading");
  std::optional<double> duration = o.duration_s ? o.duration_s : graph.duration_s;
  const std::uint64_t max_ticks = duration ? ticks_of(*duration, graph.rate_hz) : 0;  // 0: until a stop
  if (o.duration_s && max_ticks == 0)
    throw ConfigError(SourceLoc{"", 0, "--duration " + Summary::number(*o.duration_s)},
                      "shorter than one tick at " + Summary::number(graph.rate_hz) + " Hz (" +
                          Summary::number(1.0 / graph.rate_hz) + " s)");
  // Outputs checked, the log directory taken, before anything runs.
  const std::vector<std::string> inputs = input_files(spec, graph, o);
  if (!o.summary_file.empty()) check_output_target("--summary " + o.summary_file, o.summary_file, false, inputs);
  std::unique_ptr<LogDir> log_dir;
  std::vector<std::string> names;  // the log directory's files
  // The ports the log directory gets: the graph's, and with --log-tick-times the executor's
  // per-tick component times (its value is bound once the executor exists).
  std::vector<LoggedPort> logged = graph.logged;
  if (o.log_tick_times) logged.push_back(LoggedPort{kTickTimesPort, port_type<TickTimes>(), nullptr});
  if (!o.log_dir.empty()) {
    check_output_target("--log " + o.log_dir, o.log_dir, true, inputs);
    names = PortLogger::file_names(logged);
    names.push_back(kLogSummary);
    if (std::filesystem::is_directory(o.log_dir))  // its files: none may be an input, a directory, ...
      for (const auto& name : names) check_output_target("--log " + o.log_dir, o.log_dir + "/" + name, false, inputs);
    log_dir = std::make_unique<LogDir>(o.log_dir);
  }

  try {
    configure_graph(graph);
  } catch (const std::exception&) {
    if (log_dir) log_dir->abandon();  // nothing ran: no log directory, an earlier run's kept
    if (g_interrupt.load()) return interrupted_at_startup(o, "configure");  // a wait given up on the signal
    throw;
  }
  if (g_interrupt.load()) return interrupted_at_startup(o, "configure");
  if (log_dir) log_dir->replace_earlier_run(names);

  std::unique_ptr<PortLogger> logger;
  ExecutorOptions eo;
  eo.realtime = o.realtime;
  eo.threads = o.threads;
  eo.interrupt = &g_interrupt;
  Executor exec(graph, eo);

  std::atomic<bool> running{true};
  std::thread progress;
  const auto t0 = std::chrono::steady_clock::now();
  if (!o.quiet)
    progress = std::thread([&] {
      auto next = t0 + std::chrono::seconds(2);
      while (running.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        auto now = std::chrono::steady_clock::now();
        if (now < next) continue;
        next = now + std::chrono::seconds(1);
        double sim = static_cast<double>(exec.progress()) / graph.rate_hz;
        double wall = std::chrono::duration<double>(now - t0).count();
        std::string notes;
        for (const auto& inst : graph.instances)
          if (const char* p = inst->component->progress()) notes += std::string("  ") + inst->name + ": " + p;
        std::fprintf(stderr, "[wbc_host] sim %.2f s%s  real-time factor %.1f%s\n", sim,
                     duration ? (" / " + Summary::number(*duration) + " s").c_str() : "",
                     sim / wall, notes.c_str());
      }
    });

  std::string error;
  double first_tick_ms = 0;
  try {
    exec.start();
    // Output shapes are final once started; the logger takes its columns from them.
    if (!o.log_dir.empty()) {
      if (o.log_tick_times) logged.back().value = &exec.tick_times();
      logger = std::make_unique<PortLogger>(o.log_dir, logged);
      exec.set_logger(logger.get());
    }
    first_tick_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                              t_launch).count();
    exec.run(max_ticks);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::string stop_error = exec.stop();
  if (error.empty()) error = stop_error;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  running.store(false);
  if (progress.joinable()) progress.join();
  if (logger) {
    try {
      logger->finish();
    } catch (const RunError& e) {
      if (error.empty()) error = e.what();
    }
  }

  {
    Summary s;
    s.set("version", build_version());
    s.set("graph", o.graph);
    s.set("sim_time_s", exec.sim_time());
    s.set("wall_time_s", wall);
    s.set("realtime_factor", wall > 0 ? exec.sim_time() / wall : 0.0);
    s.set("ticks", static_cast<long long>(exec.ticks()));
    s.set("rate_hz", graph.rate_hz);
    s.set("threads", static_cast<long long>(o.threads));
    if (exec.stop_reason()) s.set("stop_reason", exec.stop_reason());
    else s.set_json("stop_reason", "null");
    if (error.empty()) s.set_json("error", "null");
    else s.set("error", error);
    s.set("startup_ms", first_tick_ms);
    for (auto& inst : graph.instances) {
      try {
        inst->component->summarize(s);
      } catch (const std::exception& e) {
        if (error.empty()) error = "component '" + inst->name + "' failed in summarize: " + e.what();
      }
    }
    // success: not fell and every planned step completed (when both are known).
    if (const std::string* fell = s.raw("fell"))
      if (const std::string* planned = s.raw("steps_planned"))
        if (const std::string* done = s.raw("steps_completed"))
          s.set("success", *fell == "false" && *planned == *done);
    add_timing(s, "tick_us", exec.tick_timing());
    // A component may report the control tick measured elsewhere (the DDS link: the controller's).
    if (!s.has("control_tick_us")) add_timing(s, "control_tick_us", exec.control_timing());
    std::string per = "{";
    for (size_t i = 0; i < graph.instances.size(); ++i) {
      const auto& h = exec.timing(i);
      per += (i ? ", " : "") + Summary::quote(graph.instances[i]->name) + ": {\"median\": " +
             Summary::number(h.quantile_us(0.5)) + ", \"p99\": " + Summary::number(h.quantile_us(0.99)) +
             ", \"max\": " + Summary::number(h.max_us()) + "}";
    }
    s.set_json("component_update_us", per + "}");
    for (auto& inst : graph.instances) {
      try {
        inst->component->finish(s);
      } catch (const std::exception& e) {
        if (error.empty()) error = "component '" + inst->name + "' failed in finish: " + e.what();
      }
    }
    // The summary, and a copy in the log directory (its world is what wbc_render replays the logs
    // in); each written whole or not at all.
    std::string write_error;
    for (const auto& [file, what] : {std::pair{o.summary_file, "--summary"},
                                     std::pair{o.log_dir.empty() ? std::string() : o.log_dir + "/" + kLogSummary, "--log"}}) {
      if (file.empty()) continue;
      try {
        write_file_atomically(file, s.to_json(), what);
      } catch (const RunError& e) {
        if (write_error.empty()) write_error = e.what();
      }
    }
    if (!write_error.empty()) {
      std::fprintf(stderr, "wbc_host: %s\n", write_error.c_str());
      if (!error.empty()) std::fprintf(stderr, "wbc_host: %s\n", error.c_str());
      return 1;
    }
  }
  if (!error.empty()) {
    std::fprintf(stderr, "wbc_host: %s\n", error.c_str());
    return 1;
  }
  if (!o.quiet)
    std::fprintf(stderr, "[wbc_host] done: sim %.3f s in %.3f s wall (%s)\n", exec.sim_time(), wall,
                 exec.stop_reason() ? exec.stop_reason() : "duration reached");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    HostOptions o = parse_host_options(argc, argv);
    if (o.mode == HostOptions::Mode::Help) {
      std::fputs(host_usage(), stdout);
      return 0;
    }
    if (o.mode == HostOptions::Mode::Version) {
      std::printf("wbc_host %s\n", build_version());
      return 0;
    }
    if (o.mode == HostOptions::Mode::List || o.mode == HostOptions::Mode::Describe) {
      TypeRegistry reg;
      PluginLoader loader(reg);
      load_plugins(loader, o, nullptr);
      return o.mode == HostOptions::Mode::List ? list_types(reg, loader)
                                               : describe_type(reg, loader, o.describe_type);
    }
    return run(o);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbc_host: %s\n", e.what());
    return 1;
  }
}
