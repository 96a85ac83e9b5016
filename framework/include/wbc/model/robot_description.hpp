#pragma once
// The robot as plain data, compiled once from MJCF by MuJoCo's compiler: the tree of bodies with
// their joints and inertias, sites, collision geoms, feet with F/T sites and sole contact points,
// the standing keyframe. It feeds the controller's rigid-body Model and every simulator backend,
// so all of them see one robot.
//
// Indexing follows MuJoCo: body 0 is the world; a body has at most one joint (free or hinge).
// Generalised coordinates q (nq) = [base position (3, world), base quaternion (w, x, y, z), joint
// angles]; velocities v (nv) = [base linear velocity (world), base angular velocity (base frame),
// joint rates]: MuJoCo's free-joint convention.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace wbc {

enum class JointKind { Fixed, Hinge, Free };

struct BodyDesc {
  std::string name;
  int parent = -1;  // -1 for the world
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();           // in the parent frame
  Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
  JointKind joint = JointKind::Fixed;
  int joint_index = -1;  // index into RobotDescription::joints for a hinge
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // in the body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, body frame
};

// An actuated hinge joint.
struct JointDesc {
  std::string name;
  int body = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    // in the body frame
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();   // in the body frame
  double qpos0 = 0;                                    // angle of the reference configuration
  double lower = 0, upper = 0;                         // position limits, rad
  double effort_limit = 0;                             // |tau| bound, N m (from the motor)
  double armature = 0, damping = 0;                    // reflected rotor inertia, viscous damping
  int qadr = -1, vadr = -1;                            // index in q and v
};

struct SiteDesc {
  std::string name;
  int body = -1;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
};

struct GeomDesc {
  enum class Type { Plane, Sphere, Capsule, Cylinder, Box, Other };
  std::string name;
  int body = -1;
  Type type = Type::Other;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // MuJoCo's size (half sizes, radius ...)
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
  bool collides = false;
  double friction = 1.0;
};

struct FootDesc {
  std::string side;      // "left" / "right"
  int body = -1;         // the foot body, welded below the F/T sensor
  int ft_site = -1;      // sensor frame
  int sole_site = -1;    // centre of the sole, on its plane
  std::vector<Eigen::Vector3d> contacts;  // sole corner points, foot body frame
};

// A `<custom><numeric name=... data=.../>` of the robot file: settings a backend reads by name.
struct NumericDesc {
  std::string name;
  std::vector<double> data;
};

struct RobotDescription {
  std::string file;
  std::vector<BodyDesc> bodies;  // [0] is the world
  std::vector<JointDesc> joints; // the actuated hinges in q order
  std::vector<SiteDesc> sites;
  std::vector<GeomDesc> geoms;
  std::array<FootDesc, 2> feet;  // 0 left, 1 right
  Eigen::VectorXd q_stand;       // the "stand" keyframe
  double timestep = 0.0005;
  Eigen::Vector3d gravity{0, 0, -9.81};
  int nq = 0, nv = 0;
  double total_mass = 0;
  std::vector<NumericDesc> numerics;

  const NumericDesc* numeric(const std::string& name) const;  // null if the file declares none
  int body_id(const std::string& name) const;  // -1 if none
  int site_id(const std::string& name) const;
  int joint_id(const std::string& name) const;
  // Mass of everything above the two F/T sensors (the total less the foot bodies' subtrees).
  double mass_above_ft_sensors() const;
};

// Compiles an MJCF robot file. Throws ConfigError ("file:line: ...") when MuJoCo rejects it, or
// when a required element is missing: a foot body, its F/T site and force/torque sensors, its 4
// sole spheres, the "stand" keyframe, one motor per hinge, or a body with more than one joint.
RobotDescription load_robot_description(const std::string& mjcf_path);

}  // namespace wbc

namespace wbc {

struct RobotState;

// For components with a `robot` parameter: finds the file (wbc/data_path.hpp) and compiles it;
// failures become a ParamError on that parameter (reported at the file:line it was set).
RobotDescription load_robot_parameter(const std::string& file, const char* param = "robot");

// The left and the right joint of a "LEFT,RIGHT" parameter (the knees), as indices into joints;
// each must be a hinge with a lower limit, else a ParamError on `param`.
std::array<int, 2> limited_joint_pair(const RobotDescription& robot, const std::string& names, const char* param);

// A RobotState input must carry as many joints as the robot: a ParamError on `param` if not.
void check_state_joints(const RobotDescription& robot, const RobotState& s, const char* param = "robot");

// The model's q (nq) and v (nv) from a RobotState, in the description's joint order; q and v
// must already have the right sizes (no allocation). v may be null.
void state_to_configuration(const RobotDescription& robot, const RobotState& s, Eigen::Ref<Eigen::VectorXd> q,
                            Eigen::VectorXd* v);

// A foot's footprint: the box around its contact points in the ground plane of its sole frame
// (x, y from the sole site), as its centre and half sizes.
void sole_footprint(const RobotDescription& robot, int foot, Eigen::Vector2d& centre, Eigen::Vector2d& half_size);

}  // namespace wbc
