#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "graph/graph.hpp"

namespace wbc {

Graph::~Graph() {
  instances.clear();  // components first: they may point into owned buffers
  for (auto& [type, p] : owned) type->destroy(p);
}

Instance* Graph::find(const std::string& name) {
  for (auto& i : instances)
    if (i->name == name) return i.get();
  return nullptr;
}

namespace {

std::string known_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

std::vector<std::string> port_names(const Interface& io, bool inputs) {
  std::vector<std::string> v;
  for (const auto& p : io.ports())
    if (p.is_input == inputs) v.push_back(p.name);
  return v;
}

const PortSpec& find_port(const Instance& inst, const PortRef& ref, bool want_input,
                          const SourceLoc& at) {
  const PortSpec* p = inst.io.find_port(ref.port);
  const char* dir = want_input ? "input" : "output";
  if (!p)
    throw ConfigError(at, std::string("component '") + inst.name + "' (" + inst.type->name +
                              ") has no " + dir + " port '" + ref.port + "' (" + dir + "s: " +
                              known_names(port_names(inst.io, want_input)) + ")");
  if (p->is_input != want_input)
    throw ConfigError(at, "port '" + ref.str() + "' is an " + (p->is_input ? "input" : "output") +
                              ", expected an " + dir);
  return *p;
}

}  // namespace

Graph build_graph(const GraphSpec& spec, const TypeRegistry& types, const std::string& searched) {
  Graph g;
  g.file = spec.file;
  g.rate_hz = spec.rate_hz;
  g.duration_s = spec.duration_s;
  std::vector<std::unique_ptr<Instance>> insts;

  // 1. Instances, interfaces, parameters.
  for (const auto& c : spec.components) {
    const ComponentType* type = types.find(c.type);
    if (!type) {
      std::vector<std::string> names;
      for (auto* t : types.list()) names.push_back(t->name);
      throw ConfigError(c.loc, "unknown component type '" + c.type + "' (known: " +
                                   known_names(names) +
                                   (searched.empty() ? "" : "; plugin paths searched: " + searched) +
                                   ")");
    }
    auto inst = std::make_unique<Instance>();
    inst->name = c.name;
    inst->type = type;
    inst->loc = c.loc;
    inst->component = types.create(*type);
    inst->component->declare(inst->io);
    for (const auto& [pname, setting] : c.params) {
      const ParamSpec* ps = inst->io.find_param(pname);
      if (!ps) {
        std::vector<std::string> names;
        for (const auto& p : inst->io.params())
          names.push_back(p.kind == ParamKind::Family ? p.name + "*" : p.name);
        throw ConfigError(setting.loc, "component '" + c.name + "' (" + c.type +
                                           ") has no parameter '" + pname + "' (parameters: " +
                                           known_names(names) + ")");
      }
      std::string err = assign_param(*ps, pname, setting.value);
      if (!err.empty())
        throw ConfigError(setting.loc, "parameter '" + c.name + "." + pname + "' " + err);
      inst->param_locs[pname] = setting.loc;
    }
    if (c.rate_hz > 0) {
      double ratio = spec.rate_hz / c.rate_hz;
      long k = std::lround(ratio);
      if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio)
        throw ConfigError(c.rate_loc, "component rate " + Summary::number(c.rate_hz) +
                                          " Hz does not divide the graph rate " +
                                          Summary::number(spec.rate_hz) + " Hz evenly");
      inst->divider = static_cast<int>(k);
    }
    set_component_period(*inst->component, inst->divider / spec.rate_hz);
    insts.push_back(std::move(inst));
  }
  auto find = [&](const std::string& name, const SourceLoc& at) -> Instance& {
    for (auto& i : insts)
      if (i->name == name) return *i;
    throw ConfigError(at, "unknown component '" + name + "'");
  };

