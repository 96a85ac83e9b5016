#pragma once
// Finds the data files components name in parameters (robots, scenes): a path as given (absolute
// or relative to the working directory), else relative to the installed share/wbc next to the
// executable, else relative to the source tree the build came from.

#include <string>

namespace wbc {

// The resolved path, or an empty string when none exists.
std::string find_data_file(const std::string& path);
// Where find_data_file looks for a relative path, for error messages.
std::string data_search_text(const std::string& path);

}  // namespace wbc
