#include "wbc/interface.hpp"

#include <cmath>

#include "wbc/summary.hpp"

namespace wbc {

namespace {
std::string num(double v) { return Summary::number(v); }
}  // namespace

Interface::PortBuilder Interface::add_port(PortSpec s) {
  ports_.push_back(std::move(s));
  return PortBuilder(*this, ports_.size() - 1);
}

Interface::ParamBuilder Interface::add_param(ParamSpec s) {
  params_.push_back(std::move(s));
  return ParamBuilder(*this, params_.size() - 1);
}

Interface::ParamBuilder Interface::param(const char* name, double& m, double d) {
  m = d;
  return add_param({name, ParamKind::Double, num(d), "", "", -INFINITY, INFINITY, {}, &m});
}
Interface::ParamBuilder Interface::param(const char* name, int& m, int d) {
  m = d;
  return add_param({name, ParamKind::Int, std::to_string(d), "", "", -INFINITY, INFINITY, {}, &m});
}
Interface::ParamBuilder Interface::param(const char* name, bool& m, bool d) {
  m = d;
  return add_param({name, ParamKind::Bool, d ? "true" : "false", "", "", -INFINITY, INFINITY, {},
                    &m});
}
Interface::ParamBuilder Interface::param(const char* name, std::string& m, const std::string& d) {
  m = d;
  return add_param({name, ParamKind::String, d, "", "", -INFINITY, INFINITY, {}, &m});
}
Interface::ParamBuilder Interface::param(const char* name, std::vector<double>& m,
                                         const std::vector<double>& d) {
  m = d;
  std::string text;
  for (double x : d) text += (text.empty() ? "" : ",") + num(x);
  return add_param({name, ParamKind::Vector, text, "", "", -INFINITY, INFINITY, {}, &m});
}
Interface::ParamBuilder Interface::param_family(const char* prefix,
                                                std::map<std::string, std::string>& m) {
  m.clear();
  std::string p = prefix;
  if (p.empty() || p.back() != '.') p += '.';
  return add_param({p, ParamKind::Family, "", "", "", -INFINITY, INFINITY, {}, &m});
}

const PortSpec* Interface::find_port(const std::string& name) const {
  for (const auto& p : ports_)
    if (p.name == name) return &p;
  return nullptr;
}

const ParamSpec* Interface::find_param(const std::string& name) const {
  for (const auto& p : params_)
    if (p.kind != ParamKind::Family && p.name == name) return &p;
  for (const auto& p : params_)
    if (p.kind == ParamKind::Family && name.size() > p.name.size() &&
        name.compare(0, p.name.size(), p.name) == 0)
      return &p;
  return nullptr;
}

}  // namespace wbc
