#include "lipm_planner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "wbc/error.hpp"

namespace wbc::plugins {

void LipmPlanner::declare(Interface& io) {
  io.doc("LIPM preview-control walking pattern: footsteps, CoM, swing feet, support phases");
  io.input("state", state_);
  io.input("contact", contact_).optional()
      .doc("the feet's contact (contact estimator); connected: the plan waits for a late touchdown");
  io.output("com_ref", com_ref_).doc("CoM position, velocity, acceleration and ZMP reference");
  io.output("support", support_).doc("support phase, feet in support, step index");
  io.output("swing_ref", swing_).doc("swing-foot sole reference");
  io.output("footstep_plan", footsteps_out_).doc("the plan's footsteps (for displays), set at configure");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("steps", steps_, 6).range(1, 1000).doc("number of footsteps");
  io.param("stride", stride_, 0.35).unit("m").range(-0.6, 0.6).doc("advance of each footstep along x");
  io.param("step_time", step_time_, 0.7).unit("s").range(0.2, 5).doc("duration of one step");
  io.param("double_support_time", ds_time_, 0.14).unit("s").range(0.01, 4).doc("double support of a step");
  io.param("initial_double_support", initial_ds_, 1.0).unit("s").range(0.1, 10)
      .doc("double support before the first step");
  io.param("settle_time", settle_, 2.0).unit("s").range(0, 100).doc("standing after the last step");
  io.param("lift_height", lift_, 0.12).unit("m").range(0, 0.4).doc("swing-foot apex above the higher end");
  io.param("touchdown_velocity", touchdown_velocity_, -0.1).unit("m/s").range(-2, 0)
      .doc("planned vertical sole velocity at touchdown");
  io.param("landing_height", landing_height_, 0.0).unit("m").range(0, 0.4)
      .doc("the swing foot is over its footstep this high above it and comes down vertically from there");
  io.param("apex_phase", apex_phase_, 0.5).range(0.2, 0.8)
      .doc("fraction of the swing at which the foot is at its apex (earlier: a longer, slower descent)");
  io.param("heel_pitch", heel_pitch_, 4.0).unit("deg").range(0, 20)
      .doc("toe-up pitch of the swing foot over the descent (back to flat at touchdown): an early contact meets the heel first");
  io.param("first_foot", first_foot_, "left").choices({"left", "right"}).doc("foot of the first step");
  io.param("preview_time", preview_time_, 1.6).unit("s").range(0.1, 5).doc("preview horizon");
  io.param("qe", qe_, 1.0).range(1e-12, 1e12).doc("preview control: weight of the ZMP error");
  io.param("r", r_, 1e-6).range(1e-15, 1e12).doc("preview control: weight of the CoM jerk");
  io.param("descent_speed", descent_speed_, 0.3).unit("m/s").range(0.01, 2)
      .doc("late contact: the sole's descent below a footstep it has not found");
  io.param("max_wait", max_wait_, 0.4).unit("s").range(0, 5).doc("late contact: the longest the plan waits");
  io.param("max_extension", max_extension_, 0.08).unit("m").range(0, 0.3)
      .doc("late contact: how far below the footstep the sole seeks the ground");
  io.param("com_height", com_height_, 0.0).unit("m").range(0, 3)
      .doc("LIPM height above the soles; 0: from the standing posture");
}

void LipmPlanner::configure() {
  if (ds_time_ >= step_time_) throw ParamError("double_support_time", "must be shorter than step_time");
  model_ = build_model(load_robot_parameter(robot_file_));
  data_ = std::make_unique<Data>(model_);
  q_.setZero(model_.nq);
  v_.setZero(model_.nv);
  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = model_.description.feet[k];
    sole_[k] = model_.frame(model_.description.sites[f.sole_site].name);
    corners_[k].clear();
    for (const Eigen::Vector3d& c : f.contacts) corners_[k].push_back(FrameRef{f.body, c, Eigen::Matrix3d::Identity()});
  }
  dt_ = period();
  first_ = first_foot_ == "left" ? 0 : 1;
  const double plan_time = initial_ds_ + steps_ * step_time_ + settle_ + preview_time_ + 1.0;
  zmp_.assign(static_cast<size_t>(std::ceil(plan_time / dt_)) + 2, Eigen::Vector2d::Zero());
  targets_.assign(steps_, Eigen::Vector3d::Zero());
  step_foot_.assign(steps_, 0);
  // The preview gains need the CoM height: from the parameter, or from the standing keyframe.
  forward_kinematics(model_, *data_, model_.description.q_stand);
  double sole_z = 0;
  for (int k = 0; k < 2; ++k) sole_z += sole_position(k).z() / 2;
  zc_ = com_height_ > 0 ? com_height_ : data_->com.z() - sole_z;
  gains_ = compute_preview_gains(dt_, zc_, -model_.gravity.z(), preview_time_, qe_, r_);
  // What configure computes must be finite (a NaN gain is a NaN CoM reference from the first tick).
  bool finite = std::isfinite(gains_.Gi) && std::isfinite(gains_.Gtail) && gains_.Gx.allFinite() && std::isfinite(zc_);
  for (double g : gains_.Gp) finite = finite && std::isfinite(g);
  if (!finite)
    throw ParamError(qe_ >= r_ ? "qe" : "r", "the preview gains are not finite with qe = " + Summary::number(qe_) +
                                                 ", r = " + Summary::number(r_) + ", preview_time = " +
                                                 Summary::number(preview_time_) + " s");
}

