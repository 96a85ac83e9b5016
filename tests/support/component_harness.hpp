#pragma once
// One plugin component driven by hand in a test: created from the real plugins, its inputs wired
// to values the test owns, its outputs read back, ticked at its period. No graph, no executor.

#include <cstdint>
#include <memory>
#include <string>

#include "loader/plugin_loader.hpp"
#include "wbc/component.hpp"
#include "wbc/parameter.hpp"

namespace wbc::test {

class ComponentHarness {
 public:
  ComponentHarness(const char* type, const std::string& plugin_dir, double period = 1e-3) : period_(period) {
    loader_ = std::make_unique<PluginLoader>(reg_);
    loader_->load_dir(plugin_dir, true);
    component = reg_.create(*reg_.find(type));
    component->declare(io);
    set_component_period(*component, period);
  }
  // Sets parameter `name` from its text as --set would; returns the error, "" when accepted.
  std::string set(const std::string& name, const std::string& value) {
    return assign_param(*io.find_param(name), name, value);
  }
  // The same from "NAME=VALUE".
  std::string set(const std::string& name_eq_value) {
    const auto eq = name_eq_value.find('=');
    return set(name_eq_value.substr(0, eq), name_eq_value.substr(eq + 1));
  }
  // Points input `port` at `value` (which must outlive the harness).
  void wire(const char* port, const void* value) {
    const PortSpec* p = io.find_port(port);
    *p->input_slot = value;
    *p->input_connected = true;
  }
  template <class T>
  const T& output(const char* port) const {
    return *static_cast<const T*>(io.find_port(port)->output_value);
  }
  // Tick `index` (time index × period); tick() continues from the last index.
  void tick(std::uint64_t index) {
    const char* reason = nullptr;
    Tick t(&reason);
    t.index = index;
    t.time = static_cast<double>(index) * period_;
    t.dt = period_;
    component->early_update(t);  // as the executor: before every update, on the same thread
    component->update(t);
    next_ = index + 1;
  }
  void tick() { tick(next_); }

 private:
  TypeRegistry reg_;
  std::unique_ptr<PluginLoader> loader_;
  double period_;
  std::uint64_t next_ = 0;

 public:
  ComponentPtr component{nullptr, nullptr};
  Interface io;
};

}  // namespace wbc::test
