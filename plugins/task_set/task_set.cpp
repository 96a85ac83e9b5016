#include "task_set.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wbc/error.hpp"

namespace wbc::plugins {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void TaskSet::declare(Interface& io) {
  io.doc("Whole-body QP of eq. 10: centroidal dynamics, friction pyramids, tasks");
  io.input("state", state_).early();
  io.input("com_ref", com_ref_).optional().doc("CoM reference; unconnected: hold the initial CoM");
  io.input("support", support_).optional().doc("feet in support; unconnected: both");
  io.input("swing_ref", swing_).optional().doc("swing-foot reference (sole frame)");
  io.input("contact", contact_).optional()
      .doc("ground wrenches of the feet (contact estimator), for the measured ZMP; unconnected: the raw F/T");
  io.output("problem", problem_).doc("the QP with the torque map of eq. 9");
  io.output("status", status_).doc("measured CoM, reference, ZMP, foot forces");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml").doc("robot MJCF");
  io.param("mu", mu_, 0.7).range(0.01, 5).doc("friction coefficient of the pyramids (eq. 8)");
  io.param("edge_mu", edge_mu_, 0.25).range(0.0, 5)
      .doc("friction coefficient of the pyramids of a foot resting on an edge (Support::edge): the surface it rolls onto "
           "is unknown, its normal up to atan(mu) - atan(edge_mu) from the sole's");
  io.param("edges", edges_, 4).range(3, 16).doc("pyramid edges m per contact point (eq. 8)");
  io.param("cop_margin", cop_margin_, 0.0).unit("m").min(0)
      .doc("the contact points the QP puts forces on, moved this far inside the sole's in x and y: the centre of "
           "pressure stays that far from the sole's edges");
  io.param("w_com", w_com_, 10.0).min(0).doc("weight of the linear momentum rate task (W1)");
  io.param("w_angmom", w_angmom_, 2.0).min(0)
      .doc("weight of the angular momentum rate task (W1); it holds the CoP to the plan");
  io.param("w_angmom_double", w_angmom_double_, -1.0).min(-1)
      .doc("its weight in double support only; -1 (default): w_angmom");
  io.param("w_pelvis", w_pelvis_, 10.0).min(0).doc("weight of the pelvis (body) orientation task");
  io.param("w_torso", w_torso_, 2.0).min(0).doc("weight of the torso (trunk) orientation task");
  io.param("w_swing", w_swing_, 300.0).min(0).doc("weight of the swing-foot task");
  io.param("w_swing_rot", w_swing_rot_, -1.0).min(-1)
      .doc("weight of the swing-foot task's orientation rows; -1 (default): w_swing. Lower lets a foot lifted "
           "high (a tall stair) pitch when its ankle is at its limit rather than lag in height");
  io.param("w_posture", w_posture_, 0.05).min(0).doc("weight of the joint posture task");
  io.param("w_acc", w_acc_, 1e-4).min(1e-12).doc("W3: regularisation of ξ̈");
  io.param("w_force", w_force_, 1e-5).min(1e-12).doc("W4: regularisation of β");
  io.param("com_kp", com_kp_, 100.0).unit("1/s^2").min(0).doc("K_I: CoM position feedback");
  io.param("com_kd", com_kd_, 20.0).unit("1/s").min(0).doc("K_h: CoM velocity (linear momentum) feedback");
  io.param("angmom_kd", angmom_kd_, 5.0).unit("1/s").min(0).doc("K_h: angular momentum feedback");
  io.param("angmom_ki", angmom_ki_, 0.0).unit("1/s^2").min(0).doc("K_I: integral of angular momentum");
  io.param("pelvis_kp", pelvis_kp_, 200.0).unit("1/s^2").min(0);
  io.param("pelvis_kd", pelvis_kd_, 30.0).unit("1/s").min(0);
  io.param("torso_kp", torso_kp_, 200.0).unit("1/s^2").min(0);
  io.param("torso_kd", torso_kd_, 30.0).unit("1/s").min(0);
  io.param("swing_kp", swing_kp_, 400.0).unit("1/s^2").min(0).doc("K_P of the swing-foot task");
  io.param("swing_kd", swing_kd_, 40.0).unit("1/s").min(0).doc("K_V of the swing-foot task");
  io.param("posture_kp", posture_kp_, 50.0).unit("1/s^2").min(0);
  io.param("posture_kd", posture_kd_, 10.0).unit("1/s").min(0);
  io.param("limit_horizon", limit_horizon_, 0.1).unit("s").range(0, 10)
      .doc("joint position limits bound ξ̈ so a joint stops at its limit within this time (0: no limits)");
  io.param("damping_compensation", damping_compensation_, true)
      .doc("add the joints' viscous damping (robot description) to the torques: the model the QP plans with is the robot's");
  io.param("contact_damping", contact_damping_, 20.0).unit("1/s").min(0)
      .doc("support feet: J ξ̈ + J̇ ξ̇ = −k J ξ̇, a rocking or sliding foot's velocity decays (0: the paper's constraint)");
  io.param("knees", knees_, "left_knee,right_knee").doc("the left and the right knee joint (straight at their lower limit)");
  io.param("swing_knee_bend", swing_knee_.bend, 0.2).unit("rad").range(0, 1.5)
      .doc("while the swing reference rises, a knee bent less than this is bent toward it: a straight swing knee "
           "cannot lift the foot, the foot drags (swing_knee.hpp; 0: off)");
  io.param("w_swing_knee", swing_knee_.weight, 4.0).min(0).doc("that task's weight at the straight knee");
}

void TaskSet::configure() {
  model_ = build_model(load_robot_parameter(robot_file_));
  const RobotDescription& r = model_.description;
  data_ = std::make_unique<Data>(model_);
  nv_ = model_.nv;
  nj_ = static_cast<int>(r.joints.size());
  check_state_joints(r, *state_);
  nb_ = 2 * 4 * edges_;
  n_ = nv_ + nb_;
  pelvis_ = model_.frame("pelvis");
  torso_ = model_.frame("torso_imu");
  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = r.feet[k];
    sole_[k] = model_.frame(r.sites[f.sole_site].name);
    ft_[k] = model_.frame(r.sites[f.ft_site].name);
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 4; ++c) mid += f.contacts[c] / 4;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector3d p = f.contacts[c];
      for (int i = 0; i < 2; ++i) {
        const double half = std::abs(p[i] - mid[i]);
        if (cop_margin_ >= half)
          throw ParamError("cop_margin", Summary::number(cop_margin_) + " m leaves nothing of the " + f.side + " sole");
        p[i] -= std::copysign(cop_margin_, p[i] - mid[i]);
      }
      corner_[k][c] = FrameRef{f.body, p, Eigen::Matrix3d::Identity()};
      for (int i = 0; i < 2; ++i) corner_side_[k][c][i] = f.contacts[c][i] > mid[i] ? 1 : -1;
    }
  }
  knee_ = limited_joint_pair(r, knees_, "knees");
  q_.setZero(model_.nq);
  v_.setZero(nv_);
  qref_.setZero(nj_);
  for (int j = 0; j < nj_; ++j) qref_[j] = r.q_stand[r.joints[j].qadr];
  torque_row0_ = nj_ > 0 ? r.joints[0].vadr : -1;
  for (int j = 0; j < nj_; ++j)
    if (r.joints[j].vadr != torque_row0_ + j) torque_row0_ = -1;
  J6_.setZero(6, nv_);
  for (auto& J : Jrot_) J.setZero(3, nv_);
  Jc_.setZero(3, nv_);
  JcU_.setZero(nv_, nb_);
  edges_local_.resize(3, edges_);
  edge_edges_local_.resize(3, edges_);
  for (int e = 0; e < edges_; ++e) {
    const double th = 2.0 * std::numbers::pi * e / edges_;
    edges_local_.col(e) = Eigen::Vector3d(mu_ * std::cos(th), mu_ * std::sin(th), 1.0).normalized();
    edge_edges_local_.col(e) = Eigen::Vector3d(edge_mu_ * std::cos(th), edge_mu_ * std::sin(th), 1.0).normalized();
  }
  for (int k = 0; k < 2; ++k) {
    edges_world_[k].resize(3, edges_);
    Jsole_[k].setZero(6, nv_);
    Jori_[k].setZero(6, nv_);
  }
  bvec_.setZero(6);
  problem_->resize(n_, 6 + 12, 2 * nj_ + 4, nj_);
  contact_rows_[0] = contact_rows_[1] = false;
  for (int j = 0; j < nj_; ++j) problem_->y_limit[j] = r.joints[j].effort_limit;
}

