#include "wbc/xml_error.hpp"

#include <cctype>
#include <charconv>
#include <cmath>

#include "wbc/summary.hpp"

namespace wbc {

std::string describe_xml_error(const char* error_name, const char* error_str) {
  std::string what = error_name ? error_name : "";
  if (what.rfind("XML_ERROR_", 0) == 0) what = what.substr(10);
  else if (what.rfind("XML_", 0) == 0) what = what.substr(4);
  for (char& ch : what) ch = ch == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  std::string detail = error_str ? error_str : "";
  if (auto p = detail.find(": "); p != std::string::npos) detail = detail.substr(p + 2);
  else detail.clear();
  if (what == "parsing" && detail.empty()) what = "unclosed element or unexpected end of file";
  return "malformed XML: " + what + (detail.empty() ? "" : " (" + detail + ")");
}

double xml_number(const SourceLoc& at, const std::string& what, const char* text, double min, double max,
                  const std::string& unit) {
  const std::string s(text ? text : "");
  double v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw ConfigError(at, what + " expects a number, got '" + s + "'");
  if (v < min || v > max)
    throw ConfigError(at, what + " = " + s + " is out of range [" + Summary::number(min) + ", " + Summary::number(max) +
                              "]" + (unit.empty() ? "" : " " + unit));
  return v;
}

}  // namespace wbc
