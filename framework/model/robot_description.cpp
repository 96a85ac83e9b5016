#include "wbc/model/robot_description.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <regex>

#include "wbc/error.hpp"
#include "wbc/xml_error.hpp"

namespace wbc {

int RobotDescription::body_id(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}
int RobotDescription::site_id(const std::string& name) const {
  for (size_t i = 0; i < sites.size(); ++i)
    if (sites[i].name == name) return static_cast<int>(i);
  return -1;
}
int RobotDescription::joint_id(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

const NumericDesc* RobotDescription::numeric(const std::string& name) const {
  for (const NumericDesc& n : numerics)
    if (n.name == name) return &n;
  return nullptr;
}

double RobotDescription::mass_above_ft_sensors() const {
  double below = 0;
  for (const auto& f : feet)
    for (size_t b = 0; b < bodies.size(); ++b) {
      int k = static_cast<int>(b);
      while (k > 0 && k != f.body) k = bodies[k].parent;
      if (k == f.body) below += bodies[b].mass;
    }
  return total_mass - below;
}

namespace {

// MuJoCo's message "XML Error: what\n\nElement 'geom', line 12, column 5" -> "file:12: what".
[[noreturn]] void throw_mujoco_error(const std::string& file, const std::string& msg) {
  std::smatch m;
  int line = 0;
  if (std::regex_search(msg, m, std::regex("line ([0-9]+)"))) line = std::stoi(m[1]);
  std::string first = msg.substr(0, msg.find('\n'));
  for (const char* prefix : {"XML Error: ", "Error: "})
    if (first.rfind(prefix, 0) == 0) first = first.substr(std::string(prefix).size());
  std::string elem;
  if (std::regex_search(msg, m, std::regex("Element (name )?'([^']*)'"))) elem = m[2];
  std::string text = "MuJoCo: " + first + (elem.empty() ? "" : " (element '" + elem + "')");
  if (line > 0) throw ConfigError(SourceLoc{file, line, ""}, text);
  throw ConfigError("robot file '" + file + "': " + text);
}

Eigen::Vector3d v3(const mjtNum* p) { return {p[0], p[1], p[2]}; }

// A body's mass and principal moments of inertia as physics allows them: finite, the mass ≥ 0
// (0 only with no inertia: a massless link), the moments > 0 with a mass and satisfying the
// triangle inequality (each at most the sum of the other two), the CoM finite.
template <class Fail>
void check_inertia(const std::string& body, double mass, const Eigen::Vector3d& I, const Eigen::Vector3d& com, Fail fail) {
  auto num = [](double v) { return std::to_string(v); };
  if (!std::isfinite(mass) || mass < 0) fail("body '" + body + "': mass " + num(mass) + " (must be finite and >= 0)");
  if (!I.allFinite() || !com.allFinite()) fail("body '" + body + "': non-finite inertia or centre of mass");
  if (mass == 0) {
    if (I.cwiseAbs().maxCoeff() > 0) fail("body '" + body + "': inertia without mass");
    return;
  }
  if (I.minCoeff() <= 0) fail("body '" + body + "': principal inertia " + num(I.minCoeff()) + " (must be > 0)");
  const double tol = 1e-12 * I.sum();
  for (int a = 0; a < 3; ++a)
    if (I[a] > I[(a + 1) % 3] + I[(a + 2) % 3] + tol)
      fail("body '" + body + "': principal inertia " + num(I[a]) + " exceeds the sum of the other two (" +
           num(I[(a + 1) % 3]) + " + " + num(I[(a + 2) % 3]) + "): no physical body has it");
}
Eigen::Quaterniond q4(const mjtNum* p) { return Eigen::Quaterniond(p[0], p[1], p[2], p[3]); }

}  // namespace

// MuJoCo's warnings while it compiles a robot file, caught instead of printed: a NaN in the file is
// only a warning to MuJoCo (it reads the value as 0), a defect to us.
thread_local std::string* t_load_warnings = nullptr;
extern "C" void collect_load_warning(const char* msg) {
  if (t_load_warnings) *t_load_warnings += std::string(msg) + "\n";
  else std::fprintf(stderr, "MuJoCo warning: %s\n", msg);
}

RobotDescription load_robot_description(const std::string& path) {
  {
    // The XML itself first: MuJoCo reports a truncated or malformed file as "XML parse error 15:"
    // with no line.
    tinyxml2::XMLDocument doc;
    const tinyxml2::XMLError rc = doc.LoadFile(path.c_str());
    if (rc != tinyxml2::XML_SUCCESS && rc != tinyxml2::XML_ERROR_FILE_NOT_FOUND &&
        rc != tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
      throw ConfigError(SourceLoc{path, std::max(1, doc.ErrorLineNum()), ""}, describe_xml_error(doc.ErrorName(), doc.ErrorStr()));
  }
  char err[1024] = {0};
  std::string warnings;
  t_load_warnings = &warnings;
  void (*previous)(const char*) = mju_user_warning;
  mju_user_warning = collect_load_warning;
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML(path.c_str(), nullptr, err, sizeof err),
                                                 mj_deleteModel);
  mju_user_warning = previous;
  t_load_warnings = nullptr;
  if (!m) throw_mujoco_error(path, err);
  auto fail = [&](const std::string& what) -> void {
    throw ConfigError("robot file '" + path + "': " + what);
  };
  if (warnings.find("NaN") != std::string::npos) fail("contains a NaN (MuJoCo: " + warnings.substr(0, warnings.find('\n')) + ")");

  RobotDescription r;
  r.file = path;
  r.nq = m->nq;
  r.nv = m->nv;
  r.timestep = m->opt.timestep;
  r.gravity = v3(m->opt.gravity);
  for (int n = 0; n < m->nnumeric; ++n) {
    const char* name = mj_id2name(m.get(), mjOBJ_NUMERIC, n);
    const mjtNum* data = m->numeric_data + m->numeric_adr[n];
    r.numerics.push_back({name ? name : "", std::vector<double>(data, data + m->numeric_size[n])});
  }
  r.bodies.resize(m->nbody);
  for (int b = 0; b < m->nbody; ++b) {
    BodyDesc& d = r.bodies[b];
    const char* name = mj_id2name(m.get(), mjOBJ_BODY, b);
    d.name = name ? name : "body" + std::to_string(b);
    d.parent = b == 0 ? -1 : m->body_parentid[b];
    d.pos = v3(m->body_pos + 3 * b);
    d.quat = q4(m->body_quat + 4 * b);
    d.mass = m->body_mass[b];
    d.com = v3(m->body_ipos + 3 * b);
    Eigen::Matrix3d rot = q4(m->body_iquat + 4 * b).toRotationMatrix();
    d.inertia = rot * v3(m->body_inertia + 3 * b).asDiagonal() * rot.transpose();
    if (b > 0) check_inertia(d.name, d.mass, v3(m->body_inertia + 3 * b), v3(m->body_ipos + 3 * b), fail);
    r.total_mass += d.mass;
    if (m->body_jntnum[b] > 1) fail("body '" + d.name + "' has more than one joint");
    if (m->body_jntnum[b] == 1) {
      int j = m->body_jntadr[b];
      const char* jn = mj_id2name(m.get(), mjOBJ_JOINT, j);
      if (m->jnt_type[j] == mjJNT_FREE) {
        if (m->body_parentid[b] != 0) fail("free joint of body '" + d.name + "' is not at the root");
        d.joint = JointKind::Free;
      } else if (m->jnt_type[j] == mjJNT_HINGE) {
        d.joint = JointKind::Hinge;
        JointDesc jd;
        jd.name = jn ? jn : "joint" + std::to_string(j);
        jd.body = b;
        jd.axis = v3(m->jnt_axis + 3 * j);
        jd.anchor = v3(m->jnt_pos + 3 * j);
        jd.qadr = m->jnt_qposadr[j];
        jd.vadr = m->jnt_dofadr[j];
        jd.qpos0 = m->qpos0[jd.qadr];
        jd.lower = m->jnt_limited[j] ? m->jnt_range[2 * j] : -INFINITY;
        jd.upper = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : INFINITY;
        jd.armature = m->dof_armature[jd.vadr];
        jd.damping = m->dof_damping[jd.vadr];
        d.joint_index = static_cast<int>(r.joints.size());
        r.joints.push_back(jd);
      } else {
        fail("joint '" + std::string(jn ? jn : "?") + "' is neither free nor a hinge");
      }
    }
  }
  if (r.bodies.size() < 2 || r.bodies[1].joint != JointKind::Free)
    fail("the first body must be the floating base (a free joint)");

  // One motor per hinge, giving its torque limit.
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) fail("actuator #" + std::to_string(a) + " does not drive a joint");
    int j = m->actuator_trnid[2 * a];
    int body = m->jnt_bodyid[j];
    int ji = r.bodies[body].joint_index;
    if (ji < 0) fail("actuator #" + std::to_string(a) + " drives a non-hinge joint");
    double gear = m->actuator_gear[6 * a];
    double lim = m->actuator_ctrllimited[a]
                     ? std::fmax(std::fabs(m->actuator_ctrlrange[2 * a]), std::fabs(m->actuator_ctrlrange[2 * a + 1]))
                     : INFINITY;
    if (m->actuator_forcelimited[a])
      lim = std::fmin(lim, std::fmax(std::fabs(m->actuator_forcerange[2 * a]), std::fabs(m->actuator_forcerange[2 * a + 1])));
    r.joints[ji].effort_limit = std::fabs(gear) * lim;
  }
  for (const auto& j : r.joints)
    if (!(j.effort_limit > 0) || !std::isfinite(j.effort_limit))
      fail("joint '" + j.name + "' needs a motor with a finite ctrlrange (its torque limit)");