void TaskSet::start() {
  // The first tick computed everything on cold caches (64 µs against 9 µs later); the standing
  // keyframe's model and contact Jacobians computed here warm them. Every value the first tick
  // reads is recomputed by its early_update() (the logs of a run are the same bits).
  const Eigen::VectorXd& q = model_.description.q_stand;
  v_.setZero();
  compute_all(model_, *data_, q, v_);
  for (int k = 0; k < 2; ++k) {
    for (int c = 0; c < 4; ++c) frame_jacobian(model_, *data_, corner_[k][c], J6_);
    frame_jacobian(model_, *data_, sole_[k], Jsole_[k]);
  }
  // And one task product: Eigen's matrix products set up their blocking on their first call
  // (update() clears H and g before it adds the tasks).
  bvec_.setZero();
  add_task(Jsole_[0], bvec_, 0.0);
}

void TaskSet::add_task(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                       const Eigen::Ref<const Eigen::VectorXd>& b, double w) {
  QpProblem& p = *problem_;
  p.H.topLeftCorner(nv_, nv_).noalias() += w * Phi.transpose() * Phi;
  p.g.head(nv_).noalias() -= w * Phi.transpose() * b;
}

Eigen::Vector3d TaskSet::orientation_acc(const Eigen::Matrix3d& R, const Eigen::Matrix3d& Rd, const Eigen::Vector3d& wd,
                                         const Eigen::Vector3d& ad, const Eigen::Vector3d& w, double kp, double kd) const {
  const Eigen::AngleAxisd err(Rd * R.transpose());
  return kp * err.angle() * err.axis() + kd * (wd - w) + ad;
}

