#pragma once
// One wording for XML parse errors in every file the project reads (graphs, scenes): tinyxml2's
// "XML_ERROR_MISMATCHED_ELEMENT" and its detail string become "malformed XML: mismatched element
// (detail)".

#include <string>

#include "wbc/error.hpp"

namespace wbc {

// error_name: XMLDocument::ErrorName(); error_str: XMLDocument::ErrorStr() (may be null).
std::string describe_xml_error(const char* error_name, const char* error_str);

// A number attribute of an XML file: its text must be a whole finite number within [min, max];
// else ConfigError at `at`: "WHAT expects a number, got 'TEXT'" or "WHAT = TEXT is out of range
// [MIN, MAX] UNIT" (WHAT e.g. "<step> x").
double xml_number(const SourceLoc& at, const std::string& what, const char* text, double min, double max,
                  const std::string& unit = "");

}  // namespace wbc
