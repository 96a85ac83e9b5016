#pragma once
// A graph as written: components, parameter values, connections, with the file:line each came
// from. Produced by load_graph_file() (includes resolved, overrides applied), consumed by
// build_graph(). Plain values, no behaviour.

#include <map>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wbc/error.hpp"

namespace wbc {

struct ParamSetting {
  std::string value;
  SourceLoc loc;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  SourceLoc loc;
  double rate_hz = 0.0;  // 0: the graph's rate
  SourceLoc rate_loc;
  std::map<std::string, ParamSetting> params;
};

struct PortRef {
  std::string instance;
  std::string port;
  std::string str() const { return instance + "." + port; }
};

struct ConnectionSpec {
  PortRef from, to;
  bool delay = false;  // one-tick delay: the input reads last tick's value (breaks a cycle)
  SourceLoc loc;
};

struct PluginSpec {
  std::string path;  // absolute: a directory of plugins or one plugin file
  SourceLoc loc;
};

struct LogSpec {
  PortRef port;
  SourceLoc loc;
};

struct GraphSpec {
  std::string file;  // the top-level file as given
  double rate_hz = 1000.0;
  std::optional<double> duration_s;
  SourceLoc duration_loc;  // where duration_s was given
  SourceLoc rate_loc;      // where rate_hz was given (builtin: the default)
  std::vector<PluginSpec> plugins;
  std::vector<ComponentSpec> components;
  std::vector<ConnectionSpec> connections;
  std::vector<LogSpec> logs;  // empty: log every loggable output

  ComponentSpec* find(const std::string& instance);
};

// Reads a graph file with its includes. Throws ConfigError("file:line: ...") on malformed XML,
// unknown elements or attributes, missing files, include cycles, duplicate instance names,
// overrides of unknown instances, duplicate or dangling connections, a duration of no whole tick.
GraphSpec load_graph_file(const std::string& path);
// The same from text (for tests and the fuzzer); `name` is used in messages and includes resolve
// relative to `base_dir`.
GraphSpec load_graph_text(const std::string& text, const std::string& name,
                          const std::string& base_dir);

// Whole ticks in a duration at a rate (rounded to the nearest).
std::uint64_t ticks_of(double duration_s, double rate_hz);

// Applies "instance.param=value" (from --set); throws ConfigError naming the option.
void apply_override(GraphSpec& spec, const std::string& assignment);

}  // namespace wbc