// Everything of the tick that depends on the measured state alone: the model, the contact
// points' Jacobians, the floating-base and torque rows, the joint-limit bounds, and the frames
// the tasks use. update() combines them with the references, in the same arithmetic.
void TaskSet::early_update(const Tick&) {
  const RobotState& s = *state_;
  state_to_configuration(model_.description, s, q_, &v_);
  const Model& m = model_;
  Data& d = *data_;
  compute_all(m, d, q_, v_);
  QpProblem& p = *problem_;
  p.step = s.step;
  p.bounds_relaxable = false;  // set below with the joint-limit bounds (lb_relaxed, ub_relaxed: ±inf)
  // Contact model (eq. 8): corner forces f_c = U_c β_c, generalised force Σ J_cᵀ U_c β_c.
  for (int k = 0; k < 2; ++k) {
    Rsole_[k] = frame_rotation(m, d, sole_[k]);
    edges_world_[k].noalias() = Rsole_[k] * edges_local_;
    for (int c = 0; c < 4; ++c) {
      frame_jacobian(m, d, corner_[k][c], J6_);
      JcU_.middleCols((4 * k + c) * edges_, edges_).noalias() = J6_.topRows<3>().transpose() * edges_world_[k];
    }
    frame_jacobian(m, d, sole_[k], Jsole_[k]);
    sole_vel_[k] = frame_velocity(m, d, sole_[k]);
    sole_drift_[k] = frame_jdot_v(m, d, sole_[k]);
    sole_pos_[k] = frame_position(m, d, sole_[k]);
  }
  // Floating-base rows of eq. 5 (eq. 6): M_b ξ̈ − (JᵀU)_b β = −h_b.
  p.A.topRows(6).leftCols(nv_) = d.M.topRows(6);
  p.A.topRows(6).rightCols(nb_) = -JcU_.topRows(6);
  p.b.head(6) = -d.bias.head(6);
  // Torques of eq. 9, τ = M_q ξ̈ + h_q − (JᵀU)_q β, within ±limit.
  if (torque_row0_ >= 0) {  // the same values, copied along the columns instead of strided rows
    p.T.leftCols(nv_) = d.M.middleRows(torque_row0_, nj_);
    p.T.rightCols(nb_) = -JcU_.middleRows(torque_row0_, nj_);
  }
  for (int j = 0; j < nj_; ++j) {
    const int r = m.description.joints[j].vadr;
    if (torque_row0_ < 0) {
      p.T.row(j).head(nv_) = d.M.row(r);
      p.T.row(j).tail(nb_) = -JcU_.row(r);
    }
    p.t[j] = d.bias[r] + (damping_compensation_ ? m.description.joints[j].damping * s.qd[j] : 0.0);
  }
  p.C.topRows(nj_) = p.T;
  p.d.head(nj_) = -p.y_limit - p.t;
  p.C.middleRows(nj_, nj_) = -p.T;
  p.d.segment(nj_, nj_) = -p.y_limit + p.t;
  p.d_relaxed.head(2 * nj_) = p.d.head(2 * nj_);
  // Joint position limits as bounds on ξ̈_j: the acceleration that brings the joint to rest at its
  // limit within limit_horizon (T), q̈ ≤ 2 (q_max − q − q̇ T) / T² and likewise below; a joint at
  // its stop is not pushed further into it.
  if (limit_horizon_ > 0) {
    const double T = limit_horizon_;
    for (int j = 0; j < nj_; ++j) {
      const JointDesc& jd = m.description.joints[j];
      const int r = jd.vadr;
      const double q = s.q[j], qd = s.qd[j];
      // lb < ub always (the same q̇ T shifts both); a joint racing at a stop may ask for more
      // deceleration than the torques give. Relaxed (QpProblem::bounds_relaxable, the last resort
      // before TaskTorque's fallback): the bound dropped, the joint's mechanical stop then acts.
      p.lb[r] = std::isfinite(jd.lower) ? 2 * (jd.lower - q - qd * T) / (T * T) : -kInf;
      p.ub[r] = std::isfinite(jd.upper) ? 2 * (jd.upper - q - qd * T) / (T * T) : kInf;
      if (std::isfinite(jd.lower) || std::isfinite(jd.upper)) p.bounds_relaxable = true;
    }
  }
  // The pelvis's and the torso's frames for their orientation tasks.
  for (int which = 0; which < 2; ++which) {
    const FrameRef& f = which == 0 ? pelvis_ : torso_;
    frame_jacobian(m, d, f, Jori_[which]);
    ori_vel_[which] = frame_velocity(m, d, f);
    ori_drift_[which] = frame_jdot_v(m, d, f);
    ori_R_[which] = frame_rotation(m, d, f);
  }
}

