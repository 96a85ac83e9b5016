#pragma once
// Builds the whole-body QP of eq. 10 each tick. Variables x = [ξ̈ (nv); β (2 feet x 4 corners x m
// pyramid edges)].
//   equalities  : floating-base rows of eq. 5 with λ = R U β (eq. 6, 8);  support feet
//                 J ξ̈ + J̇ ξ̇ = −k_c J ξ̇ (k_c = contact_damping, 0 = the paper's Φ ξ̈ + Φ̇ ξ̇ = 0);
//                 a foot on an edge (Support::edge): the point between its corners there, and
//                 its turning but about the edge (which the swing reference's orientation drives)
//   inequalities: joint torques of eq. 9 within the robot's limits; β ≥ 0; β = 0 off support;
//                 joint accelerations that keep the joints inside their position limits
//   cost        : centroidal momentum (CoM with K_h, K_I feedback), pelvis and torso orientation,
//                 swing foot, joint posture, and the W3 / W4 regularisation of ξ̈ and β.
// The problem carries the affine map τ = T x + t of eq. 9 for TaskTorque; t includes the joints'
// viscous damping D q̇ (the robot description's), which the drives must supply too.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "swing_knee.hpp"
#include "wbc/component.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/qp.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class TaskSet : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;  // brings the model's code and workspace into the caches
  void early_update(const Tick& tick) override;  // the part that reads only the state
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  void add_task(const Eigen::Ref<const Eigen::MatrixXd>& Phi, const Eigen::Ref<const Eigen::VectorXd>& b,
                double weight);  // on ξ̈ only
  // Angular acceleration towards Rd (and its rate wd, acceleration ad) by K_P and K_D.
  Eigen::Vector3d orientation_acc(const Eigen::Matrix3d& R, const Eigen::Matrix3d& Rd, const Eigen::Vector3d& wd,
                                  const Eigen::Vector3d& ad, const Eigen::Vector3d& w, double kp, double kd) const;

  Input<RobotState> state_;
  Input<CentroidalReference> com_ref_;
  Input<Support> support_;
  Input<SwingFootReference> swing_;
  Input<ContactWrenches> contact_;
  Output<QpProblem> problem_;
  Output<TaskSetStatus> status_;

  // parameters
  std::string robot_file_;
  double mu_ = 0.7;
  double cop_margin_ = 0.0;
  int edges_ = 4;
  double w_com_ = 10, w_angmom_ = 2, w_angmom_double_ = -1, w_pelvis_ = 10, w_torso_ = 2, w_swing_ = 300, w_swing_rot_ = -1,
         w_posture_ = 0.05, w_acc_ = 1e-4, w_force_ = 1e-5;
  double com_kp_ = 100, com_kd_ = 20, angmom_kd_ = 5, angmom_ki_ = 0;
  double pelvis_kp_ = 200, pelvis_kd_ = 30, torso_kp_ = 200, torso_kd_ = 30;
  double swing_kp_ = 400, swing_kd_ = 40, posture_kp_ = 50, posture_kd_ = 10;
  double contact_damping_ = 20;
  bool damping_compensation_ = true;
  double limit_horizon_ = 0.1;
  std::string knees_ = "left_knee,right_knee";
  SwingKnee swing_knee_;

  // model and workspace, sized in configure
  Model model_;
  std::unique_ptr<Data> data_;
  int nv_ = 0, nj_ = 0, nb_ = 0, n_ = 0;
  FrameRef pelvis_, torso_, sole_[2], ft_[2], corner_[2][4];
  Eigen::VectorXd q_, v_, qref_;
  Matrix6Xd J6_;
  Eigen::MatrixXd Jc_, JcU_;          // one corner's 3 x nv; all corners' Jᵀ U (nv x nb)
  Eigen::Matrix3Xd edges_local_;      // pyramid edges in the foot frame (3 x m)
  // early_update()'s results for update(): per sole its rotation, pyramid edges in the world,
  // Jacobian, velocity, J̇v and position; per orientation task (pelvis, torso) the same.
  Eigen::Matrix3d Rsole_[2], ori_R_[2];
  Eigen::Matrix3Xd edges_world_[2];
  Matrix6Xd Jsole_[2], Jori_[2];
  Vector6d sole_vel_[2], sole_drift_[2], ori_vel_[2], ori_drift_[2];
  Eigen::Vector3d sole_pos_[2];
  Eigen::VectorXd bvec_;
  Eigen::Vector3d com0_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_des_ = Eigen::Matrix3d::Identity();  // upright, initial heading (the planner's turns it)
  Eigen::Vector3d angmom_integral_ = Eigen::Vector3d::Zero();
  bool started_ = false, started_hold_ = false;
  Eigen::Vector3d foot_hold_[2];
  bool held_swing_[2] = {false, false};
  std::array<int, 2> knee_{-1, -1};  // each leg's knee (joint index)
  long long swing_knee_ticks_ = 0;
  // The joints' first velocity index when their indices are consecutive (the torque rows are then
  // one block of M and JcU, copied column by column), else −1 (copied row by row).
  int torque_row0_ = -1;
  bool contact_rows_[2] = {false, false};  // the foot's contact rows of A hold its Jacobian
  // A foot on an edge (Support::edge): each corner's side of the sole centre in x and y (±1), and
  // the rows of such a foot (its turning in its sole frame, 3 x nv).
  int corner_side_[2][4][2] = {};
  Eigen::Matrix3Xd Jrot_[2];
  bool on_edge_corner(const std::array<int, 2>& edge, int k, int c) const;
  void edge_contact(int k, const std::array<int, 2>& edge, double damping, double extra);
  void edge_pyramids(int k);  // foot k's force columns with the edge_mu pyramids
  Eigen::Vector3d swing_ang_acc(const SwingFootReference& sw, int k) const;
  double edge_mu_ = 0.25;
  Eigen::Matrix3Xd edge_edges_local_;  // those pyramids' edges in the foot frame
};

}  // namespace wbc::plugins
