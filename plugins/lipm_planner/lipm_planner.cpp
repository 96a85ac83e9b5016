#include "lipm_planner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "footstep_check.hpp"
#include "footstep_file.hpp"
#include "straight_line.hpp"
#include "wbc/data_path.hpp"
#include "wbc/error.hpp"

namespace wbc::plugins {

void LipmPlanner::declare(Interface& io) {
  io.doc("LIPM preview-control walking pattern: footsteps, CoM, swing feet, support phases");
  io.input("state", state_);
  io.input("walk_command", command_).optional()
      .doc("walking command (vx, vy, yaw rate, walk/stop); connected: footsteps made online from it, sampled at each footstep");
  io.input("step_adjustment", adjust_).optional()
      .doc("a stabiliser's move of a footstep (connected with a delay): the ZMP reference goes through it");
  io.input("contact", contact_).optional()
      .doc("the feet's contact (contact estimator); connected: the plan waits for a late touchdown");
  io.output("com_ref", com_ref_).doc("CoM position, velocity, acceleration and ZMP reference");
  io.output("support", support_).doc("support phase, feet in support, step index");
  io.output("swing_ref", swing_).doc("swing-foot sole reference");
  io.output("footstep_plan", footsteps_out_).doc("the plan's footsteps (for displays), set at configure");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("footsteps", footsteps_file_, "")
      .doc("footstep plan file (configs/footsteps/*.xml); empty: straight along x by steps, stride, first_foot");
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
  io.param("heel_pitch_swing", heel_pitch_swing_, 0.56).unit("s").range(0, 10)
      .doc("the single-support duration heel_pitch is for: a shorter swing, descending faster, turns its toe up by "
           "heel_pitch x heel_pitch_swing / its duration, so that an early contact's toe meets the ground as long "
           "after its heel (0: heel_pitch at any duration)");
  io.param("first_foot", first_foot_, "left").choices({"left", "right"}).doc("foot of the first step");
  io.param("preview_time", preview_time_, 1.6).unit("s").range(0.1, 5).doc("preview horizon");
  io.param("qe", qe_, 1.0).range(1e-12, 1e12).doc("preview control: weight of the ZMP error");
  io.param("r", r_, 1e-6).range(1e-15, 1e12).doc("preview control: weight of the CoM jerk");
  io.param("descent_speed", descent_speed_, 0.3).unit("m/s").range(0.01, 2)
      .doc("late contact: the sole's descent below a footstep it has not found");
  io.param("max_wait", max_wait_, 0.4).unit("s").range(0, 5).doc("late contact: the longest the plan waits");
  io.param("max_extension", max_extension_, 0.08).unit("m").range(0, 0.3)
      .doc("late contact: how far below the footstep the sole seeks the ground");
  io.param("max_reach", max_reach_, 0.6).unit("m").range(0.05, 2)
      .doc("a plan's check: horizontal distance between the feet after a step");
  io.param("max_turn", max_turn_deg_, 45.0).unit("deg").range(0, 180)
      .doc("a plan's check: a foot's turn in one step, and the angle between the feet");
  io.param("max_rise", max_rise_, 0.2).unit("m").range(0, 1).doc("a plan's check: height between the feet");
  io.param("max_steps", max_steps_, 400).range(2, 100000).doc("online: the most footsteps of a run");
  io.param("max_speed", max_speed_, 0.35).unit("m/s").range(0, 2).doc("online: |vx| limit");
  io.param("max_side_speed", max_side_speed_, 0.15).unit("m/s").range(0, 1).doc("online: |vy| limit");
  io.param("max_yaw_rate", max_yaw_rate_deg_, 30.0).unit("deg/s").range(0, 180).doc("online: |yaw rate| limit");
  io.param("max_acceleration", max_acceleration_, 0.5).unit("m/s^2").range(0.01, 10)
      .doc("online: change of vx, vy from one footstep to the next, over its step time");
  io.param("late_contact", late_contact_, true)
      .doc("with the contact connected: a foot without contact at its planned touchdown seeks the ground "
           "while the plan waits (false: the contact is read for reanchor only)");
  io.param("reanchor", reanchor_, true)
      .doc("with the contact connected: a foot that lands so far off its footstep that the footstep's centre "
           "is not on its sole (an edge caught it early) takes its support's ZMP reference onto the sole");
  io.param("reanchor_margin", reanchor_margin_, 0.03).unit("m").range(0, 0.05)
      .doc("reanchor: the ZMP reference's least distance inside the landed sole's borders (in the sole's plane)");
  io.param("replan_from_state", replan_from_state_, true)
      .doc("a footstep a stabiliser moved: the LIPM plan starts again from the measured CoM");
  io.param("com_height", com_height_, 0.0).unit("m").range(0, 3)
      .doc("LIPM and walking CoM height above the soles (reached over the initial double support); 0: the standing CoM's, lowered for reach");
  io.param("max_com_reach", max_com_reach_, 0.91).unit("m").range(0, 3)
      .doc("with com_height 0: the CoM height is lowered until the planned CoM is at most this far from each sole it lifts (online: walking at max_speed; 0: never)");
  io.param("max_com_lowering", max_com_lowering_, 0.08).unit("m").range(0, 0.5)
      .doc("the most max_com_reach lowers the CoM height");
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
    // The sole's footprint in its own frame, and that footprint reanchor_margin inside its borders.
    Eigen::Vector2d mid, half;
    sole_footprint(model_.description, k, mid, half);
    if (reanchor_ && (half.array() <= reanchor_margin_).any())
      throw ParamError("reanchor_margin", "leaves nothing of the sole (" + Summary::number(reanchor_margin_) + " m)");
    for (int m = 0; m < 2; ++m) {
      const Eigen::Vector2d h = half.array() - (m ? reanchor_margin_ : 0.0);
      footprint_[k][m] = {mid + Eigen::Vector2d(h.x(), h.y()), mid + Eigen::Vector2d(-h.x(), h.y()),
                          mid + Eigen::Vector2d(-h.x(), -h.y()), mid + Eigen::Vector2d(h.x(), -h.y())};
    }
  }
  dt_ = period();
  first_ = first_foot_ == "left" ? 0 : 1;
  forward_kinematics(model_, *data_, model_.description.q_stand);
  load_plan();
  const double plan_time = step_start(steps_) + settle_ + preview_time_ + 1.0;
  zmp_.assign(static_cast<size_t>(std::ceil(plan_time / dt_)) + 2, Eigen::Vector2d::Zero());
  yaw_before_.assign(steps_ + 1, {0.0, 0.0});
  // The preview gains need the CoM height: from the parameter, or from the standing keyframe.
  double sole_z = 0;
  for (int k = 0; k < 2; ++k) sole_z += sole_position(k).z() / 2;
  zc_ = com_height_ > 0 ? com_height_ : data_->com.z() - sole_z;
  gains_ = compute_preview_gains(dt_, zc_, -model_.gravity.z(), preview_time_, qe_, r_);
  if (online_ && com_height_ <= 0 && max_com_reach_ > 0) lower_for_commands();
  // What configure computes must be finite (a NaN gain is a NaN CoM reference from the first tick).
  bool finite = std::isfinite(gains_.Gi) && std::isfinite(gains_.Gtail) && gains_.Gx.allFinite() && std::isfinite(zc_);
  for (double g : gains_.Gp) finite = finite && std::isfinite(g);
  if (!finite)
    throw ParamError(qe_ >= r_ ? "qe" : "r", "the preview gains are not finite with qe = " + Summary::number(qe_) +
                                                 ", r = " + Summary::number(r_) + ", preview_time = " +
                                                 Summary::number(preview_time_) + " s");
}