bool TaskSet::on_edge_corner(const std::array<int, 2>& edge, int k, int c) const {
  return (edge[0] == 0 || corner_side_[k][c][0] == edge[0]) && (edge[1] == 0 || corner_side_[k][c][1] == edge[1]);
}

// The contact rows of foot k resting on an edge or a corner (Support::edge): the point between
// the corners on it does not move (J_p ξ̈ = −J̇_p ξ̇ − k J_p ξ̇), nor does the sole turn about its
// other axes; about the edge (x on a side border, y on the heel or the toe, both on a corner) it
// turns freely, tracking the swing-foot reference's orientation (in update()).
void TaskSet::edge_contact(int k, const std::array<int, 2>& edge, double damping, double extra) {
  QpProblem& p = *problem_;
  const Model& m = model_;
  const Data& d = *data_;
  FrameRef pivot = corner_[k][0];
  pivot.pos.setZero();
  int n = 0;
  for (int c = 0; c < 4; ++c)
    if (on_edge_corner(edge, k, c)) {
      pivot.pos += corner_[k][c].pos;
      ++n;
    }
  pivot.pos /= n;
  frame_jacobian(m, d, pivot, J6_);
  const Vector6d drift = frame_jdot_v(m, d, pivot);
  const Vector6d vel = J6_ * v_;
  const Eigen::Matrix3d& R = Rsole_[k];
  auto rows = p.A.middleRows(6 + 6 * k, 6);
  auto b = p.b.segment<6>(6 + 6 * k);
  rows.topRows(3).leftCols(nv_) = J6_.topRows<3>();
  b.head<3>() = -drift.head<3>() - damping * vel.head<3>();
  Jrot_[k].noalias() = R.transpose() * J6_.bottomRows<3>();
  rows.bottomRows(3).leftCols(nv_) = Jrot_[k];
  b.tail<3>() = R.transpose() * (-drift.tail<3>() - damping * vel.tail<3>());
  // Free: roll (axis x) on a side border, pitch (axis y) on the heel or the toe.
  for (int i = 0; i < 2; ++i)
    if (edge[1 - i] != 0) {
      rows.row(3 + i).leftCols(nv_).setZero();
      b[3 + i] = 0;
    }
  p.b_relaxed.segment<6>(6 + 6 * k) = b;
  if (extra > 0) {
    p.b_relaxed.segment<3>(6 + 6 * k) += extra * vel.head<3>();
    for (int i = 0; i < 3; ++i)
      if (i == 2 || edge[1 - i] == 0) p.b_relaxed[6 + 6 * k + 3 + i] += extra * R.col(i).dot(vel.tail<3>());
  }
}

