#pragma once
// One wording for XML parse errors in every file the project reads (graphs, scenes): tinyxml2's
// "XML_ERROR_MISMATCHED_ELEMENT" and its detail string become "malformed XML: mismatched element
// (detail)".

#include <string>

namespace wbc {

// error_name: XMLDocument::ErrorName(); error_str: XMLDocument::ErrorStr() (may be null).
std::string describe_xml_error(const char* error_name, const char* error_str);

}  // namespace wbc
