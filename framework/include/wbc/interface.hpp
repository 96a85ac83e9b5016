#pragma once
// What a component declares in Component::declare(): its ports and parameters, each bound to a
// member. The framework reads this to validate a graph, wire ports and set parameters; a
// component never looks up its peers itself (as in ros2_control's command/state interfaces).

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbc/parameter.hpp"
#include "wbc/port_type.hpp"
#include "wbc/ports.hpp"

namespace wbc {

struct PortSpec {
  std::string name;
  const PortType* type = nullptr;
  bool is_input = false;
  bool required = true;  // inputs only
  std::string doc;
  void* output_value = nullptr;        // outputs: the value the component writes
  const void** input_slot = nullptr;   // inputs: where the framework stores the source address
  bool* input_connected = nullptr;
  bool early = false;  // inputs only: read by the component's early_update() (Component)
};

class Interface {
 public:
  class PortBuilder {
   public:
    PortBuilder& doc(const char* text) { spec().doc = text; return *this; }
    // An optional input may stay unconnected; it then reads a default-constructed value.
    PortBuilder& optional() { spec().required = false; return *this; }
    // The component's early_update() reads this input (and only early inputs): the executor runs
    // it once every early input's producer has updated in the tick.
    PortBuilder& early() {
      if (!spec().is_input) throw std::logic_error("port '" + spec().name + "': early() is for inputs");
      spec().early = true;
      return *this;
    }

   private:
    friend class Interface;
    PortBuilder(Interface& i, size_t k) : io_(i), k_(k) {}
    PortSpec& spec() { return io_.ports_[k_]; }
    Interface& io_;
    size_t k_;
  };

  class ParamBuilder {
   public:
    ParamBuilder& unit(const char* u) { spec().unit = u; return *this; }
    ParamBuilder& doc(const char* text) { spec().doc = text; return *this; }
    ParamBuilder& range(double lo, double hi) { spec().min = lo; spec().max = hi; return *this; }
    ParamBuilder& min(double lo) { spec().min = lo; return *this; }
    ParamBuilder& choices(std::vector<std::string> c) { spec().choices = std::move(c); return *this; }

   private:
    friend class Interface;
    ParamBuilder(Interface& i, size_t k) : io_(i), k_(k) {}
    ParamSpec& spec() { return io_.params_[k_]; }
    Interface& io_;
    size_t k_;
  };

  template <class T>
  PortBuilder input(const char* name, Input<T>& in) {
    PortSpec s;
    s.name = name;
    s.type = port_type<T>();
    s.is_input = true;
    s.input_slot = &in.value_;
    s.input_connected = &in.connected_;
    return add_port(std::move(s));
  }
  template <class T>
  PortBuilder output(const char* name, Output<T>& out) {
    PortSpec s;
    s.name = name;
    s.type = port_type<T>();
    s.output_value = &out.value_;
    return add_port(std::move(s));
  }

  // Each sets the member to its default now; the graph's value, if any, replaces it before
  // configure().
  ParamBuilder param(const char* name, double& member, double default_value);
  ParamBuilder param(const char* name, int& member, int default_value);
  ParamBuilder param(const char* name, bool& member, bool default_value);
  ParamBuilder param(const char* name, std::string& member, const std::string& default_value);
  ParamBuilder param(const char* name, std::vector<double>& member,
                     const std::vector<double>& default_value);
  // A family of free-form parameters "prefix.anything", collected as text for the component to
  // check in configure() (throwing ParamError), for names only known from other inputs (a scene's
  // box names, say).
  ParamBuilder param_family(const char* prefix, std::map<std::string, std::string>& member);

  void doc(const char* text) { doc_ = text; }
  // Marks the component as the plant (a simulator or robot driver): its time does not count in
  // the controller's tick time (summary key control_tick_us).
  void plant() { plant_ = true; }
  bool is_plant() const { return plant_; }

  const std::vector<PortSpec>& ports() const { return ports_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  const std::string& doc() const { return doc_; }
  const PortSpec* find_port(const std::string& name) const;
  // The spec that accepts a parameter name: exact match, or a family whose prefix it starts with.
  const ParamSpec* find_param(const std::string& name) const;

 private:
  PortBuilder add_port(PortSpec s);
  ParamBuilder add_param(ParamSpec s);
  std::vector<PortSpec> ports_;
  std::vector<ParamSpec> params_;
  std::string doc_;
  bool plant_ = false;
};

}  // namespace wbc