// Foot k's force columns (floating-base, torque and force-bound rows) with the narrower edge_mu
// pyramids; early_update() writes the mu ones again next tick.
void TaskSet::edge_pyramids(int k) {
  QpProblem& p = *problem_;
  edges_world_[k].noalias() = Rsole_[k] * edge_edges_local_;
  for (int c = 0; c < 4; ++c) {
    const int col = (4 * k + c) * edges_;
    frame_jacobian(model_, *data_, corner_[k][c], J6_);
    auto G = JcU_.middleCols(col, edges_);
    G.noalias() = J6_.topRows<3>().transpose() * edges_world_[k];
    p.A.topRows(6).middleCols(nv_ + col, edges_) = -G.topRows(6);
    for (int j = 0; j < nj_; ++j) {
      const int r = model_.description.joints[j].vadr;
      p.T.row(j).segment(nv_ + col, edges_) = -G.row(r);
    }
    p.C.topRows(nj_).middleCols(nv_ + col, edges_) = p.T.middleCols(nv_ + col, edges_);
    p.C.middleRows(nj_, nj_).middleCols(nv_ + col, edges_) = -p.T.middleCols(nv_ + col, edges_);
  }
}

// Eq. 3 on the orientation of sole k: the swing reference's angular acceleration with K_V, K_P
// feedback (swing_kd, swing_kp).
Eigen::Vector3d TaskSet::swing_ang_acc(const SwingFootReference& sw, int k) const {
  const Eigen::Quaterniond qd(sw.quat[0], sw.quat[1], sw.quat[2], sw.quat[3]);
  const Eigen::AngleAxisd err(qd.normalized().toRotationMatrix() * Rsole_[k].transpose());
  return Eigen::Vector3d(sw.ang_acc.data()) + swing_kd_ * (Eigen::Vector3d(sw.ang_vel.data()) - sole_vel_[k].tail<3>()) +
         swing_kp_ * err.angle() * err.axis();
}