void LipmPlanner::load_plan() {
  online_ = command_.connected();
  if (online_ && !footsteps_file_.empty())
    throw ParamError("footsteps", "a footstep file and a connected walk_command exclude each other");
  if (online_) {
    // Room for every footstep a run may make; steps_ counts those made so far (at start).
    steps_ = max_steps_;
    plan_.assign(steps_, Footstep{});
    for (int k = 0; k < steps_; ++k) {
      plan_[k].foot = (first_ + k) % 2;
      plan_[k].step_time = step_time_;
      plan_[k].double_support_time = ds_time_;
    }
    mid_.assign(steps_ + 1, Eigen::Vector3d::Zero());
    preview_steps_ = static_cast<int>(std::ceil((preview_time_ + step_time_) / step_time_)) + 1;
    footsteps_out_->steps.reserve(steps_);
    step_from_z_.reserve(steps_);  // so that a plan made in the loop (at the first walk) allocates nothing
    height_keys_.reserve(4);
  } else if (footsteps_file_.empty()) {
    plan_.assign(steps_, Footstep{});
    for (int k = 0; k < steps_; ++k) {
      plan_[k].foot = (first_ + k) % 2;
      plan_[k].step_time = step_time_;
      plan_[k].double_support_time = ds_time_;
    }
  } else {
    const std::string path = find_data_file(footsteps_file_);
    if (path.empty())
      throw ParamError("footsteps", "footstep file '" + footsteps_file_ + "' not found (looked in " +
                                        data_search_text(footsteps_file_) + ")");
    FootstepLimits limits;
    limits.max_reach = max_reach_;
    limits.max_yaw_change = max_turn_deg_ * M_PI / 180.0;
    limits.max_height_change = max_rise_;
    sole_footprint(model_.description, 0, limits.sole_centre, limits.sole_half_size);
    try {
      plan_ = load_footstep_file(path, step_time_, ds_time_);
      // Checked from the feet of the standing keyframe, where the robot starts.
      Footstep start[2];
      for (int k = 0; k < 2; ++k) {
        start[k].pos = sole_position(k);
        start[k].yaw = sole_yaw(k);
      }
      check_footsteps(plan_, start, limits, path);
    } catch (const ConfigError& e) {
      throw ParamError("footsteps", e.what());
    }
    steps_ = static_cast<int>(plan_.size());
  }
  run_first_.assign(1, 0);
  run_start_.assign(1, 0.0);
  for (int k = 1; k < steps_; ++k) {
    if (plan_[k].step_time == plan_[k - 1].step_time) continue;
    const double start = step_start(k) - initial_ds_;
    run_first_.push_back(k);
    run_start_.push_back(start);
  }
  closes_.assign(static_cast<size_t>(steps_), 0);
  moved_.assign(static_cast<size_t>(steps_), Eigen::Vector2d::Zero());
  landed_off_.assign(static_cast<size_t>(steps_), Eigen::Vector2d::Zero());
  if (online_) {  // a run per walk after a stop, made in the loop: no allocation there
    run_first_.reserve(static_cast<size_t>(max_steps_));
    run_start_.reserve(static_cast<size_t>(max_steps_));
  }
}

int LipmPlanner::step_at(double t) const {
  if (t < initial_ds_) return -1;
  const double u = t - initial_ds_;
  const size_t i = static_cast<size_t>(std::upper_bound(run_start_.begin(), run_start_.end(), u) - run_start_.begin()) - 1;
  const int r = run_first_[i];
  int k = r + static_cast<int>((u - run_start_[i]) / plan_[r].step_time);
  if (i + 1 < run_first_.size()) k = std::min(k, run_first_[i + 1] - 1);
  return k;
}

// Both written as the plan of equal steps wrote them before there were runs (t0 + k·T, t − t0 −
// k·T, the run's start added last), so that such a plan keeps its bits.
double LipmPlanner::step_start(int k) const {
  const size_t i = static_cast<size_t>(std::upper_bound(run_first_.begin(), run_first_.end(), k) - run_first_.begin()) - 1;
  const int r = run_first_[i];
  return initial_ds_ + (k - r) * plan_[r].step_time + run_start_[i];
}

double LipmPlanner::time_in_step(double t, int k) const {
  const size_t i = static_cast<size_t>(std::upper_bound(run_first_.begin(), run_first_.end(), k) - run_first_.begin()) - 1;
  const int r = run_first_[i];
  return t - initial_ds_ - (k - r) * plan_[r].step_time - run_start_[i];
}

// The height of the sole's lowest corner (after forward_kinematics): where a tilted foot touches.
double LipmPlanner::lowest_sole_point(int foot) const {
  double z = std::numeric_limits<double>::infinity();
  for (const FrameRef& c : corners_[foot]) z = std::min(z, frame_position(model_, *data_, c).z());
  return z;
}

// The sole's footprint (margin 0) or that footprint reanchor_margin inside its borders (1) in the
// ground plane, where the sole stands (after forward_kinematics).
SupportPolygon LipmPlanner::sole_polygon(int foot, int margin) const {
  const Eigen::Vector3d p = frame_position(model_, *data_, sole_[foot]);
  const Eigen::Matrix3d R = frame_rotation(model_, *data_, sole_[foot]);
  Eigen::Vector2d pts[4];
  for (int i = 0; i < 4; ++i) pts[i] = p.head<2>() + R.topLeftCorner<2, 2>() * footprint_[foot][margin][i];
  return convex_hull(pts, 4);
}

