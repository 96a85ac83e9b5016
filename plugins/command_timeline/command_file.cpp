#include "command_file.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <numbers>

#include "wbc/error.hpp"
#include "wbc/summary.hpp"
#include "wbc/xml_error.hpp"

namespace wbc {

std::vector<TimedCommand> load_command_file(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw ConfigError(SourceLoc{path, std::max(1, doc.ErrorLineNum()), ""}, describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "commands")
    throw ConfigError(SourceLoc{path, root ? root->GetLineNum() : 1, ""}, "root element must be <commands>");
  std::vector<TimedCommand> entries;
  bool last_end_given = false;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const SourceLoc at{path, e->GetLineNum(), ""};
    const std::string name = e->Name();
    if (name != "walk" && name != "stop") throw ConfigError(at, "unknown element <" + name + "> (allowed: walk, stop)");
    TimedCommand en;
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
    if (!entries.empty() && en.t <= entries.back().t)
      throw ConfigError(at, "<" + name + "> t = " + Summary::number(en.t) + " s is not after the entry before (" +
                                Summary::number(entries.back().t) + " s)");
    entries.push_back(en);
    last_end_given = has_end;
  }
  if (entries.empty()) throw ConfigError(SourceLoc{path, root->GetLineNum(), ""}, "<commands> has no <walk> or <stop>");
  // The last stop ends the run unless it says otherwise.
  if (!entries.back().command.walk && !last_end_given) entries.back().command.end_run = true;
  return entries;
}

}  // namespace wbc
