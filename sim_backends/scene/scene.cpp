#include "wbc/sim/scene.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "wbc/data_path.hpp"
#include "wbc/error.hpp"
#include "wbc/parameter.hpp"
#include "wbc/xml_error.hpp"

namespace wbc {

SceneBox* Scene::find(const std::string& name) {
  for (auto& b : boxes)
    if (b.name == name) return &b;
  return nullptr;
}

BoxSolid box_solid(const SceneBox& b, double ground_z) {
  const double deg = std::numbers::pi / 180.0;
  Eigen::Matrix3d R = (Eigen::AngleAxisd(b.tilt_y_deg * deg, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(b.tilt_x_deg * deg, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  const double hz = 0.5 * (kBoxDepth + std::max(0.0, -ground_z));
  Eigen::Vector3d top(b.x, b.y, b.height);
  return {top - R * Eigen::Vector3d(0, 0, hz), Eigen::Vector3d(0.5 * b.size_x, 0.5 * b.size_y, hz), R};
}

namespace {

constexpr double kGroundMin = -0.3, kGroundMax = 0.0;

std::string parse_number(const std::string& what, const std::string& text, double min, double max, double& out) {
  double v = 0;
  auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v))
    return what + " expects a number, got '" + text + "'";
  if (v < min || v > max)
    return what + " = " + text + " is out of range [" + std::to_string(min).substr(0, 6) + ", " +
           std::to_string(max).substr(0, 6) + "]" + (min > 0 ? " (sizes must be positive)" : "");
  out = v;
  return {};
}

struct Attr {
  const char* name;
  double SceneBox::*field;
  double min, max;
};
const Attr kAttrs[] = {
    {"x", &SceneBox::x, -1e3, 1e3},
    {"y", &SceneBox::y, -1e3, 1e3},
    {"height", &SceneBox::height, -0.3, 1.0},
    {"size_x", &SceneBox::size_x, 1e-3, 100},
    {"size_y", &SceneBox::size_y, 1e-3, 100},
    {"tilt_x_deg", &SceneBox::tilt_x_deg, -60, 60},
    {"tilt_y_deg", &SceneBox::tilt_y_deg, -60, 60},
};

std::string set_attr(SceneBox& box, const std::string& attr, const std::string& text) {
  for (const auto& a : kAttrs) {
    if (attr != a.name) continue;
    return parse_number("box '" + box.name + "' " + attr, text, a.min, a.max, box.*a.field);
  }
  std::string list;
  for (const auto& a : kAttrs) list += (list.empty() ? "" : ", ") + std::string(a.name);
  return "box '" + box.name + "' has no attribute '" + attr + "' (attributes: " + list + ")";
}

}  // namespace

std::string set_box_attribute(Scene& scene, const std::string& box_attr, const std::string& value) {
  if (box_attr == "ground_z") return parse_number("scene ground_z", value, kGroundMin, kGroundMax, scene.ground_z);
  size_t dot = box_attr.find('.');
  if (dot == std::string::npos) return "expects scene.BOX.ATTRIBUTE or scene.ground_z";
  std::string name = box_attr.substr(0, dot);
  SceneBox* b = scene.find(name);
  if (!b) {
    std::string list;
    for (const auto& x : scene.boxes) list += (list.empty() ? "" : ", ") + x.name;
    return "scene " + scene.file + " has no box '" + name + "' (boxes: " + (list.empty() ? "none" : list) + ")";
  }
  return set_attr(*b, box_attr.substr(dot + 1), value);
}

Scene load_scene(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    if (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
        doc.ErrorID() == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
      throw ConfigError("scene file '" + path + "' not found");
    throw ConfigError(SourceLoc{path, std::max(1, doc.ErrorLineNum()), ""},
                      describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
  }
  Scene s;
  s.file = path;
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) throw ConfigError(SourceLoc{path, 1, ""}, "no root element (expected <scene>)");
  if (std::string(root->Name()) != "scene")
    throw ConfigError(SourceLoc{path, root->GetLineNum(), ""}, "root element must be <scene>");
  for (auto* a = root->FirstAttribute(); a; a = a->Next()) {
    SourceLoc at{path, root->GetLineNum(), ""};
    if (std::string(a->Name()) != "ground_z")
      throw ConfigError(at, "unknown attribute '" + std::string(a->Name()) + "' on <scene> (allowed: ground_z)");
    std::string err = parse_number("scene ground_z", a->Value(), kGroundMin, kGroundMax, s.ground_z);
    if (!err.empty()) throw ConfigError(at, err);
  }
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    SourceLoc at{path, e->GetLineNum(), ""};
    if (std::string(e->Name()) != "box")
      throw ConfigError(at, "unknown element <" + std::string(e->Name()) + "> (allowed: box)");
    SceneBox b;
    b.line = e->GetLineNum();
    const char* name = e->Attribute("name");
    if (!name || !*name) throw ConfigError(at, "<box> needs attribute 'name'");
    b.name = name;
    if (b.name.find('.') != std::string::npos) throw ConfigError(at, "box name '" + b.name + "' must not contain '.'");
    if (s.find(b.name)) throw ConfigError(at, "duplicate box name '" + b.name + "'");
    for (auto* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::string(a->Name()) == "name") continue;
      std::string err = set_attr(b, a->Name(), a->Value());
      if (!err.empty()) throw ConfigError(at, err);
    }
    s.boxes.push_back(b);
  }
  return s;
}

Scene load_scene_parameter(const std::string& file, const std::map<std::string, std::string>& overrides) {
  const std::string path = find_data_file(file);
  if (path.empty())
    throw ParamError("scene", "scene file '" + file + "' not found (looked in " + data_search_text(file) + ")");
  Scene scene;
  try {
    scene = load_scene(path);
  } catch (const ConfigError& e) {
    throw ParamError("scene", e.what());
  }
  for (const auto& [name, value] : overrides) {
    const std::string err = set_box_attribute(scene, name, value);
    if (!err.empty()) throw ParamError("scene." + name, err);
  }
  return scene;
}

}  // namespace wbc