Eigen::Vector3d LipmPlanner::sole_position(int foot) const { return frame_position(model_, *data_, sole_[foot]); }

double LipmPlanner::sole_yaw(int foot) const {
  const Eigen::Matrix3d R = frame_rotation(model_, *data_, sole_[foot]);
  return std::atan2(R(1, 0), R(0, 0));
}

void LipmPlanner::make_plan(const RobotState& s) {
  state_to_configuration(model_.description, s, q_, nullptr);
  forward_kinematics(model_, *data_, q_);
  com0_ = data_->com;
  base0_ = Eigen::Vector3d(s.base_pos[0], s.base_pos[1], s.base_pos[2]);
  heading0_ = quat_yaw(s.base_quat);
  Footstep start[2];
  for (int k = 0; k < 2; ++k) {
    foot_pos_[k] = sole_position(k);
    yaw0_[k] = sole_yaw(k);
    start[k].pos = foot_pos_[k];
    start[k].yaw = yaw0_[k];
  }
  ground_z_ = 0.5 * (foot_pos_[0].z() + foot_pos_[1].z());
  if (online_) {
    const Eigen::Vector3d mid = 0.5 * (foot_pos_[0] + foot_pos_[1]);
    const double yaw = yaw0_[1] + 0.5 * std::remainder(yaw0_[0] - yaw0_[1], 2 * M_PI);
    mid_[0] = Eigen::Vector3d(mid.x(), mid.y(), yaw);
    half_width_ = 0.5 * std::fabs((foot_pos_[0] - foot_pos_[1]).head<2>().dot(Eigen::Vector2d(-std::sin(yaw), std::cos(yaw))));
    cmd_.setZero();
    closed_ = false;
    sampled_step_ = -1;
    steps_ = 0;
    step_from_z_.assign(plan_.size(), ground_z_);
    sample_command();
    const int first = first_foot_for_command();
    for (size_t k = 0; k < plan_.size(); ++k) plan_[k].foot = static_cast<int>((first + k) % 2);
    replan_from(0);
  } else if (footsteps_file_.empty()) {
    plan_ = straight_line_footsteps(start, steps_, stride_, first_, ground_z_, step_time_, ds_time_);
  }
  // Each foot's yaw from its start, unwrapped step by step (a plan may turn all the way round).
  yaw_before_[0] = {0.0, 0.0};
  if (!online_)  // online, replan_from did it as it made them
    for (int k = 0; k < steps_; ++k) unwrap_yaw(k);
  // The support height's keys, from the standing feet.
  height_keys_.clear();
  height_keys_.push_back({0.0, ground_z_});
  double zf[2] = {foot_pos_[0].z(), foot_pos_[1].z()};
  auto key = [&](double t, double z) {
    if (t < height_keys_.back().t) height_keys_.back().t = t;  // an earlier change cuts the last short
    height_keys_.push_back({t, z});
  };
  if (!online_) step_from_z_.resize(steps_);
  for (int k = 0; k < steps_; ++k) {
    const int f = plan_[k].foot;
    step_from_z_[k] = zf[f];
    const double from = zf[1 - f], to = plan_[k].pos.z(), now = height_keys_.back().z;
    const double ss = step_start(k), ds = ss + single_support(k), end = step_start(k + 1);
    if (to > from + kLevel) {
      key(ds, now);
      key(end + (k + 1 < steps_ ? single_support(k + 1) : plan_[k].step_time), to);
    } else if (to < from - kLevel) {
      key(ss, now);
      key(ds, to);
    }
    zf[f] = to;
  }
  if (!online_) publish_footsteps(0);  // online, replan_from did
  fill_zmp(0);
  if (com_height_ <= 0 && max_com_reach_ > 0 && !online_) lower_for_reach();  // online: at configure
  // A LIPM height other than the standing CoM's (planner.com_height, or lowered for reach): the CoM
  // goes to it over the initial double support and walks there (a long stride needs it lower: the
  // trailing leg's reach).
  com_drop_ = com_height_ > 0 || reach_lowered_ ? (com0_.z() - ground_z_) - zc_ : 0.0;
  lipm_.x << com0_.x(), 0, 0;
  lipm_.y << com0_.y(), 0, 0;
  // Pre-roll: run the preview controller through `preview_time` of standing before t = 0, so it
  // has anticipated the first ZMP move the way it anticipates every later one (starting it at
  // rest with the move inside its horizon gives a jerk transient).
  const long pre = static_cast<long>(gains_.Gp.size());
  for (long k = -pre; k < 0; ++k) preview_step(k);
  end_tick_ = online_ && !closed_ ? std::numeric_limits<long long>::max() : std::llround((step_start(steps_) + settle_) / dt_);
}

// The plan's lift-offs (footstep k's foot lifts where its last footstep put it, at step_start(k))
// against max_com_reach. The search's servo steps kReachSearchTicks planner ticks at a time.
void LipmPlanner::lower_for_reach() {
  const double dt = kReachSearchTicks * dt_;
  std::vector<LiftOff> lifts;
  lifts.reserve(static_cast<size_t>(steps_));
  for (int k = 0; k < steps_; ++k) {
    Eigen::Vector2d p;
    double yaw;
    pose_before(plan_[k].foot, k, p, yaw);
    lifts.push_back({std::lround(step_start(k) / dt), p});
  }
  lower_to_reach(ZmpReference{zmp_, filled_, Eigen::Vector2d(com0_.x(), com0_.y()), kReachSearchTicks}, lifts);
}

// Online the footsteps are made as the commands come: the fastest walk the limits allow
// (max_speed straight on, from the keyframe's feet) chooses the height, at configure.
void LipmPlanner::lower_for_commands() {
  const double width = std::fabs(sole_position(0).y() - sole_position(1).y());
  const StraightWalk w =
      straight_walk(max_speed_ * step_time_, width, step_time_, ds_time_, initial_ds_, 8, kReachSearchTicks * dt_);
  lower_to_reach(ZmpReference{w.zmp, w.zmp.size(), Eigen::Vector2d::Zero()}, w.lifts);
}

