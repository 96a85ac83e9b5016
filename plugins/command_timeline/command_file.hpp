#pragma once
// Walking-command timeline files (configs/commands/*.xml, see command_timeline.hpp for the
// format): the entries in time order. Every error is one line, "file:line: message".

#include <string>
#include <vector>

#include "wbc/types/references.hpp"

namespace wbc {

struct TimedCommand {
  double t = 0;         // s: in force from here until the next entry
  WalkCommand command;  // a stop's end_run as the file says (default: the last entry's true)
};

std::vector<TimedCommand> load_command_file(const std::string& path);

}  // namespace wbc
