#include "wbc/xml_error.hpp"

#include <cctype>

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

}  // namespace wbc