// The LIPM height and its gains lowered if the standing height is out of reach.
void LipmPlanner::lower_to_reach(const ZmpReference& zmp, const std::vector<LiftOff>& lifts) {
  auto gains = [this](double z) {
    return compute_preview_gains(kReachSearchTicks * dt_, z, -model_.gravity.z(), preview_time_, qe_, r_);
  };
  const ReachHeight h = height_for_reach(zc_, max_com_reach_, max_com_lowering_, gains, zmp, lifts);
  liftoff_reach_ = h.reach;
  if (h.z == zc_) return;
  zc_ = h.z;
  gains_ = compute_preview_gains(dt_, zc_, -model_.gravity.z(), preview_time_, qe_, r_);
  reach_lowered_ = true;
}

void LipmPlanner::unwrap_yaw(int j) {
  const int f = plan_[j].foot;
  yaw_before_[j + 1] = yaw_before_[j];
  yaw_before_[j + 1][f] += std::remainder(plan_[j].yaw - (yaw0_[f] + yaw_before_[j][f]), 2 * M_PI);
}

void LipmPlanner::publish_footsteps(int first) {
  footsteps_out_->steps.resize(steps_);  // online within the capacity reserved at configure
  for (int k = first; k < steps_; ++k)
    footsteps_out_->steps[k] = {plan_[k].foot, {plan_[k].pos.x(), plan_[k].pos.y(), plan_[k].pos.z()}, plan_[k].yaw};
  ++footsteps_out_->revision;
}

void LipmPlanner::sample_command() {
  const WalkCommand& c = *command_;
  const double dv = max_acceleration_ * step_time_, w_max = max_yaw_rate_deg_ * M_PI / 180.0;
  const Eigen::Vector3d want = c.walk ? Eigen::Vector3d(c.vx, c.vy, c.yaw_rate) : Eigen::Vector3d::Zero();
  Eigen::Vector3d v(std::clamp(want.x(), -max_speed_, max_speed_), std::clamp(want.y(), -max_side_speed_, max_side_speed_),
                    std::clamp(want.z(), -w_max, w_max));
  v.x() = std::clamp(v.x(), cmd_.x() - dv, cmd_.x() + dv);
  v.y() = std::clamp(v.y(), cmd_.y() - dv, cmd_.y() + dv);
  if (v != want) ++commands_limited_;
  cmd_ = v;
  // A stop comes once the speed is down (within the acceleration limit): the next step closes.
  walk_ = c.walk || v.head<2>().norm() > 1e-12;
}

// The foot on the side the walk first moves to steps first (a side step or a turn to the right:
// the right foot); straight ahead or back, planner.first_foot.
int LipmPlanner::first_foot_for_command() const {
  const double side = cmd_.y() != 0 ? cmd_.y() : cmd_.z();
  return side > 0 ? 0 : side < 0 ? 1 : first_;
}

void LipmPlanner::pose_before(int foot, int j, Eigen::Vector2d& p, double& yaw) const {
  int i = j - 1;
  while (i >= 0 && plan_[i].foot != foot) --i;  // one back while the feet alternate
  p = i >= 0 ? Eigen::Vector2d(plan_[i].pos.head<2>()) : Eigen::Vector2d(foot_pos_[foot].head<2>());
  yaw = yaw0_[foot] + yaw_before_[j][foot];
}

bool LipmPlanner::restart_walk(long k) {
  const int s0 = steps_;
  // The robot stands on for a preview horizon (the preview sees the weight shift coming a horizon
  // ahead, so the CoM reference starts moving at once, without a jump or a jerk), then shifts its
  // weight to the first support foot over a step's double support, and the first footstep starts.
  const long horizon = static_cast<long>(gains_.Gp.size());
  const double first_start = static_cast<double>(k + horizon) * dt_ + ds_time_;
  // Room for the footsteps the preview needs and a close.
  const double need = first_start + (preview_steps_ + 2) * step_time_ + settle_;
  if (s0 + preview_steps_ + 2 > max_steps_ ||
      static_cast<size_t>(std::llround(need / dt_)) + gains_.Gp.size() + 2 > zmp_.size()) {
    if (!refused_) ++restarts_refused_;  // once per stop
    refused_ = true;
    return false;
  }
  closes_[s0 - 1] = 1;
  run_first_.push_back(s0);  // within the capacity reserved at configure
  run_start_.push_back(first_start - initial_ds_);  // step_start adds initial_ds_
  closed_ = false;
  stand_ticks_ = 0;
  end_tick_ = std::numeric_limits<long long>::max();
  sample_command();
  const int first = first_foot_for_command();
  for (int j = s0; j < max_steps_; ++j) plan_[j].foot = (first + j - s0) % 2;
  sampled_step_ = s0 - 1;  // sampled now; again at its first footstep's start, as at the first walk
  replan_from(s0, k);       // the ZMP from k: standing, the weight shift, the footsteps
  ++restarts_;
  return true;
}