  // 2. Connections: endpoints, directions, types; the dependency edges for ordering.
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < insts.size(); ++i) index[insts[i]->name] = i;
  struct Edge {
    size_t from, to;
    const ConnectionSpec* spec;
  };
  std::vector<Edge> edges;
  std::map<std::string, const ConnectionSpec*> connected;  // "inst.port" of inputs
  for (const auto& c : spec.connections) {
    Instance& src = find(c.from.instance, c.loc);
    Instance& dst = find(c.to.instance, c.loc);
    const PortSpec& out = find_port(src, c.from, false, c.loc);
    const PortSpec& in = find_port(dst, c.to, true, c.loc);
    if (std::string(out.type->name) != in.type->name)
      throw ConfigError(c.loc, "port type mismatch: '" + c.from.str() + "' is " + out.type->name +
                                   ", '" + c.to.str() + "' is " + in.type->name);
    if (&src == &dst && !c.delay)
      throw ConfigError(c.loc, "connection '" + c.from.str() + "' -> '" + c.to.str() +
                                   "' is a cycle of one component; it needs delay=\"1\"");
    connected[c.to.str()] = &c;
    if (c.delay) {
      void* buf = out.type->create();
      g.owned.emplace_back(out.type, buf);
      g.delays.push_back({out.type, out.output_value, buf});
      *in.input_slot = buf;
    } else {
      *in.input_slot = out.output_value;
      edges.push_back({index[src.name], index[dst.name], &c});
    }
    *in.input_connected = true;
  }

  // 3. Inputs left open: required ones are errors, optional ones read a default value.
  for (auto& inst : insts)
    for (const auto& p : inst->io.ports()) {
      if (!p.is_input || connected.count(inst->name + "." + p.name)) continue;
      if (p.required)
        throw ConfigError(inst->loc, "required input '" + inst->name + "." + p.name + "' (" +
                                         p.type->name + ") is not connected");
      void* def = p.type->create();
      g.owned.emplace_back(p.type, def);
      *p.input_slot = def;
      *p.input_connected = false;
    }

  // 4. Execution order: Kahn's algorithm, stable in declaration order; a cycle is an error.
  size_t n = insts.size();
  std::vector<int> indeg(n, 0);
  std::vector<std::vector<size_t>> succ(n);
  for (const auto& e : edges) {
    succ[e.from].push_back(e.to);
    ++indeg[e.to];
  }
  std::vector<size_t> order;
  std::vector<bool> done(n, false);
  while (order.size() < n) {
    size_t pick = n;
    for (size_t i = 0; i < n && pick == n; ++i)
      if (!done[i] && indeg[i] == 0) pick = i;
    if (pick == n) {
      // Every remaining node has a remaining predecessor: walk predecessors until one repeats;
      // the walk from its first visit is the cycle, backwards.
      size_t cur = 0;
      while (done[cur]) ++cur;
      std::vector<size_t> path;
      std::vector<const Edge*> via;  // via[i]: edge into path[i]
      std::vector<int> pos(n, -1);
      while (pos[cur] < 0) {
        pos[cur] = static_cast<int>(path.size());
        path.push_back(cur);
        const Edge* in = nullptr;
        for (const auto& e : edges)
          if (e.to == cur && !done[e.from]) {
            in = &e;
            break;
          }
        via.push_back(in);
        cur = in->from;
      }
      // In execution direction: cur -> path.back() -> ... -> path[pos[cur] + 1] -> cur. Report the
      // edge into cur and name the cycle from that edge's source.
      std::vector<size_t> cycle{cur};
      for (int i = static_cast<int>(path.size()) - 1; i > pos[cur]; --i) cycle.push_back(path[i]);
      std::rotate(cycle.begin(), cycle.end() - 1, cycle.end());
      std::string names;
      for (size_t k : cycle) names += insts[k]->name + " -> ";
      names += insts[cycle.front()]->name;
      const Edge* on_cycle = via[pos[cur]];
      throw ConfigError(on_cycle->spec->loc, "cycle without a delay: " + names +
                                                 " (mark one connection delay=\"1\")");
    }
    done[pick] = true;
    order.push_back(pick);
    for (size_t s : succ[pick]) --indeg[s];
  }
  for (size_t i : order) g.instances.push_back(std::move(insts[i]));

  // 5. Ports to log.
  if (spec.logs.empty()) {
    for (auto& inst : g.instances)
      for (const auto& p : inst->io.ports())
        if (!p.is_input && p.type->write)
          g.logged.push_back({inst->name + "." + p.name, p.type, p.output_value});
  } else {
    for (const auto& l : spec.logs) {
      Instance* inst = g.find(l.port.instance);
      if (!inst) throw ConfigError(l.loc, "<log>: unknown component '" + l.port.instance + "'");
      const PortSpec& p = find_port(*inst, l.port, false, l.loc);
      if (!p.type->write)
        throw ConfigError(l.loc, "<log>: port '" + l.port.str() + "' has type " + p.type->name +
                                     ", which cannot be logged");
      g.logged.push_back({l.port.str(), p.type, p.output_value});
    }
  }
  return g;
}

void configure_graph(Graph& graph) {
  for (auto& inst : graph.instances) {
    try {
      inst->component->configure();
    } catch (const ParamError& e) {
      auto it = inst->param_locs.find(e.param());
      SourceLoc at = it != inst->param_locs.end() ? it->second : inst->loc;
      throw ConfigError(at, "parameter '" + inst->name + "." + e.param() + "': " + e.what());
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      throw RunError("component '" + inst->name + "' (" + inst->type->name +
                     ") failed in configure: " + e.what());
    }
  }
  // A delayed input first reads its source's value as configured (shape and initial value).
  for (auto& d : graph.delays) d.type->copy(d.value, d.source);
}

}  // namespace wbc