// The height of the sole's lowest corner (after forward_kinematics): where a tilted foot touches.
double LipmPlanner::lowest_sole_point(int foot) const {
  double z = std::numeric_limits<double>::infinity();
  for (const FrameRef& c : corners_[foot]) z = std::min(z, frame_position(model_, *data_, c).z());
  return z;
}

Eigen::Vector3d LipmPlanner::sole_position(int foot) const { return frame_position(model_, *data_, sole_[foot]); }

void LipmPlanner::make_plan(const RobotState& s) {
  state_to_configuration(model_.description, s, q_, nullptr);
  forward_kinematics(model_, *data_, q_);
  com0_ = data_->com;
  base0_ = Eigen::Vector3d(s.base_pos[0], s.base_pos[1], s.base_pos[2]);
  for (int k = 0; k < 2; ++k) {
    foot_pos_[k] = sole_position(k);
    const Eigen::Matrix3d R = frame_rotation(model_, *data_, sole_[k]);
    foot_quat_[k] = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(R(1, 0), R(0, 0)), Eigen::Vector3d::UnitZ()));
  }
  ground_z_ = 0.5 * (foot_pos_[0].z() + foot_pos_[1].z());
  const double x0 = 0.5 * (foot_pos_[0].x() + foot_pos_[1].x());
  Eigen::Vector3d pos[2] = {foot_pos_[0], foot_pos_[1]};
  for (int k = 0; k < steps_; ++k) {
    const int f = (first_ + k) % 2;
    step_foot_[k] = f;
    const double x = x0 + (k + 1 < steps_ ? k + 1 : std::max(k, 0)) * stride_;
    targets_[k] = Eigen::Vector3d(steps_ == 1 ? x0 + stride_ : x, pos[f].y(), ground_z_);
    pos[f] = targets_[k];
  }
  footsteps_out_->steps.resize(steps_);
  for (int k = 0; k < steps_; ++k)
    footsteps_out_->steps[k] = {step_foot_[k], {targets_[k].x(), targets_[k].y(), targets_[k].z()}};
  // ZMP reference per tick: ramps in double support, the support foot in single support.
  auto xy = [](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.x(), p.y()); };
  // Transitions follow a smoothstep (zero rate at both ends): the ZMP reference is C1, so the
  // LIPM starts and changes support without jerk spikes.
  auto smooth = [](double a) { return a * a * (3.0 - 2.0 * a); };
  Eigen::Vector2d feet[2] = {xy(foot_pos_[0]), xy(foot_pos_[1])};
  const double tss = step_time_ - ds_time_;
  for (size_t i = 0; i < zmp_.size(); ++i) {
    const double t = static_cast<double>(i) * dt_;
    Eigen::Vector2d f[2] = {feet[0], feet[1]};
    Eigen::Vector2d z;
    if (t < initial_ds_) {
      // From under the CoM (where the ZMP of the standing robot is) to the first support foot.
      const double a = smooth(t / initial_ds_);
      const Eigen::Vector2d start(com0_.x(), com0_.y());
      z = start + a * (f[1 - first_] - start);
    } else {
      const int k = std::min(static_cast<int>((t - initial_ds_) / step_time_), steps_);
      for (int j = 0; j < k; ++j) f[step_foot_[j]] = xy(targets_[j]);
      if (k >= steps_) {
        z = 0.5 * (f[0] + f[1]);
      } else {
        const double ts = t - initial_ds_ - k * step_time_;
        const Eigen::Vector2d support = f[1 - step_foot_[k]];
        if (ts < tss) {
          z = support;
        } else {
          const double a = smooth((ts - tss) / ds_time_);
          const Eigen::Vector2d next = k + 1 < steps_ ? xy(targets_[k]) : 0.5 * (support + xy(targets_[k]));
          z = support + a * (next - support);
        }
      }
    }
    zmp_[i] = z;
  }
  lipm_x_ << com0_.x(), 0, 0;
  lipm_y_ << com0_.y(), 0, 0;
  // Pre-roll: run the preview controller through `preview_time` of standing before t = 0, so it
  // has anticipated the first ZMP move the way it anticipates every later one (starting it at
  // rest with the move inside its horizon gives a jerk transient).
  const long pre = static_cast<long>(gains_.Gp.size());
  for (long k = -pre; k < 0; ++k) preview_step(k);
  end_tick_ = std::llround((initial_ds_ + steps_ * step_time_ + settle_) / dt_);
}