void LipmPlanner::replan_from(int first, long fill_from) {
  const double T = step_time_, turn_max = max_turn_deg_ * M_PI / 180.0;
  // The other foot's planned pose before footstep j.
  auto other = [&](int j, Eigen::Vector2d& p, double& yaw) { pose_before(1 - plan_[j].foot, j, p, yaw); };
  // Footstep j beside the ideal mid-point after it, mid_[j + 1] (standing half-width to its side,
  // its yaw); a foot that would close on the other (toes converging, or nearer than the standing
  // width: the trailing foot of a side step or a turn) is put parallel at the standing width
  // instead. The ideal path keeps integrating; the feet follow it within a step's share.
  auto place = [&](int j, const Eigen::Vector3d& n) {
    Footstep& s = plan_[j];
    const double sgn = s.foot == 0 ? 1.0 : -1.0;
    Eigen::Vector2d po;
    double yo;
    other(j, po, yo);
    double yaw = n.z();
    if (sgn * std::remainder(yaw - yo, 2 * M_PI) < 0) yaw = yo;
    yaw = yo + std::clamp(std::remainder(yaw - yo, 2 * M_PI), -turn_max, turn_max);
    const Eigen::Vector2d lateral(-std::sin(n.z()), std::cos(n.z())), ahead(std::cos(n.z()), std::sin(n.z()));
    Eigen::Vector2d p = n.head<2>() + sgn * half_width_ * lateral;
    if (sgn * (p - po).dot(lateral) < 2 * half_width_) p = po + (p - po).dot(ahead) * ahead + sgn * 2 * half_width_ * lateral;
    s.pos = Eigen::Vector3d(p.x(), p.y(), ground_z_);
    s.yaw = yaw;
    mid_[j + 1] = n;
    unwrap_yaw(j);
  };
  int next = first;
  if (walk_) {
    const int last = std::min(first + preview_steps_, max_steps_ - 2);  // footsteps first .. last − 1
    for (int j = first; j < last; ++j) {
      const Eigen::Vector3d& m = mid_[j];
      const double th = m.z() + 0.5 * cmd_.z() * T, dx = cmd_.x() * T, dy = cmd_.y() * T;
      place(j, Eigen::Vector3d(m.x() + std::cos(th) * dx - std::sin(th) * dy, m.y() + std::sin(th) * dx + std::cos(th) * dy,
                               m.z() + cmd_.z() * T));
    }
    next = last;
  } else {
    // Stop: the feet close around the ideal mid-point, parallel at the standing width: a step,
    // and a second one when the first leaves the mid-point or the yaw more than 1 cm or 1° off.
    const Eigen::Vector3d m = mid_[first];
    for (int j = first; j < std::min(first + 2, max_steps_); ++j) {
      Footstep& s = plan_[j];
      const double side = s.foot == 0 ? half_width_ : -half_width_;
      s.pos = Eigen::Vector3d(m.x() - std::sin(m.z()) * side, m.y() + std::cos(m.z()) * side, ground_z_);
      s.yaw = m.z();
      mid_[j + 1] = m;
      unwrap_yaw(j);
      next = j + 1;
      Eigen::Vector2d po;
      double yo;
      other(j, po, yo);  // the foot that would close next: where it stands
      const Eigen::Vector2d home = m.head<2>() - Eigen::Vector2d(-std::sin(m.z()), std::cos(m.z())) * side;
      if ((po - home).norm() < 0.01 && std::fabs(std::remainder(yo - m.z(), 2 * M_PI)) < M_PI / 180) break;
    }
    closed_ = true;
  }
  for (int j = first; j < next; ++j) landed_off_[static_cast<size_t>(j)].setZero();  // made afresh: not landed
  steps_ = next;  // the footsteps the ZMP reference may use
  if (closed_) {
    refused_ = false;
    hold_tick_ = std::llround(step_start(steps_) / dt_);
    end_tick_ = std::llround((step_start(steps_) + settle_) / dt_);
  }
  publish_footsteps(first);
  if (fill_from >= 0) fill_zmp(static_cast<size_t>(fill_from));
  else if (first > 0) fill_zmp(static_cast<size_t>(std::max<long long>(0, std::llround(step_start(first) / dt_))));
}

void LipmPlanner::support_height(double t, double& z, double& v, double& a) const {
  const auto it = std::upper_bound(height_keys_.begin(), height_keys_.end(), t,
                                   [](double x, const HeightKey& h) { return x < h.t; });
  v = a = 0;
  if (it == height_keys_.end()) {
    z = height_keys_.back().z;
    return;
  }
  const HeightKey& k0 = *(it - 1);
  const HeightKey& k1 = *it;
  const double T = k1.t - k0.t, d = k1.z - k0.z, s = (t - k0.t) / T;
  z = k0.z + d * s * s * s * (10 + s * (-15 + 6 * s));
  v = d * s * s * (30 + s * (-60 + 30 * s)) / T;
  a = d * s * (60 + s * (-180 + 120 * s)) / (T * T);
}

// Landed so far from its footstep (an edge in its path caught it early) that the footstep is not
// on its sole: the ZMP reference of this support goes to the nearest point that is.
void LipmPlanner::reanchor_if_off(int step, const RobotState& s, long k) {
  const int f = plan_[step].foot;
  state_to_configuration(model_.description, s, q_, nullptr);
  forward_kinematics(model_, *data_, q_);
  const Eigen::Vector2d planned = planned_xy(step);
  if (clamp_to_polygon(sole_polygon(f, 0), planned) == planned) return;
  landed_off_[step] = clamp_to_polygon(sole_polygon(f, 1), planned) - planned;
  ++reanchors_;
  fill_zmp(static_cast<size_t>(std::max<long>(k, 0)));
  if (replan_from_state_) restart_lipm_from_state(s, std::max<long>(k, 0));
}

// Footstep k's ground-plane target: the plan's, moved by a stabiliser's step adjustment.
Eigen::Vector2d LipmPlanner::planned_xy(int k) const {
  const Eigen::Vector2d p(plan_[k].pos.x(), plan_[k].pos.y());
  return adjust_.connected() ? Eigen::Vector2d(p + moved_[k]) : p;
}

// Where the ZMP reference of footstep k's support goes: its target, or the point of the landed sole
// it was moved to (reanchor).
Eigen::Vector2d LipmPlanner::target_xy(int k) const { return planned_xy(k) + landed_off_[k]; }

// ZMP reference per tick from tick `from` on: ramps in double support, the support foot in single
// support; beyond the last footstep, between the feet. Transitions follow a smoothstep (zero rate
// at both ends): the ZMP reference is C1, so the LIPM starts and changes support without jerk
// spikes. Online, only as far as the footsteps planned so far reach (filled_).
void LipmPlanner::fill_zmp(size_t from) {
  auto xy = [](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.x(), p.y()); };
  auto smooth = [](double a) { return a * a * (3.0 - 2.0 * a); };
  Eigen::Vector2d f[2] = {xy(foot_pos_[0]), xy(foot_pos_[1])};
  int applied = 0;  // footsteps in f
  size_t to = zmp_.size();
  // Online, as far as the preview can look from the last step start (the settle only once closed).
  if (online_)
    to = std::min(to, static_cast<size_t>(std::llround((step_start(steps_) + (closed_ ? settle_ : 0.0)) / dt_)) +
                          gains_.Gp.size() + 2);
  for (size_t i = from; i < to; ++i) {
    const double t = static_cast<double>(i) * dt_;
    Eigen::Vector2d z;
    if (t < initial_ds_) {
      // From under the CoM (where the ZMP of the standing robot is) to the first support foot.
      const double a = smooth(t / initial_ds_);
      const Eigen::Vector2d start(com0_.x(), com0_.y());
      z = start + a * (f[1 - plan_[0].foot] - start);
    } else {
      const int k = std::min(step_at(t), steps_);
      for (; applied < k; ++applied) f[plan_[applied].foot] = target_xy(applied);
      if (k >= steps_) {
        z = 0.5 * (f[0] + f[1]);
      } else {
        const double ts = time_in_step(t, k), tss = single_support(k);
        const Eigen::Vector2d support = f[1 - plan_[k].foot];
        const bool closing = k + 1 >= steps_ || closes_[k];
        if (ts < tss) {
          z = support;
        } else if (ts < plan_[k].step_time || !closing) {
          const double a = smooth((ts - tss) / plan_[k].double_support_time);
          const Eigen::Vector2d next = !closing ? target_xy(k) : 0.5 * (support + target_xy(k));
          z = support + a * (next - support);
        } else {
          // Standing between a stop and the next walk: between the feet, then over the next
          // walk's first double support to its first support foot.
          const Eigen::Vector2d mid = 0.5 * (support + target_xy(k));
          Eigen::Vector2d g[2] = {f[0], f[1]};
          g[plan_[k].foot] = target_xy(k);
          const double ds = plan_[k + 1].double_support_time;
          const double a = smooth(std::clamp(1.0 - (step_start(k + 1) - t) / ds, 0.0, 1.0));
          z = mid + a * (g[1 - plan_[k + 1].foot] - mid);
        }
      }
    }
    zmp_[i] = z;
  }
  filled_ = to;
}

