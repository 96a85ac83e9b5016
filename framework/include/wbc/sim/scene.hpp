#pragma once
// A simulated scene: a flat ground plane (z = ground_z, 0 by default) plus named boxes (obstacles,
// platforms). Every backend builds the same scene from this description. A ground below 0 with
// platform boxes whose tops are at 0 makes a pit: a landing lower than planned.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace wbc {

struct SceneBox {
  std::string name;
  double x = 0, y = 0;           // centre of the top face, m
  double height = 0.04;          // world z of the top face centre, m (the ground is at ground_z)
  double size_x = 0.3, size_y = 0.3;  // top face, m
  double tilt_x_deg = 0, tilt_y_deg = 0;  // about the world x, then the world y axis
  int line = 0;                  // where the scene file defines it
};

struct Scene {
  std::string file;
  double ground_z = 0;           // world z of the ground plane, m
  std::vector<SceneBox> boxes;
  SceneBox* find(const std::string& name);
};

// A box as a solid: it reaches kBoxDepth (plus the ground's depth below 0) below its top face, so
// it stands on (in) the ground.
struct BoxSolid {
  Eigen::Vector3d centre;
  Eigen::Vector3d half_size;
  Eigen::Matrix3d rotation;
};
inline constexpr double kBoxDepth = 0.3;
BoxSolid box_solid(const SceneBox& box, double ground_z = 0);

// Reads a scene file:  <scene [ground_z=".."]> <box name="obstacle" x=".." y=".." height=".." size_x=".."
// size_y=".." tilt_x_deg=".." tilt_y_deg=".."/> ... </scene>. Throws ConfigError("file:line: ...")
// on malformed XML, unknown elements or attributes, non-numbers, negative sizes, duplicate names.
Scene load_scene(const std::string& path);
// Applies "BOX.attr" = value, or "ground_z" = value (the sim.scene.* parameters). Returns an error
// message, or an empty string.
std::string set_box_attribute(Scene& scene, const std::string& box_attr, const std::string& value);

// For components with `scene` and `scene.*` parameters (the Simulator, the Viewer): finds the file
// (wbc/data_path.hpp), loads it and applies the overrides; failures become a ParamError on that
// parameter.
Scene load_scene_parameter(const std::string& file, const std::map<std::string, std::string>& overrides);

}  // namespace wbc