Eigen::Vector2d LipmPlanner::zmp_at(long i) const {
  if (i < 0) return Eigen::Vector2d(com0_.x(), com0_.y());  // standing before the plan
  return zmp_[std::min(i, static_cast<long>(zmp_.size()) - 1)];
}

// One step of the preview servo from tick k to k + 1 (both axes).
void LipmPlanner::preview_step(long k) {
  const Eigen::Vector2d pk = zmp_at(k);
  err_x_ += gains_.C.dot(lipm_x_) - pk.x();
  err_y_ += gains_.C.dot(lipm_y_) - pk.y();
  double preview_x = 0, preview_y = 0;
  const int N = static_cast<int>(gains_.Gp.size());
  for (int j = 1; j <= N; ++j) {
    const Eigen::Vector2d p = zmp_at(k + j);
    preview_x += gains_.Gp[j - 1] * p.x();
    preview_y += gains_.Gp[j - 1] * p.y();
  }
  const Eigen::Vector2d pN = zmp_at(k + N);
  preview_x += gains_.Gtail * pN.x();
  preview_y += gains_.Gtail * pN.y();
  const double ux = -gains_.Gi * err_x_ - gains_.Gx.dot(lipm_x_) - preview_x;
  const double uy = -gains_.Gi * err_y_ - gains_.Gx.dot(lipm_y_) - preview_y;
  lipm_x_ = gains_.A * lipm_x_ + gains_.B * ux;
  lipm_y_ = gains_.A * lipm_y_ + gains_.B * uy;
}

// How far the CoM goes down for a foot `depth` below its footstep: depth − w/2 beyond w, and
// depth² / 2w up to it (so that it starts at zero rate), w = kComLoweringBlend.
double LipmPlanner::com_lowering(double depth) {
  const double w = kComLoweringBlend;
  if (depth <= 0) return 0;
  return depth < w ? depth * depth / (2 * w) : depth - w / 2;
}
double LipmPlanner::com_lowering_slope(double depth) {
  return depth <= 0 ? 0 : std::min(depth / kComLoweringBlend, 1.0);
}
double LipmPlanner::com_lowering_curvature(double depth) {
  return depth <= 0 || depth >= kComLoweringBlend ? 0 : 1 / kComLoweringBlend;
}

Eigen::Vector2d LipmPlanner::zmp_reference(double t) const {
  const long i = std::clamp<long>(std::lround(t / dt_), 0, static_cast<long>(zmp_.size()) - 1);
  return zmp_[i];
}

void LipmPlanner::start() {
  // The plan and the preview pre-roll (~3 ms) from the initial state, before the loop starts.
  make_plan(*state_);
}