Eigen::Vector2d LipmPlanner::zmp_at(long i) const {
  return ZmpReference{zmp_, filled_, Eigen::Vector2d(com0_.x(), com0_.y())}(i);  // standing before the plan
}

// The LIPM state from the measured CoM (its acceleration so that the model's ZMP is the reference
// at tick k), the ZMP error integral from zero: the plan goes on from where the robot is.
void LipmPlanner::restart_lipm_from_state(const RobotState& s, long k) {
  state_to_configuration(model_.description, s, q_, &v_);
  compute_all(model_, *data_, q_, v_);
  const Eigen::Vector3d c = data_->com, cd = com_velocity(model_, *data_);
  const Eigen::Vector2d p = zmp_at(k);
  const double w2 = -model_.gravity.z() / zc_;
  lipm_.x << c.x(), cd.x(), w2 * (c.x() - p.x());
  lipm_.y << c.y(), cd.y(), w2 * (c.y() - p.y());
  lipm_.ex = lipm_.ey = 0;
}

// One step of the preview servo from tick k to k + 1 (both axes).
void LipmPlanner::preview_step(long k) {
  preview_advance(gains_, k, [this](long i) { return zmp_at(i); }, lipm_);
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
  // The plan and the preview pre-roll (~3 ms) from the initial state, before the loop starts;
  // online, at the first command to walk (the robot stands until then).
  started_ = false;
  if (!online_ || command_->walk) {
    make_plan(*state_);
    started_ = true;
  } else {
    steps_ = 0;  // none made yet
  }
}

