#pragma once
// The Bullet 3 (double precision) simulator backend: a btMultiBody built from the compiled robot
// description (no second robot file), the scene's ground and boxes as static colliders.
//
// How it matches MuJoCo's model: each body becomes a link whose frame is its centre of mass on
// the principal axes of its inertia; hinge angles are offset by the joint's qpos0. Joint damping
// is an explicit torque −d q̇ (MuJoCo integrates it implicitly; the two agree to O(dt)). Joint
// limits are btMultiBodyJointLimitConstraints. Armature (reflected rotor inertia) has no Bullet
// equivalent: it is added to the link's inertia about the joint axis, i.e. a rotor turning with
// the link, which differs from MuJoCo's diag(armature) by terms in the parent's rotation about the
// axis. Every contact has friction sim.friction. The F/T wrench is the foot's own balance: the
// contact forces on the foot plus its weight minus m·a of its centre of mass and minus its rate of
// angular momentum I α + ω × I ω (finite differences of the step's positions and orientations,
// exact for Bullet's semi-implicit Euler), about the sensor site.

#include <Eigen/LU>
#include <memory>
#include <string>
#include <vector>

#include "wbc/sim/sim_backend.hpp"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btCollisionObject;

namespace wbc {

class BulletBackend : public SimBackend {
 public:
  BulletBackend();
  ~BulletBackend() override;
  void load(const RobotDescription& robot, const Scene& scene, const SimSettings& s) override;
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) override;
  void step(const double* tau, const Eigen::Vector3d& base_force) override;
  double time() const override { return time_; }
  void read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
            std::array<Wrench, 2>& ft, std::array<bool, 2>& foot_contact) const override;
  void read_ground_wrench(std::array<Wrench, 2>& w) const override;
  const char* body_in_contact() const override;

 private:
  struct World;  // Bullet's objects, owned here
  void update_feet();
  void implicit_step();

  std::unique_ptr<World> w_;
  btMultiBody* mb_ = nullptr;
  double dt_ = 0.0005, time_ = 0;
  int nj_ = 0;
  // Description body b >= 1 is link b - 2 (the base, body 1, is link -1).
  static int link_of(int body) { return body - 2; }
  static int body_of(int link) { return link + 2; }
  // Per description body: principal frame, CoM, name.
  std::vector<Eigen::Matrix3d> principal_;   // body frame -> link frame rotation columns
  std::vector<Eigen::Vector3d> com_;
  std::vector<std::string> body_names_;
  std::vector<int> joint_link_;              // description joint -> link
  std::vector<double> qpos0_, damping_, armature_;
  // implicit_step() workspace (sized once): velocities before the step, accelerations, M⁻¹ columns.
  Eigen::VectorXd v0_, acc_, acc_imp_, dv_, unit_, minv_col_;
  Eigen::MatrixXd A_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  std::vector<int> qadr_, vadr_;
  // Feet: link, mass, sensor site in the foot body frame, last CoM positions for m·a.
  struct Foot {
    int body = -1, link = -1;
    double mass = 0;
    Eigen::Vector3d site_pos = Eigen::Vector3d::Zero();
    Eigen::Matrix3d site_rot = Eigen::Matrix3d::Identity();
    Eigen::Vector3d sole_pos = Eigen::Vector3d::Zero();  // sole centre, foot body frame
    Eigen::Vector3d com_hist[3];
    int hist = 0;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, foot body frame
    Eigen::Matrix3d last_rot = Eigen::Matrix3d::Identity();
    Eigen::Vector3d last_omega = Eigen::Vector3d::Zero();
    Wrench ft;
    Wrench ground;  // contact forces only, world, about the sole centre
    bool contact = false;
  };
  std::array<Foot, 2> feet_;
};

}  // namespace wbc
