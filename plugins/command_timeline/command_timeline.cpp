#include "command_timeline.hpp"

#include "wbc/data_path.hpp"
#include "wbc/error.hpp"

namespace wbc::plugins {

void CommandTimeline::declare(Interface& io) {
  io.doc("Walking commands from a timeline file, for a planner that makes its footsteps online");
  io.output("command", out_).doc("the walking command in force");
  io.param("file", file_, "configs/commands/tour.xml").doc("command timeline (configs/commands/*.xml)");
}

void CommandTimeline::configure() {
  const std::string path = find_data_file(file_);
  if (path.empty())
    throw ParamError("file", "command file '" + file_ + "' not found (looked in " + data_search_text(file_) + ")");
  try {
    entries_ = load_command_file(path);
  } catch (const ConfigError& e) {
    throw ParamError("file", e.what());
  }
}

void CommandTimeline::start() {
  // In force before the first tick, for a planner that samples the command when it starts.
  next_ = 0;
  *out_ = WalkCommand{};
  while (next_ < entries_.size() && entries_[next_].t <= 0) *out_ = entries_[next_++].command;
}

void CommandTimeline::update(const Tick& tick) {
  while (next_ < entries_.size() && entries_[next_].t <= tick.time + 1e-9) *out_ = entries_[next_++].command;
}

void CommandTimeline::summarize(Summary& s) const {
  s.set("commands", static_cast<long long>(entries_.size()));
  s.set("commands_played", static_cast<long long>(next_));
}

}  // namespace wbc::plugins