void LipmPlanner::update(const Tick& tick) {
  const RobotState& s = *state_;
  if (!started_) {
    if (!command_->walk) {  // standing: the task set holds the CoM and both feet
      com_ref_->valid = false;
      support_->valid = false;
      swing_->foot = -1;
      phase_text_.store("standing, waiting for a walk command", std::memory_order_relaxed);
      if (command_->end_run) tick.request_stop("plan done");
      return;
    }
    // Walking from here: the plan from the robot as it stands now, its clock from this tick.
    make_plan(s);
    started_ = true;
    delay_ = static_cast<long>(tick.index);
    delay_time_ = static_cast<double>(delay_) * dt_;
  }
  // Online, standing after a stop (the feet closed, the last double support over): the plan's
  // clock holds, the preview seeing the standing ZMP, until a command to walk starts a new run of
  // footsteps from here (or, if there is no room left for one, the robot stands on).
  if (online_ && closed_ && waiting_step_ < 0 && static_cast<long>(tick.index) - delay_ > hold_tick_) {
    if (!command_->walk || !restart_walk(static_cast<long>(tick.index) - delay_)) {
      ++delay_;
      delay_time_ = static_cast<double>(delay_) * dt_;
      ++stand_ticks_;
    }
  }
  const bool sensing = contact_.connected() && contact_->valid;
  // Late contact. A seeking foot that touches (or has waited `max_wait`) ends its wait; the depth
  // where it was found is kept for the CoM height.
  if (sensing && waiting_step_ >= 0) {
    const int f = plan_[waiting_step_].foot;
    const double waited = static_cast<double>(late_ticks_) * dt_;
    if (contact_->foot[f].contact || waited >= max_wait_) {
      longest_wait_ = std::max(longest_wait_, waited);
      state_to_configuration(model_.description, s, q_, nullptr);
      forward_kinematics(model_, *data_, q_);
      // The CoM follows the sole centre's depth (the heel touches first, ~7 mm lower); the summary
      // reports the lowest point, where the ground is.
      landed_depth_[f] = std::max(0.0, plan_[waiting_step_].pos.z() - sole_position(f).z());
      deepest_found_ = std::max(deepest_found_, plan_[waiting_step_].pos.z() - lowest_sole_point(f));
      waiting_step_ = -1;
    }
  }
  // Still seeking `kLateDoubleSupport` before its double support ends: the plan stays there, so
  // that the foot, once found, takes the weight over that much double support.
  auto past_hold = [&](double t) {
    const Footstep& w = plan_[waiting_step_];
    return time_in_step(t, waiting_step_) > w.step_time - std::min(kLateDoubleSupport, w.double_support_time);
  };
  if (waiting_step_ >= 0 && past_hold(tick.time - delay_time_)) {
    ++delay_;
    delay_time_ = static_cast<double>(delay_) * dt_;
  }
  // The plan's tick and time: the wall clock less the time spent waiting for late contacts.
  const long k = static_cast<long>(tick.index) - delay_;
  const double t = tick.time - delay_time_;
  const int step = step_at(t);
  bool moved_pending = false;  // the stabiliser's move of the step waiting for its re-anchor check came
  if (adjust_.connected()) {  // a footstep the stabiliser moved (by more than a millimetre since)
    const StepAdjustment& a = *adjust_;
    moved_pending = reanchor_step_ >= 0 && a.step == reanchor_step_;
    if (a.step >= 0 && a.step < steps_ && (Eigen::Vector2d(a.offset[0], a.offset[1]) - moved_[a.step]).norm() > 1e-3) {
      moved_[a.step] = Eigen::Vector2d(a.offset[0], a.offset[1]);
      fill_zmp(static_cast<size_t>(std::max<long>(k, 0)));
      ++footstep_moves_;
      if (replan_from_state_) restart_lipm_from_state(s, std::max<long>(k, 0));
    }
  }
  if (online_ && !closed_ && step >= 0 && step < steps_ && step > sampled_step_) {
    // A footstep begins: the command is sampled and the footsteps after it made again.
    sampled_step_ = step;
    sample_command();
    replan_from(step + 1);
  }
  const bool in_plan = step >= 0 && step < steps_;
  const double ts = in_plan ? time_in_step(t, step) : 0.0;
  const double tss = in_plan ? single_support(step) : 0.0;
  if (sensing) {
    // At the first tick of a step's double support the foot that swung should touch. If it does
    // not, the plan goes on (a foot late by its tracking lag lands as planned) while the foot is
    // watched: once it is kPitDepth below its footstep, or kLateAfter has passed, without contact,
    // the ground is lower than planned and the foot seeks it from where it is.
    if (in_plan && ts >= tss && checked_touchdown_ < step) {
      const int f = plan_[step].foot;
      checked_touchdown_ = step;
      landed_depth_[f] = 0;
      if (!contact_->foot[f].contact) {
        if (late_contact_) {
          watch_step_ = step;
          late_ticks_ = 0;
        }
      } else if (reanchor_) {
        // With a stabiliser its move of this footstep comes a tick after the swing ends
        // (step_adjustment, delay 1): the check waits for it.
        if (adjust_.connected()) {
          reanchor_step_ = step;
          reanchor_wait_ = kReanchorWait;
        } else {
          reanchor_if_off(step, s, k);
        }
      }
    }
    if (reanchor_step_ >= 0 && (moved_pending || --reanchor_wait_ <= 0)) {
      if (contact_->foot[plan_[reanchor_step_].foot].contact) reanchor_if_off(reanchor_step_, s, k);
      reanchor_step_ = -1;
    }
    if (watch_step_ >= 0) {
      const int f = plan_[watch_step_].foot;
      if (contact_->foot[f].contact) {
        watch_step_ = -1;
      } else {
        state_to_configuration(model_.description, s, q_, &v_);
        forward_velocities(model_, *data_, q_, v_);
        const FrameRef& sole = sole_[f];
        const double z = lowest_sole_point(f), vz = frame_velocity(model_, *data_, sole)[2];
        if (z < plan_[watch_step_].pos.z() - kPitDepth || static_cast<double>(late_ticks_) * dt_ >= kLateAfter) {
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
  double hz, hv, ha;  // the CoM keeps its height above the support (known footstep heights)
  support_height(t, hz, hv, ha);
  r.com = {lipm_.x[0], lipm_.y[0], com0_.z() + (hz - ground_z_) + com_off_};
  r.com_vel = {lipm_.x[1], lipm_.y[1], hv + com_off_vel_};
  r.com_acc = {lipm_.x[2], lipm_.y[2], ha + com_off_acc_};
  if (com_drop_ != 0) {  // rest to rest over the initial double support
    const double T = initial_ds_, u = std::clamp(t / T, 0.0, 1.0);
    r.com[2] -= com_drop_ * u * u * u * (10 + u * (-15 + 6 * u));
    if (u < 1) {
      r.com_vel[2] -= com_drop_ * u * u * (30 + u * (-60 + 30 * u)) / T;
      r.com_acc[2] -= com_drop_ * u * (60 + u * (-180 + 120 * u)) / (T * T);
    }
  }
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
  // The heading: the mean of the feet's planned yaws (from their start), the swing foot's turning.
  const int after = step < 0 ? 0 : std::min(step + 1, steps_);
  double heading = 0.5 * (yaw_before_[after][0] + yaw_before_[after][1]), heading_rate = 0, heading_acc = 0;
  if (in_plan && (ts < tss || waiting)) {
    const int f = plan_[step].foot;
    const double turn = yaw_before_[step + 1][f] - yaw_before_[step][f];
    if (swing_step_ != step) {  // lift-off: plan from the foot's actual pose
      state_to_configuration(model_.description, s, q_, nullptr);
      forward_kinematics(model_, *data_, q_);
      // A step the plan takes up or down (known terrain) arrives over its footstep while the sole
      // is still kStepClearance above the higher end: the heel does not catch the edge it steps
      // down from, a foot meeting its tread early does not slide on it.
      double landing = landing_height_;
      const double from = step_from_z_[step], to = plan_[step].pos.z();
      if (std::fabs(to - from) > SwingTrajectory::kStepUp)
        landing = std::max(landing, std::max(from, to) - to + SwingTrajectory::kStepClearance);
      swing_traj_.plan(sole_position(f), plan_[step].pos, tss, lift_, touchdown_velocity_,
                       SwingTrajectory::heel_pitch_for(heel_pitch_ * M_PI / 180.0, heel_pitch_swing_, tss), landing,
                       apex_phase_);
      swing_yaw_ = Quintic::make(0, 0, 0, turn, 0, 0, tss);
      swing_step_ = step;
    }
    // The swing foot's yaw from its start: from its last footstep's to this one's over the swing.
    double off = yaw_before_[step + 1][f], yaw_rate = 0, yaw_acc = 0;
    if (turn != 0 && !waiting) {
      swing_yaw_.eval(std::min(ts, tss), off, yaw_rate, yaw_acc);
      off += yaw_before_[step][f];
    }
    heading = 0.5 * (off + yaw_before_[step][1 - f]);
    heading_rate = 0.5 * yaw_rate;
    heading_acc = 0.5 * yaw_acc;
    sup.in_support[f] = false;
    sup.phase = f == 0 ? SupportPhase::RightSupport : SupportPhase::LeftSupport;
    Eigen::Vector3d p, v, a;
    if (waiting) {
      const double tau = static_cast<double>(seek_ticks_) * dt_;
      swing_traj_.eval_seek(tau, seek_z0_, seek_v0_, descent_speed_, plan_[step].pos.z() - max_extension_, p, v, a);
      // The CoM goes down with the seeking sole (after a smooth start), so that the leg meets the
      // ground bent, not stretched.
      const double depth = plan_[step].pos.z() - p.z(), rate = -v.z(), acc = -a.z();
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
    // Toe up about the sole's y axis (a negative pitch) for the heel strike, the sole turned to
    // its yaw; its y axis turns with the yaw rate.
    const Eigen::Quaterniond qt(Eigen::AngleAxisd(yaw0_[f] + yaw_before_[step + 1][f], Eigen::Vector3d::UnitZ()));
    const Eigen::Quaterniond qy(Eigen::AngleAxisd(yaw0_[f] + off, Eigen::Vector3d::UnitZ()));
    double th, th_d, th_dd;
    if (waiting) swing_traj_.eval_seek_pitch(static_cast<double>(seek_ticks_) * dt_, th, th_d, th_dd);
    else swing_traj_.eval_pitch(ts, th, th_d, th_dd);
    const Eigen::Vector3d yaxis = qy * Eigen::Vector3d::UnitY();
    const Eigen::Quaterniond qf = Eigen::AngleAxisd(-th, yaxis) * qy;
    const Eigen::Vector3d yaxis_rate = yaw_rate * Eigen::Vector3d::UnitZ().cross(yaxis);
    for (int i = 0; i < 3; ++i) {
      sw.ang_vel[i] = -th_d * yaxis[i];
      sw.ang_acc[i] = -th_dd * yaxis[i];
    }
    if (turn != 0) {
      for (int i = 0; i < 3; ++i) sw.ang_acc[i] -= th_d * yaxis_rate[i];
      sw.ang_vel[2] += yaw_rate;
      sw.ang_acc[2] += yaw_acc;
    }
    sw.touchdown_quat = {qt.w(), qt.x(), qt.y(), qt.z()};
    sw.quat = {qf.w(), qf.x(), qf.y(), qf.z()};
  }
  r.heading = heading;
  r.heading_rate = heading_rate;
  r.heading_acc = heading_acc;
  // A step is completed when its foot has landed and holds: judged at the end of the following
  // double support, in contact then, or for at least half of its last kHeldWindow (a foot rocking
  // on the edge of a tilted box can lose its contact for a tick there and is still the stance).
  const long window = std::max(1L, std::lround(kHeldWindow / dt_));
  if (checked_step_ + 1 < steps_ && k != held_k_) {
    const int j = checked_step_ + 1;
    const long due = std::llround(step_start(j + 1) / dt_) - 1;
    if (due != held_due_) {  // a new step, or its plan moved (a late contact, a re-plan)
      held_due_ = due;
      held_ticks_ = 0;
    }
    if (k > due - window && k <= due && s.foot_contact[plan_[j].foot]) ++held_ticks_;
    held_k_ = k;
  }
  for (int j = checked_step_ + 1; j < steps_; ++j) {
    const long due = std::llround(step_start(j + 1) / dt_) - 1;
    if (k < due) break;
    const int f = plan_[j].foot;
    const bool held = s.foot_contact[f] || (due == held_due_ && 2 * held_ticks_ >= window);
    held_due_ = -1;
    if (held) {
      ++steps_completed_;
      // Where the foot stands against its footstep (ground plane) and its yaw against the plan's.
      state_to_configuration(model_.description, s, q_, nullptr);
      forward_kinematics(model_, *data_, q_);
      const double e_pos = (sole_position(f).head<2>() - planned_xy(j)).norm();  // where it was to land
      const double e_yaw = std::fabs(std::remainder(sole_yaw(f) - plan_[j].yaw, 2 * M_PI)) * 180.0 / M_PI;
      fs_pos_max_ = std::max(fs_pos_max_, e_pos);
      fs_yaw_max_ = std::max(fs_yaw_max_, e_yaw);
      fs_pos_sum_ += e_pos;
      fs_yaw_sum_ += e_yaw;
      ++fs_count_;
    }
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
  // The end: the plan's, or, online, settle_time standing after a stop that ends the run (the
  // clock held meanwhile).
  const long long stood = online_ ? stand_ticks_ : 0;
  if (!waiting && k + stood + 1 >= end_tick_ && (!online_ || command_->end_run)) {
    tick.request_stop("plan done");
  }
}

void LipmPlanner::summarize(Summary& s) const {
  s.set("steps_planned", steps_);
  s.set("steps_completed", steps_completed_);
  if (started_ && steps_ > 0) {
    // The plan ends with the CoM over the final feet's mid-point; the base where it stood relative
    // to the CoM, turned by the plan's heading.
    Eigen::Vector3d last[2] = {foot_pos_[0], foot_pos_[1]};
    for (int k = 0; k < steps_; ++k) last[plan_[k].foot] = plan_[k].pos;
    const Eigen::Vector3d mid0 = 0.5 * (foot_pos_[0] + foot_pos_[1]), mid = 0.5 * (last[0] + last[1]);
    const double h = 0.5 * (yaw_before_[steps_][0] + yaw_before_[steps_][1]);
    Eigen::Vector3d off = base0_ - com0_;
    off.z() = 0;
    const Eigen::Vector3d p = Eigen::Vector3d(mid.x(), mid.y(), base0_.z() + mid.z() - mid0.z()) +
                              Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()) * off;
    s.set("planned_final_base_pos", std::vector<double>{p.x(), p.y(), p.z()});
  }
  s.set("planned_final_heading_deg", (heading0_ + 0.5 * (yaw_before_[steps_][0] + yaw_before_[steps_][1])) * 180.0 / M_PI);
  s.set_json("footstep_error",
             "{\"position_max_m\": " + Summary::number(fs_pos_max_) + ", \"position_mean_m\": " +
                 Summary::number(fs_count_ ? fs_pos_sum_ / fs_count_ : 0.0) + ", \"yaw_max_deg\": " +
                 Summary::number(fs_yaw_max_) + ", \"yaw_mean_deg\": " +
                 Summary::number(fs_count_ ? fs_yaw_sum_ / fs_count_ : 0.0) + ", \"steps\": " + std::to_string(fs_count_) + "}");
  s.set("lipm_com_height_m", zc_);
  if (liftoff_reach_ > 0) s.set("liftoff_reach_m", liftoff_reach_);
  if (com_drop_ != 0) s.set("com_lowered_m", com_drop_);
  // The plan's footsteps (the footstep_plan output), for wbc_render's footprints.
  std::string steps = "[";
  for (const auto& f : footsteps_out_->steps)
    steps += (steps.size() > 1 ? ", " : "") + std::string("{\"foot\": \"") + (f.foot == 0 ? "left" : "right") +
             "\", \"x\": " + Summary::number(f.pos[0]) + ", \"y\": " + Summary::number(f.pos[1]) +
             ", \"z\": " + Summary::number(f.pos[2]) + ", \"yaw_deg\": " + Summary::number(f.yaw * 180.0 / M_PI) + "}";
  s.set_json("planned_footsteps", steps + "]");
  if (adjust_.connected()) s.set("footstep_moves", footstep_moves_);
  s.set("footstep_reanchors", reanchors_);
  if (online_) {
    s.set("walk_commands_limited", commands_limited_);
    s.set("walk_restarts", restarts_);
    if (restarts_refused_) s.set("walk_restarts_refused", restarts_refused_);
  }
  if (contact_.connected() && late_contact_) {
    s.set("late_contacts", late_contacts_);
    s.set("late_contact_longest_wait_s", longest_wait_);
    s.set("late_contact_deepest_m", deepest_found_);
  }
}

}  // namespace wbc::plugins
