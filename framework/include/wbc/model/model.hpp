#pragma once
// The controller's rigid-body dynamics, in the Model/Data style: an immutable Model built once
// from a RobotDescription, a Data workspace sized once (no allocation afterwards), and free
// functions over both.
//
// Conventions (same as MuJoCo, so results compare one to one):
//  - q = [base position (world), base quaternion (w, x, y, z), joint angles], v = [base linear
//    velocity (world), base angular velocity (BASE frame), joint rates].
//  - Spatial vectors inside Data are [angular; linear], world orientation, about the robot's CoM.
//  - Everything returned to users is world-aligned with LINEAR FIRST: a frame Jacobian J (6 x nv)
//    gives [velocity of the frame origin; angular velocity] = J v, its drift J̇v the classical
//    acceleration [a; α] at v̇ = 0; the centroidal momentum h_G = A_G v = [linear momentum;
//    angular momentum about the CoM].
//  - M includes the joints' armature (reflected rotor inertia); bias = C(q, v) v + g(q), without
//    joint damping (a passive force the simulator applies).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wbc/model/robot_description.hpp"

namespace wbc {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// A frame rigidly attached to a body: a site or a body origin.
struct FrameRef {
  int body = -1;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
};

struct Model {
  int nbody = 0, nq = 0, nv = 0;
  std::vector<int> parent;
  std::vector<JointKind> joint;
  std::vector<Eigen::Vector3d> pos;      // body origin in the parent frame
  std::vector<Eigen::Matrix3d> rot;      // body orientation in the parent frame
  std::vector<Eigen::Vector3d> axis, anchor;  // hinge, in the body frame
  std::vector<double> qpos0;
  std::vector<int> qadr, vadr;           // first q / v index of the body's joint, -1 if welded
  std::vector<int> last_dof;             // last dof on the path from the root to the body, -1
  std::vector<double> mass;
  std::vector<Eigen::Vector3d> com;      // body frame
  std::vector<Eigen::Matrix3d> inertia;  // about the CoM, body frame
  std::vector<int> dof_body, dof_parent; // per dof: its body, the previous dof toward the root
  Eigen::VectorXd armature;
  Eigen::Vector3d gravity{0, 0, -9.81};
  double total_mass = 0;
  RobotDescription description;

  // A site or, failing that, a body origin, by name. Throws std::out_of_range if neither exists.
  FrameRef frame(const std::string& name) const;
};

Model build_model(const RobotDescription& description);

struct Data {
  explicit Data(const Model& model);
  std::vector<Eigen::Matrix3d> R;       // body orientation, world
  std::vector<Eigen::Vector3d> x;       // body origin, world
  std::vector<Eigen::Vector3d> xcom;    // body CoM, world
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Matrix6Xd S, Sdot_v;                  // motion subspace per dof and its rate times v_k
  std::vector<Vector6d> vel, acc;       // body spatial velocity; acceleration at v̇ = 0, no gravity
  std::vector<Matrix6d> I, Ic;          // body and composite (subtree) spatial inertia
  std::vector<Vector6d> f;              // scratch: subtree forces
  Eigen::MatrixXd M;
  Eigen::VectorXd bias;
  Matrix6Xd Ag;                         // centroidal momentum matrix, [linear; angular]
  Vector6d Agdot_v = Vector6d::Zero();  // Ȧ_G v
  Vector6d hg = Vector6d::Zero();       // A_G v
  Eigen::VectorXd v;
};

// Positions only: body poses and the CoM.
void forward_kinematics(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q);
// Kinematics, motion subspaces and body velocities only (enough for frame_velocity and
// frame_jacobian; not for frame_jdot_v, M, bias or A_G).
void forward_velocities(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v);
// Everything: kinematics, velocities, M (CRBA), bias (RNEA), A_G and Ȧ_G v.
void compute_all(const Model& m, Data& d, const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& v);

// Frame quantities; need forward_kinematics (pose) or compute_all (the rest).
Eigen::Vector3d frame_position(const Model& m, const Data& d, const FrameRef& f);
Eigen::Matrix3d frame_rotation(const Model& m, const Data& d, const FrameRef& f);
Vector6d frame_velocity(const Model& m, const Data& d, const FrameRef& f);  // [v; ω]
void frame_jacobian(const Model& m, const Data& d, const FrameRef& f, Eigen::Ref<Matrix6Xd> J);
Vector6d frame_jdot_v(const Model& m, const Data& d, const FrameRef& f);    // [a; α] at v̇ = 0
// CoM Jacobian (3 x nv) and its drift, from A_G.
void com_jacobian(const Model& m, const Data& d, Eigen::Ref<Matrix3Xd> J);
Eigen::Vector3d com_jdot_v(const Model& m, const Data& d);
Eigen::Vector3d com_velocity(const Model& m, const Data& d);

}  // namespace wbc
