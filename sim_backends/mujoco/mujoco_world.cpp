#include "mujoco_world.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "wbc/error.hpp"

namespace wbc {

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string fmt3(const Eigen::Vector3d& v) { return fmt(v.x()) + " " + fmt(v.y()) + " " + fmt(v.z()); }

}  // namespace

mjModel* load_mujoco_world(const RobotDescription& robot, const Scene& scene, double timestep, double friction) {
  // World geoms are contype 1 / conaffinity 2 so they touch the robot (contype 2 / conaffinity 1)
  // and not each other; their solmix 0 leaves every robot-world contact the robot geom's solref and
  // solimp (MuJoCo would otherwise average them with the world geom's defaults).
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(robot.file.c_str()) != tinyxml2::XML_SUCCESS)
    throw ConfigError("robot file '" + robot.file + "': cannot read");
  tinyxml2::XMLElement* root = doc.RootElement();
  tinyxml2::XMLElement* option = root->FirstChildElement("option");
  if (!option) {
    option = doc.NewElement("option");
    root->InsertFirstChild(option);
  }
  option->SetAttribute("timestep", fmt(timestep).c_str());
  tinyxml2::XMLElement* world = root->FirstChildElement("worldbody");
  const std::string fr = fmt(friction) + " 0.005 0.0001";
  auto add_geom = [&](const std::string& name, const char* type, const std::string& size,
                      const std::string& pos, const std::string& quat) {
    tinyxml2::XMLElement* g = doc.NewElement("geom");
    g->SetAttribute("name", name.c_str());
    g->SetAttribute("type", type);
    g->SetAttribute("size", size.c_str());
    g->SetAttribute("pos", pos.c_str());
    g->SetAttribute("quat", quat.c_str());
    g->SetAttribute("contype", 1);
    g->SetAttribute("conaffinity", 2);
    g->SetAttribute("condim", 3);
    g->SetAttribute("solmix", 0);
    g->SetAttribute("friction", fr.c_str());
    g->SetAttribute("rgba", "0.6 0.55 0.5 1");
    world->InsertFirstChild(g);
  };
  add_geom("ground", "plane", "0 0 1", "0 0 " + fmt(scene.ground_z), "1 0 0 0");
  for (const auto& b : scene.boxes) {
    BoxSolid solid = box_solid(b, scene.ground_z);
    Eigen::Quaterniond q(solid.rotation);
    add_geom("box_" + b.name, "box", fmt3(solid.half_size), fmt3(solid.centre),
             fmt(q.w()) + " " + fmt(q.x()) + " " + fmt(q.y()) + " " + fmt(q.z()));
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);

  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* fname = "wbc_world.xml";
  const int size = printer.CStrSize() - 1;
  if (mj_makeEmptyFileVFS(vfs.get(), fname, size) != 0) throw RunError("MuJoCo VFS: cannot create file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), fname)], printer.CStr(), size);
  char err[1024] = {0};
  mjModel* m = mj_loadXML(fname, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m) throw ConfigError("MuJoCo cannot build the world of robot '" + robot.file + "' and scene '" +
                            scene.file + "': " + err);
  return m;
}

}  // namespace wbc