void TaskSet::update(const Tick& tick) {
  const RobotState& s = *state_;
  const Model& m = model_;
  const Data& d = *data_;
  const double mass = m.total_mass;
  if (!started_) {
    started_ = true;
    com0_ = d.com;
    const Eigen::Matrix3d R0 = frame_rotation(m, d, pelvis_);
    const double yaw = std::atan2(R0(1, 0), R0(0, 0));
    R_des_ = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  QpProblem& p = *problem_;
  p.H.setZero();
  p.g.setZero();

  const bool supported[2] = {!support_->valid || support_->in_support[0],
                             !support_->valid || support_->in_support[1]};

  p.d.tail(4).setZero();
  p.relaxable = false;  // set below where a foot's landing asks for more than the physics
  // The support feet resting on an edge of their sole (Support::edge).
  bool on_edge[2];
  for (int k = 0; k < 2; ++k) {
    on_edge[k] = support_->valid && supported[k] && (support_->edge[k][0] || support_->edge[k][1]);
    if (on_edge[k]) edge_pyramids(k);
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Matrix3d& Rsole = Rsole_[k];
    // A support foot's smallest and largest normal force: Σ nᵀ U β ≥ f_min (row 2 nj + k) and
    // −Σ nᵀ U β ≥ −f_max (row 2 nj + 2 + k); zero rows otherwise. Only foot k's force columns of
    // these rows are ever written (the rest stay the zeros of QpProblem::resize): they are set
    // here every tick, without clearing the whole rows (60 column-wise memsets).
    const double fmin = support_->valid && supported[k] ? support_->min_force[k] : 0.0;
    const double fmax = support_->valid && supported[k] ? support_->max_force[k] : kInf;
    for (int c = 0; c < 4; ++c) {
      const auto cols = [&](int row) { return p.C.row(row).segment(nv_ + (4 * k + c) * edges_, edges_); };
      if (fmin > 0) cols(2 * nj_ + k) = Rsole.col(2).transpose() * edges_world_[k];
      else cols(2 * nj_ + k).setZero();
      if (std::isfinite(fmax)) cols(2 * nj_ + 2 + k) = -Rsole.col(2).transpose() * edges_world_[k];
      else cols(2 * nj_ + 2 + k).setZero();
    }
    if (fmin > 0) p.d[2 * nj_ + k] = fmin;
    if (std::isfinite(fmax)) p.d[2 * nj_ + 2 + k] = -fmax;
    // Relaxed (QpProblem::relaxable): the landing's force bounds dropped.
    p.d_relaxed[2 * nj_ + k] = fmin > 0 ? -kInf : 0.0;
    p.d_relaxed[2 * nj_ + 2 + k] = std::isfinite(fmax) ? -kInf : 0.0;
    if (fmin > 0 || std::isfinite(fmax)) p.relaxable = true;
  }
  // Support feet: J ξ̈ = −J̇ ξ̇ − k_c J ξ̇; swing foot rows stay zero (redundant, skipped).
  // Only their ξ̈ columns are ever written (the force columns stay the zeros of resize), and only
  // cleared when the foot leaves support.
  for (int k = 0; k < 2; ++k) {
    auto rows = p.A.middleRows(6 + 6 * k, 6);
    p.b.segment<6>(6 + 6 * k).setZero();
    p.b_relaxed.segment<6>(6 + 6 * k).setZero();
    if (!supported[k]) {
      if (contact_rows_[k]) rows.leftCols(nv_).setZero();
      contact_rows_[k] = false;
      continue;
    }
    const double extra = support_->valid ? support_->damping[k] : 0.0;
    contact_rows_[k] = true;
    if (on_edge[k]) {
      edge_contact(k, support_->edge[k], contact_damping_ + extra, extra);
      if (extra > 0) p.relaxable = true;
      continue;
    }
    rows.leftCols(nv_) = Jsole_[k];
    p.b.segment<6>(6 + 6 * k) = -sole_drift_[k] - (contact_damping_ + extra) * (Jsole_[k] * v_);
    // Relaxed: the landing's extra damping dropped, the task set's own contact damping kept.
    p.b_relaxed.segment<6>(6 + 6 * k) =
        extra > 0 ? Vector6d(p.b.segment<6>(6 + 6 * k) + extra * (Jsole_[k] * v_)) : Vector6d(p.b.segment<6>(6 + 6 * k));
    if (extra > 0) p.relaxable = true;
  }
  p.b_relaxed.head(6) = p.b.head(6);
  // β ≥ 0 (eq. 8), β = 0 for a foot off support.
  for (int k = 0; k < 2; ++k) {
    p.lb.segment(nv_ + 4 * edges_ * k, 4 * edges_).setZero();
    p.ub.segment(nv_ + 4 * edges_ * k, 4 * edges_)
        .setConstant(supported[k] ? std::numeric_limits<double>::infinity() : 0.0);
    if (on_edge[k])
      for (int c = 0; c < 4; ++c)  // on an edge: the corners off it carry nothing
        if (!on_edge_corner(support_->edge[k], k, c)) p.ub.segment(nv_ + (4 * k + c) * edges_, edges_).setZero();
    p.lb_relaxed.segment(nv_ + 4 * edges_ * k, 4 * edges_) = p.lb.segment(nv_ + 4 * edges_ * k, 4 * edges_);
    p.ub_relaxed.segment(nv_ + 4 * edges_ * k, 4 * edges_) = p.ub.segment(nv_ + 4 * edges_ * k, 4 * edges_);
  }

  // Centroidal momentum task: ḣ_r = [m (c̈_d + K_h (ċ_d − ċ) + K_I (c_d − c)); −K_h k − K_I ∫k].
  const CentroidalReference& ref = *com_ref_;
  Eigen::Vector3d cd = com0_, cd_dot = Eigen::Vector3d::Zero(), cd_acc = Eigen::Vector3d::Zero();
  if (ref.valid) {
    cd = Eigen::Vector3d(ref.com.data());
    cd_dot = Eigen::Vector3d(ref.com_vel.data());
    cd_acc = Eigen::Vector3d(ref.com_acc.data());
  }
  const Eigen::Vector3d c = d.com, c_dot = com_velocity(m, d);
  const Eigen::Vector3d k_ang = d.hg.tail<3>();
  angmom_integral_ += k_ang * tick.dt;
  bvec_.head<3>() = mass * (cd_acc + com_kd_ * (cd_dot - c_dot) + com_kp_ * (cd - c)) - d.Agdot_v.head<3>();
  bvec_.tail<3>() = -angmom_kd_ * k_ang - angmom_ki_ * angmom_integral_ - d.Agdot_v.tail<3>();
  add_task(d.Ag.topRows<3>(), bvec_.head<3>(), w_com_);
  const bool double_support = supported[0] && supported[1];
  add_task(d.Ag.bottomRows<3>(), bvec_.tail<3>(),
           double_support && w_angmom_double_ >= 0 ? w_angmom_double_ : w_angmom_);

  // Pelvis and torso orientation: upright, turned from the initial heading by the planner's.
  const Eigen::Matrix3d Rh = Eigen::AngleAxisd(ref.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_des_;
  const Eigen::Vector3d wh(0, 0, ref.heading_rate), ah(0, 0, ref.heading_acc);
  for (int which = 0; which < 2; ++which) {
    const Vector6d& vel = ori_vel_[which];
    const Eigen::Vector3d alpha =
        which == 0 ? orientation_acc(ori_R_[which], Rh, wh, ah, vel.tail<3>(), pelvis_kp_, pelvis_kd_)
                   : orientation_acc(ori_R_[which], Rh, wh, ah, vel.tail<3>(), torso_kp_, torso_kd_);
    bvec_.head<3>() = alpha - ori_drift_[which].tail<3>();
    add_task(Jori_[which].bottomRows<3>(), bvec_.head<3>(), which == 0 ? w_pelvis_ : w_torso_);
  }

  // Swing foot (eq. 3 arrives here as the reference): ẍ_r = ẍ_d + K_V (ẋ_d − ẋ) + K_P (x_d − x).
  const SwingFootReference& sw = *swing_;
  if (sw.foot >= 0 && sw.foot < 2 && !supported[sw.foot]) {
    const Vector6d& vel = sole_vel_[sw.foot];
    const Vector6d& drift = sole_drift_[sw.foot];
    const Eigen::Vector3d& x = sole_pos_[sw.foot];
    bvec_.head<3>() = Eigen::Vector3d(sw.acc.data()) + swing_kd_ * (Eigen::Vector3d(sw.vel.data()) - vel.head<3>()) +
                      swing_kp_ * (Eigen::Vector3d(sw.pos.data()) - x);
    bvec_.tail<3>() = swing_ang_acc(sw, sw.foot);
    bvec_ -= drift;
    if (w_swing_rot_ < 0 || w_swing_rot_ == w_swing_) {
      add_task(Jsole_[sw.foot], bvec_, w_swing_);
    } else {
      add_task(Jsole_[sw.foot].topRows<3>(), bvec_.head<3>(), w_swing_);
      add_task(Jsole_[sw.foot].bottomRows<3>(), bvec_.tail<3>(), w_swing_rot_);
    }
  }

  // A foot on an edge turns about it as the swing-foot reference does (without one, it is damped).
  for (int k = 0; k < 2; ++k) {
    if (!on_edge[k]) continue;
    const Eigen::Vector3d w = sole_vel_[k].tail<3>();
    Eigen::Vector3d acc = -swing_kd_ * w;
    if (sw.foot == k) acc = swing_ang_acc(sw, k);
    acc -= sole_drift_[k].tail<3>();
    for (int i = 0; i < 2; ++i) {
      if (support_->edge[k][1 - i] == 0) continue;
      const auto row = Jrot_[k].row(i);  // this foot's: edge_contact() has just written it
      const double target = Rsole_[k].col(i).dot(acc);
      p.H.topLeftCorner(nv_, nv_).noalias() += w_swing_ * row.transpose() * row;
      p.g.head(nv_).noalias() -= (w_swing_ * target) * row.transpose();
    }
  }

  // A rising swing leg's knee kept off its straight, singular pose (swing_knee.hpp).
  if (sw.foot >= 0 && sw.foot < 2 && !supported[sw.foot] && sw.vel[2] > 0) {
    const JointDesc& jd = m.description.joints[knee_[sw.foot]];
    double wk, acc;
    swing_knee_.evaluate(s.q[knee_[sw.foot]] - jd.lower, s.qd[knee_[sw.foot]], wk, acc);
    if (wk > 0) {
      p.H(jd.vadr, jd.vadr) += wk;
      p.g[jd.vadr] -= wk * acc;
      ++swing_knee_ticks_;
    }
  }

  // Joint posture: ξ̈_j = K_P (q_ref − q) − K_D q̇, and the W3 / W4 regularisation.
  for (int j = 0; j < nj_; ++j) {
    const int r = m.description.joints[j].vadr;
    p.H(r, r) += w_posture_;
    p.g[r] -= w_posture_ * (posture_kp_ * (qref_[j] - s.q[j]) - posture_kd_ * s.qd[j]);
  }
  p.H.diagonal().head(nv_).array() += w_acc_;
  p.H.diagonal().tail(nb_).array() += w_force_;

  // Status for logs: measured CoM, reference, ZMP of the measured foot wrenches: the ground's
  // wrenches at the soles of the feet in contact (contact estimator) or, unconnected, the raw F/T
  // of the feet loaded over 10 N (an airborne foot's F/T reads its own weight and inertia).
  TaskSetStatus& st = *status_;
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M0 = Eigen::Vector3d::Zero();
  double z0 = 0;
  int nsup = 0;
  const bool estimated = contact_.connected() && contact_->valid;
  for (int k = 0; k < 2; ++k) {
    const FrameRef& at = estimated ? sole_[k] : ft_[k];
    const Eigen::Matrix3d Rs = frame_rotation(m, d, at);
    const Eigen::Vector3d ps = frame_position(m, d, at);
    const auto& wf = estimated ? contact_->foot[k].force : s.foot_wrench[k].force;
    const auto& wt = estimated ? contact_->foot[k].torque : s.foot_wrench[k].torque;
    const Eigen::Vector3d fk = Rs * Eigen::Vector3d(wf.data());
    const Eigen::Vector3d tk = Rs * Eigen::Vector3d(wt.data());
    st.foot_fz[k] = wf[2];
    if (estimated ? contact_->foot[k].contact : s.foot_wrench[k].force[2] > 10.0) {
      F += fk;
      M0 += tk + ps.cross(fk);
      z0 += sole_pos_[k].z();
      ++nsup;
    }
  }
  z0 = nsup ? z0 / nsup : 0.0;
  if (F.z() > 1.0) {
    st.zmp = {(z0 * F.x() - M0.y()) / F.z(), (M0.x() + z0 * F.y()) / F.z(), z0};
  }
  for (int i = 0; i < 3; ++i) {
    st.com[i] = c[i];
    st.com_vel[i] = c_dot[i];
    st.com_ref[i] = cd[i];
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& pos = sole_pos_[k];
    const Vector6d& vel = sole_vel_[k];
    const Eigen::Matrix3d& R = Rsole_[k];
    const bool swinging = sw.foot == k && !supported[k];
    if (!swinging && held_swing_[k]) foot_hold_[k] = pos;  // touchdown: hold where it landed
    if (!started_hold_) foot_hold_[k] = pos;
    held_swing_[k] = swinging;
    for (int i = 0; i < 3; ++i) {
      st.foot_pos[k][i] = pos[i];
      st.foot_vel[k][i] = vel[i];
      st.foot_des[k][i] = swinging ? sw.pos[i] : foot_hold_[k][i];
      st.foot_des_vel[k][i] = swinging ? sw.vel[i] : 0.0;
    }
    // Roll-pitch-yaw (x-y-z fixed axes) of the sole.
    st.foot_rpy[k] = {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                      std::atan2(R(1, 0), R(0, 0))};
  }
  started_hold_ = true;
}

void TaskSet::summarize(Summary& s) const { s.set("swing_knee_ticks", swing_knee_ticks_); }

}  // namespace wbc::plugins
