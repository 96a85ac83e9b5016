#include "wbc/parameter.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

namespace wbc {

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Double: return "double";
    case ParamKind::Int: return "int";
    case ParamKind::Bool: return "bool";
    case ParamKind::String: return "string";
    case ParamKind::Vector: return "vector";
    case ParamKind::Family: return "family";
  }
  return "?";
}

namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  std::string t = trim(text);
  if (t.empty()) return false;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') ++first;
  auto r = std::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last && std::isfinite(out);
}

std::string range_text(const ParamSpec& s) {
  std::ostringstream o;
  o << "[" << s.min << ", " << s.max << "]";
  return o.str();
}

std::string check_range(const ParamSpec& s, double v) {
  if (v < s.min || v > s.max) {
    std::ostringstream o;
    o << "value " << v << " is out of range " << range_text(s);
    if (!s.unit.empty()) o << " " << s.unit;
    return o.str();
  }
  return {};
}

}  // namespace

std::string assign_param(const ParamSpec& spec, const std::string& name, const std::string& text) {
  switch (spec.kind) {
    case ParamKind::Double: {
      double v;
      if (!parse_double(text, v)) return "expects a number, got '" + text + "'";
      if (auto e = check_range(spec, v); !e.empty()) return e;
      *static_cast<double*>(spec.target) = v;
      return {};
    }
    case ParamKind::Int: {
      std::string t = trim(text);
      long long v = 0;
      const char* first = t.data();
      const char* last = t.data() + t.size();
      if (first != last && *first == '+') ++first;
      auto r = std::from_chars(first, last, v);
      if (t.empty() || r.ec != std::errc() || r.ptr != last || v < INT32_MIN || v > INT32_MAX)
        return "expects an integer, got '" + text + "'";
      if (auto e = check_range(spec, static_cast<double>(v)); !e.empty()) return e;
      *static_cast<int*>(spec.target) = static_cast<int>(v);
      return {};
    }
    case ParamKind::Bool: {
      std::string t = trim(text);
      bool v;
      if (t == "true" || t == "1" || t == "on" || t == "yes") v = true;
      else if (t == "false" || t == "0" || t == "off" || t == "no") v = false;
      else return "expects true or false, got '" + text + "'";
      *static_cast<bool*>(spec.target) = v;
      return {};
    }
    case ParamKind::String: {
      if (!spec.choices.empty()) {
        bool ok = false;
        for (const auto& c : spec.choices) ok = ok || c == text;
        if (!ok) {
          std::string list;
          for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
          return "expects one of {" + list + "}, got '" + text + "'";
        }
      }
      *static_cast<std::string*>(spec.target) = text;
      return {};
    }
    case ParamKind::Vector: {
      std::vector<double> v;
      std::string t = trim(text);
      if (!t.empty()) {
        size_t start = 0;
        while (true) {
          size_t comma = t.find(',', start);
          std::string item = t.substr(start, comma == std::string::npos ? std::string::npos
                                                                        : comma - start);
          double x;
          if (!parse_double(item, x))
            return "expects comma-separated numbers, got '" + text + "'";
          if (auto e = check_range(spec, x); !e.empty()) return "element " + e;
          v.push_back(x);
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      }
      *static_cast<std::vector<double>*>(spec.target) = std::move(v);
      return {};
    }
    case ParamKind::Family: {
      auto& m = *static_cast<std::map<std::string, std::string>*>(spec.target);
      m[name.substr(spec.name.size())] = text;
      return {};
    }
  }
  return "unsupported parameter kind";
}

}  // namespace wbc