  for (int s = 0; s < m->nsite; ++s) {
    const char* name = mj_id2name(m.get(), mjOBJ_SITE, s);
    r.sites.push_back({name ? name : "site" + std::to_string(s), m->site_bodyid[s],
                       v3(m->site_pos + 3 * s), q4(m->site_quat + 4 * s)});
  }
  for (int g = 0; g < m->ngeom; ++g) {
    GeomDesc gd;
    const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
    gd.name = name ? name : "";
    gd.body = m->geom_bodyid[g];
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE: gd.type = GeomDesc::Type::Plane; break;
      case mjGEOM_SPHERE: gd.type = GeomDesc::Type::Sphere; break;
      case mjGEOM_CAPSULE: gd.type = GeomDesc::Type::Capsule; break;
      case mjGEOM_CYLINDER: gd.type = GeomDesc::Type::Cylinder; break;
      case mjGEOM_BOX: gd.type = GeomDesc::Type::Box; break;
      default: gd.type = GeomDesc::Type::Other;
    }
    gd.size = v3(m->geom_size + 3 * g);
    gd.pos = v3(m->geom_pos + 3 * g);
    gd.quat = q4(m->geom_quat + 4 * g);
    gd.collides = m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
    gd.friction = m->geom_friction[3 * g];
    r.geoms.push_back(gd);
  }

  // Feet: body <side>_foot, site <side>_ft with force and torque sensors, site <side>_sole,
  // 4 colliding spheres (the sole corners).
  const char* sides[2] = {"left", "right"};
  for (int k = 0; k < 2; ++k) {
    FootDesc& f = r.feet[k];
    std::string s = sides[k];
    f.side = s;
    f.body = r.body_id(s + "_foot");
    if (f.body < 0) fail("missing foot body '" + s + "_foot'");
    f.ft_site = r.site_id(s + "_ft");
    if (f.ft_site < 0 || r.sites[f.ft_site].body != f.body)
      fail("missing F/T site '" + s + "_ft' on body '" + s + "_foot'");
    f.sole_site = r.site_id(s + "_sole");
    if (f.sole_site < 0) fail("missing sole site '" + s + "_sole'");
    bool has_force = false, has_torque = false;
    for (int n = 0; n < m->nsensor; ++n) {
      if (m->sensor_objtype[n] != mjOBJ_SITE || m->sensor_objid[n] != f.ft_site) continue;
      has_force = has_force || m->sensor_type[n] == mjSENS_FORCE;
      has_torque = has_torque || m->sensor_type[n] == mjSENS_TORQUE;
    }
    if (!has_force || !has_torque)
      fail("missing F/T sensor: site '" + s + "_ft' needs a <force> and a <torque> sensor");
    for (const auto& g : r.geoms)
      if (g.body == f.body && g.collides && g.type == GeomDesc::Type::Sphere)
        f.contacts.push_back(g.pos - Eigen::Vector3d(0, 0, g.size.x()));
    if (f.contacts.size() != 4)
      fail("foot '" + s + "_foot' needs 4 colliding sole-corner spheres, has " +
           std::to_string(f.contacts.size()));
  }

  int key = mj_name2id(m.get(), mjOBJ_KEY, "stand");
  if (key < 0) fail("missing keyframe 'stand'");
  r.q_stand = Eigen::Map<const Eigen::VectorXd>(m->key_qpos + key * m->nq, m->nq);
  return r;
}

}  // namespace wbc

