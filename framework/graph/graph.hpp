#pragma once
// A validated, wired graph: component instances in execution (topological) order with their
// declared interfaces, ports bound, parameters set. build_graph() checks everything that can be
// checked before anything runs; configure_graph() then calls each component's configure().

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph/graph_spec.hpp"
#include "loader/plugin_loader.hpp"
#include "wbc/interface.hpp"

namespace wbc {

struct Instance {
  std::string name;
  const ComponentType* type = nullptr;
  ComponentPtr component{nullptr, nullptr};
  Interface io;
  int divider = 1;  // updates every `divider` base ticks
  SourceLoc loc;
  std::map<std::string, SourceLoc> param_locs;  // where each set parameter came from
};

// The buffer behind a delayed edge: holds the source's value of the previous tick.
struct DelayBuffer {
  const PortType* type = nullptr;
  const void* source = nullptr;
  void* value = nullptr;
};

struct LoggedPort {
  std::string name;  // "instance.port"
  const PortType* type = nullptr;
  const void* value = nullptr;
};

class Graph {
 public:
  Graph() = default;
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;
  Graph(Graph&&) = default;
  ~Graph();

  std::string file;
  double rate_hz = 1000.0;
  std::optional<double> duration_s;
  std::vector<std::unique_ptr<Instance>> instances;  // execution order
  std::vector<DelayBuffer> delays;
  std::vector<LoggedPort> logged;  // candidates for --log (explicit <log> or every loggable output)
  std::vector<std::pair<const PortType*, void*>> owned;  // delay buffers, defaults of open inputs

  Instance* find(const std::string& name);
};

// `searched` (the plugin paths searched) is quoted in an unknown-type error.
Graph build_graph(const GraphSpec& spec, const TypeRegistry& types,
                  const std::string& searched = "");
// Calls configure() in execution order. A ParamError becomes a ConfigError at the location the
// parameter was set (or the component's); any other exception a RunError naming the instance.
void configure_graph(Graph& graph);

}  // namespace wbc
