#pragma once
// A component's parameter as declared: name, type, default, unit, allowed range or choices.
// Values arrive as text (graph XML, --set) and are parsed and checked once, before anything runs.

#include <exception>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace wbc {

enum class ParamKind { Double, Int, Bool, String, Vector, Family };

const char* to_string(ParamKind kind);

struct ParamSpec {
  std::string name;       // for a Family: the prefix, ending in '.'
  ParamKind kind = ParamKind::Double;
  std::string default_text;
  std::string unit;
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // String only; empty = any
  void* target = nullptr;            // the component member that receives the value
};

// Parses text into spec.target. Returns an empty string on success, else what is wrong
// (e.g. "expects a number, got 'abc'"), leaving the target unchanged.
std::string assign_param(const ParamSpec& spec, const std::string& name, const std::string& text);

// Thrown by a component's configure() when a combination of parameters, or a Family member, is
// invalid; the host reports it at the file:line where that parameter was set (exit 2).
class ParamError : public std::exception {
 public:
  ParamError(std::string param, std::string message)
      : param_(std::move(param)), message_(std::move(message)) {}
  const std::string& param() const { return param_; }
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string param_, message_;
};

}  // namespace wbc