#include "wbc/data_path.hpp"
#include "wbc/parameter.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc {

RobotDescription load_robot_parameter(const std::string& file, const char* param) {
  const std::string path = find_data_file(file);
  if (path.empty())
    throw ParamError(param, "robot file '" + file + "' not found (looked in " + data_search_text(file) + ")");
  try {
    return load_robot_description(path);
  } catch (const ConfigError& e) {
    throw ParamError(param, e.what());
  }
}

void check_state_joints(const RobotDescription& robot, const RobotState& s, const char* param) {
  if (s.nj != static_cast<int>(robot.joints.size()))
    throw ParamError(param, "robot has " + std::to_string(robot.joints.size()) + " joints, the state " +
                                std::to_string(s.nj));
}

std::array<int, 2> limited_joint_pair(const RobotDescription& robot, const std::string& names, const char* param) {
  const auto comma = names.find(',');
  const std::string name[2] = {names.substr(0, comma), comma == std::string::npos ? "" : names.substr(comma + 1)};
  std::array<int, 2> joint{};
  for (int k = 0; k < 2; ++k) {
    joint[k] = robot.joint_id(name[k]);
    if (joint[k] < 0 || !std::isfinite(robot.joints[joint[k]].lower))
      throw ParamError(param, "'" + name[k] + "' is not a joint of the robot with a lower limit (expected LEFT,RIGHT)");
  }
  return joint;
}

