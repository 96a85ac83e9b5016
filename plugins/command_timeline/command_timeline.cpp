#include "command_timeline.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wbc/data_path.hpp"
#include "wbc/error.hpp"
#include "wbc/xml_error.hpp"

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
  tinyxml2::XMLDocument doc;
  try {
    if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
      throw ConfigError(SourceLoc{path, std::max(1, doc.ErrorLineNum()), ""},
                        describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root || std::string(root->Name()) != "commands")
      throw ConfigError(SourceLoc{path, root ? root->GetLineNum() : 1, ""}, "root element must be <commands>");
    entries_.clear();
    for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const SourceLoc at{path, e->GetLineNum(), ""};
      const std::string name = e->Name();
      if (name != "walk" && name != "stop") throw ConfigError(at, "unknown element <" + name + "> (allowed: walk, stop)");
      Entry en;
      en.command.walk = name == "walk";
      bool has_t = false, has_end = false;
      for (auto* a = e->FirstAttribute(); a; a = a->Next()) {
        const std::string attr = a->Name();
        if (attr == "t") {
          en.t = xml_number(at, "<" + name + "> t", a->Value(), 0, 1e6);
          has_t = true;
        } else if (name == "walk" && attr == "vx") {
          en.command.vx = xml_number(at, "<walk> vx", a->Value(), -5, 5);
        } else if (name == "walk" && attr == "vy") {
          en.command.vy = xml_number(at, "<walk> vy", a->Value(), -5, 5);
        } else if (name == "walk" && attr == "yaw_rate_deg") {
          en.command.yaw_rate = xml_number(at, "<walk> yaw_rate_deg", a->Value(), -360, 360) * std::numbers::pi / 180.0;
        } else if (name == "stop" && attr == "end") {
          const std::string v = a->Value();
          if (v != "true" && v != "false") throw ConfigError(at, "<stop> end must be true or false, got '" + v + "'");
          en.command.end_run = v == "true";
          has_end = true;
        } else {
          throw ConfigError(at, "<" + name + "> has no attribute '" + attr + "' (attributes: " +
                                    (name == "walk" ? "t, vx, vy, yaw_rate_deg" : "t, end") + ")");
        }
      }
      if (!has_t) throw ConfigError(at, "<" + name + "> needs attribute 't'");
      if (!entries_.empty() && en.t <= entries_.back().t)
        throw ConfigError(at, "<" + name + "> t = " + Summary::number(en.t) + " s is not after the entry before (" +
                                  Summary::number(entries_.back().t) + " s)");
      en.end_given = has_end;
      entries_.push_back(en);
    }
    if (entries_.empty()) throw ConfigError(SourceLoc{path, root->GetLineNum(), ""}, "<commands> has no <walk> or <stop>");
    // The last stop ends the run unless it says otherwise.
    Entry& last = entries_.back();
    if (!last.command.walk && !last.end_given) last.command.end_run = true;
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
