#pragma once
// Errors the host reports on one line. A SourceLoc names where a graph value came from: a graph
// file and line, or a command-line option.

#include <stdexcept>
#include <string>

namespace wbc {

struct SourceLoc {
  std::string file;  // graph file, or empty when the value came from the command line
  int line = 0;
  std::string option;  // the command-line option, e.g. "--set a.b=1", when file is empty
  std::string str() const {
    if (!file.empty()) return file + ":" + std::to_string(line);
    return option.empty() ? std::string("<builtin>") : option;
  }
};

// Invalid graph, parameter, plugin or command line: exit 2, nothing runs.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const SourceLoc& loc, const std::string& msg)
      : std::runtime_error(loc.str() + ": " + msg), loc_(loc) {}
  explicit ConfigError(const std::string& msg) : std::runtime_error(msg) {}
  const SourceLoc& loc() const { return loc_; }

 private:
  SourceLoc loc_;
};

// A failure while running (a component threw): exit 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wbc