void LipmPlanner::update(const Tick& tick) {
  const RobotState& s = *state_;
  const double tss = step_time_ - ds_time_;
  auto step_at = [&](double t) { return t < initial_ds_ ? -1 : static_cast<int>((t - initial_ds_) / step_time_); };
  const bool sensing = contact_.connected() && contact_->valid;
  // Late contact. A seeking foot that touches (or has waited `max_wait`) ends its wait; the depth
  // where it was found is kept for the CoM height.
  if (sensing && waiting_step_ >= 0) {
    const int f = step_foot_[waiting_step_];
    const double waited = static_cast<double>(late_ticks_) * dt_;
    if (contact_->foot[f].contact || waited >= max_wait_) {
      longest_wait_ = std::max(longest_wait_, waited);
      state_to_configuration(model_.description, s, q_, nullptr);
      forward_kinematics(model_, *data_, q_);
      // The CoM follows the sole centre's depth (the heel touches first, ~7 mm lower); the summary
      // reports the lowest point, where the ground is.
      landed_depth_[f] = std::max(0.0, targets_[waiting_step_].z() - sole_position(f).z());
      deepest_found_ = std::max(deepest_found_, targets_[waiting_step_].z() - lowest_sole_point(f));
      waiting_step_ = -1;
    }
  }
  // Still seeking `kLateDoubleSupport` before its double support ends: the plan stays there, so
  // that the foot, once found, takes the weight over that much double support.
  auto past_hold = [&](double t) {
    return t - initial_ds_ - waiting_step_ * step_time_ > step_time_ - std::min(kLateDoubleSupport, ds_time_);
  };
  if (waiting_step_ >= 0 && past_hold(tick.time - delay_time_)) {
    ++delay_;
    delay_time_ = static_cast<double>(delay_) * dt_;
  }
  // The plan's tick and time: the wall clock less the time spent waiting for late contacts.
  const long k = static_cast<long>(tick.index) - delay_;
  const double t = tick.time - delay_time_;
  const int step = step_at(t);
  const bool in_plan = step >= 0 && step < steps_;
  const double ts = in_plan ? t - initial_ds_ - step * step_time_ : 0.0;
  if (sensing) {
    // At the first tick of a step's double support the foot that swung should touch. If it does
    // not, the plan goes on (a foot late by its tracking lag lands as planned) while the foot is
    // watched: once it is kPitDepth below its footstep, or kLateAfter has passed, without contact,
    // the ground is lower than planned and the foot seeks it from where it is.
    if (in_plan && ts >= tss && checked_touchdown_ < step) {
      const int f = step_foot_[step];
      checked_touchdown_ = step;
      landed_depth_[f] = 0;
      if (!contact_->foot[f].contact) {
        watch_step_ = step;
        late_ticks_ = 0;
      }
    }
    if (watch_step_ >= 0) {
      const int f = step_foot_[watch_step_];
      if (contact_->foot[f].contact) {
        watch_step_ = -1;
      } else {
        state_to_configuration(model_.description, s, q_, &v_);
        forward_velocities(model_, *data_, q_, v_);
        const FrameRef& sole = sole_[f];
        const double z = lowest_sole_point(f), vz = frame_velocity(model_, *data_, sole)[2];
        if (z < targets_[watch_step_].z() - kPitDepth || static_cast<double>(late_ticks_) * dt_ >= kLateAfter) {
          waiting_step_ = watch_step_;
          watch_step_ = -1;
          seek_z0_ = frame_position(model_, *data_, sole).z();
          seek_v0_ = std::min(vz, 0.0);
          seek_ticks_ = 0;
          ++late_contacts_;
        }
      }
    }
  }
  const bool waiting = waiting_step_ >= 0;

  const Eigen::Vector2d pk = zmp_at(k);
  CentroidalReference& r = *com_ref_;
  r.valid = true;
  r.com = {lipm_x_[0], lipm_y_[0], com0_.z() + com_off_};
  r.com_vel = {lipm_x_[1], lipm_y_[1], com_off_vel_};
  r.com_acc = {lipm_x_[2], lipm_y_[2], com_off_acc_};
  r.zmp = {pk.x(), pk.y(), ground_z_};
  preview_step(k);

  // Support phase and swing foot.
  Support& sup = *support_;
  SwingFootReference& sw = *swing_;
  sup.valid = true;
  sw.foot = -1;
  sup.step = std::max(step, 0);
  sup.plan_done = step >= steps_;
  sup.in_support = {true, true};
  sup.phase = SupportPhase::Double;
  // The CoM height offset's target (position, velocity, acceleration): down by the depth of the
  // lower foot in support (a foot that climbs out of a pit no longer holds the CoM down).
  Eigen::Vector3d com_target(-com_lowering(std::max(landed_depth_[0], landed_depth_[1])), 0, 0);
  if (in_plan && (ts < tss || waiting)) {
    const int f = step_foot_[step];
    if (swing_step_ != step) {  // lift-off: plan from the foot's actual pose
      state_to_configuration(model_.description, s, q_, nullptr);
      forward_kinematics(model_, *data_, q_);
      swing_traj_.plan(sole_position(f), targets_[step], tss, lift_, touchdown_velocity_, heel_pitch_ * M_PI / 180.0,
                       landing_height_, apex_phase_);
      swing_step_ = step;
    }
    sup.in_support[f] = false;
    sup.phase = f == 0 ? SupportPhase::RightSupport : SupportPhase::LeftSupport;
    Eigen::Vector3d p, v, a;
    if (waiting) {
      const double tau = static_cast<double>(seek_ticks_) * dt_;
      swing_traj_.eval_seek(tau, seek_z0_, seek_v0_, descent_speed_, targets_[step].z() - max_extension_, p, v, a);
      // The CoM goes down with the seeking sole (after a smooth start), so that the leg meets the
      // ground bent, not stretched.
      const double depth = targets_[step].z() - p.z(), rate = -v.z(), acc = -a.z();
      const double g1 = com_lowering_slope(depth);
      com_target = {-com_lowering(depth), -g1 * rate, -(g1 * acc + com_lowering_curvature(depth) * rate * rate)};
    } else {
      swing_traj_.eval(ts, p, v, a);
      com_target[0] = -com_lowering(landed_depth_[1 - f]);
    }
    sw.foot = f;
    sw.phase = waiting ? 1.0 : ts / tss;
    for (int i = 0; i < 3; ++i) {
      sw.pos[i] = p[i];
      sw.vel[i] = v[i];
      sw.acc[i] = a[i];
    }
    // Toe up about the sole's y axis (a negative pitch) for the heel strike.
    const Eigen::Quaterniond& qt = foot_quat_[f];
    double th, th_d, th_dd;
    if (waiting) swing_traj_.eval_seek_pitch(static_cast<double>(seek_ticks_) * dt_, th, th_d, th_dd);
    else swing_traj_.eval_pitch(ts, th, th_d, th_dd);
    const Eigen::Vector3d yaxis = qt * Eigen::Vector3d::UnitY();
    const Eigen::Quaterniond qf = Eigen::AngleAxisd(-th, yaxis) * qt;
    for (int i = 0; i < 3; ++i) {
      sw.ang_vel[i] = -th_d * yaxis[i];
      sw.ang_acc[i] = -th_dd * yaxis[i];
    }
    sw.touchdown_quat = {qt.w(), qt.x(), qt.y(), qt.z()};
    sw.quat = {qf.w(), qf.x(), qf.y(), qf.z()};
  }
  // A step is completed when its foot is on the ground at the end of the following double
  // support.
  for (int j = checked_step_ + 1; j < steps_; ++j) {
    const long due = std::llround((initial_ds_ + (j + 1) * step_time_) / dt_) - 1;
    if (k < due) break;
    if (s.foot_contact[step_foot_[j]]) ++steps_completed_;
    checked_step_ = j;
  }
  phase_text_.store(sup.plan_done                           ? "standing after the plan"
                    : waiting                                 ? "waiting for a late contact"
                    : sup.phase == SupportPhase::LeftSupport  ? "left support"
                    : sup.phase == SupportPhase::RightSupport ? "right support"
                                                              : "double support",
                    std::memory_order_relaxed);
  if (contact_.connected()) {  // the CoM height follows the lower foot, for the next tick
    const double w = kComHeightRate;
    com_off_acc_ = std::clamp(com_target[2] + w * w * (com_target[0] - com_off_) + 2 * w * (com_target[1] - com_off_vel_),
                              -kComAccMax, kComAccMax);
    com_off_vel_ += com_off_acc_ * dt_;
    com_off_ += com_off_vel_ * dt_;
  }
  if (waiting) ++seek_ticks_;
  if (waiting || watch_step_ >= 0) ++late_ticks_;
  if (!waiting && k + 1 >= end_tick_) {
    tick.request_stop("plan done");
  }
}

void LipmPlanner::summarize(Summary& s) const {
  s.set("steps_planned", steps_);
  s.set("steps_completed", steps_completed_);
  const double advance = steps_ == 1 ? stride_ : (steps_ - 1) * stride_;
  s.set("planned_final_base_pos", std::vector<double>{base0_.x() + advance, base0_.y(), base0_.z()});
  s.set("lipm_com_height_m", zc_);
  // The plan's footsteps (the footstep_plan output), for wbc_render's footprints.
  std::string steps = "[";
  for (const auto& f : footsteps_out_->steps)
    steps += (steps.size() > 1 ? ", " : "") + std::string("{\"foot\": \"") + (f.foot == 0 ? "left" : "right") +
             "\", \"x\": " + Summary::number(f.pos[0]) + ", \"y\": " + Summary::number(f.pos[1]) +
             ", \"z\": " + Summary::number(f.pos[2]) + "}";
  s.set_json("planned_footsteps", steps + "]");
  if (contact_.connected()) {
    s.set("late_contacts", late_contacts_);
    s.set("late_contact_longest_wait_s", longest_wait_);
    s.set("late_contact_deepest_m", deepest_found_);
  }
}

}  // namespace wbc::plugins