void state_to_configuration(const RobotDescription& robot, const RobotState& s, Eigen::Ref<Eigen::VectorXd> q,
                            Eigen::VectorXd* v) {
  for (int i = 0; i < 3; ++i) q[i] = s.base_pos[i];
  for (int i = 0; i < 4; ++i) q[3 + i] = s.base_quat[i];
  for (int j = 0; j < s.nj; ++j) q[robot.joints[j].qadr] = s.q[j];
  if (!v) return;
  for (int i = 0; i < 3; ++i) {
    (*v)[i] = s.base_linvel[i];
    (*v)[3 + i] = s.base_angvel[i];
  }
  for (int j = 0; j < s.nj; ++j) (*v)[robot.joints[j].vadr] = s.qd[j];
}

void sole_footprint(const RobotDescription& robot, int foot, Eigen::Vector2d& centre, Eigen::Vector2d& half_size) {
  const FootDesc& fd = robot.feet[foot];
  const Eigen::Vector3d sole = robot.sites[fd.sole_site].pos;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Eigen::Vector3d& c : fd.contacts) {
    lo = lo.cwiseMin((c - sole).head<2>());
    hi = hi.cwiseMax((c - sole).head<2>());
  }
  centre = 0.5 * (hi + lo);
  half_size = 0.5 * (hi - lo);
}

}  // namespace wbc
