#include "footstep_file.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wbc/error.hpp"
#include "wbc/summary.hpp"
#include "wbc/xml_error.hpp"

namespace wbc {

namespace {

struct Attr {
  const char* name;
  double min, max;
  const char* unit;
};
constexpr Attr kAttrs[] = {{"x", -1e3, 1e3, "m"},        {"y", -1e3, 1e3, "m"},
                           {"z", -1, 5, "m"},            {"yaw_deg", -1e4, 1e4, "deg"},
                           {"step_time", 0.2, 5, "s"},   {"double_support_time", 0.01, 4, "s"}};

}  // namespace

std::vector<Footstep> load_footstep_file(const std::string& path, double default_step_time,
                                         double default_double_support_time) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    if (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND || doc.ErrorID() == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
      throw ConfigError("footstep file '" + path + "' not found");
    throw ConfigError(SourceLoc{path, std::max(1, doc.ErrorLineNum()), ""},
                      describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) throw ConfigError(SourceLoc{path, 1, ""}, "no root element (expected <footsteps>)");
  if (std::string(root->Name()) != "footsteps")
    throw ConfigError(SourceLoc{path, root->GetLineNum(), ""}, "root element must be <footsteps>");
  if (root->FirstAttribute())
    throw ConfigError(SourceLoc{path, root->GetLineNum(), ""},
                      "unknown attribute '" + std::string(root->FirstAttribute()->Name()) + "' on <footsteps>");
  std::vector<Footstep> plan;
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const SourceLoc at{path, e->GetLineNum(), ""};
    if (std::string(e->Name()) != "step") throw ConfigError(at, "unknown element <" + std::string(e->Name()) + "> (allowed: step)");
    Footstep f;
    f.line = e->GetLineNum();
    f.step_time = default_step_time;
    f.double_support_time = default_double_support_time;
    const char* foot = e->Attribute("foot");
    if (!foot) throw ConfigError(at, "<step> needs attribute 'foot' (left or right)");
    if (std::string(foot) != "left" && std::string(foot) != "right")
      throw ConfigError(at, "<step> foot must be left or right, got '" + std::string(foot) + "'");
    f.foot = std::string(foot) == "left" ? 0 : 1;
    bool has_x = false, has_y = false, has_ds = false;
    for (auto* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      if (name == "foot") continue;
      const Attr* spec = nullptr;
      for (const Attr& k : kAttrs)
        if (name == k.name) spec = &k;
      if (!spec) {
        std::string list = "foot";
        for (const Attr& k : kAttrs) list += std::string(", ") + k.name;
        throw ConfigError(at, "<step> has no attribute '" + name + "' (attributes: " + list + ")");
      }
      const double v = xml_number(at, std::string("<step> ") + spec->name, a->Value(), spec->min, spec->max, spec->unit);
      if (name == "x") f.pos.x() = v, has_x = true;
      else if (name == "y") f.pos.y() = v, has_y = true;
      else if (name == "z") f.pos.z() = v;
      else if (name == "yaw_deg") f.yaw = v * std::numbers::pi / 180.0;
      else if (name == "step_time") f.step_time = v;
      else f.double_support_time = v, has_ds = true;
    }
    if (!has_x || !has_y) throw ConfigError(at, std::string("<step> needs attribute '") + (has_x ? "y" : "x") + "'");
    if (f.double_support_time >= f.step_time)
      throw ConfigError(at, "<step> double_support_time (" + Summary::number(f.double_support_time) +
                                " s) must be shorter than its step_time (" + Summary::number(f.step_time) + " s)" +
                                (has_ds ? "" : " (double_support_time is the planner's)"));
    plan.push_back(f);
  }
  if (plan.empty()) throw ConfigError(SourceLoc{path, root->GetLineNum(), ""}, "<footsteps> has no <step>");
  return plan;
}

}  // namespace wbc
