#include "dcm_stabilizer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "wbc/error.hpp"

namespace wbc::plugins {

void DcmStabilizer::declare(Interface& io) {
  io.doc("DCM stabiliser: ZMP feedback within the support polygon, the rest by moving the next footstep");
  io.input("state", state_);
  io.input("plan_com", plan_com_).doc("the planner's CoM reference");
  io.input("support", support_).doc("the planner's support phase");
  io.input("plan_swing", plan_swing_).doc("the planner's swing-foot reference");
  io.input("footstep_plan", footsteps_).optional().doc("the planner's footsteps (connected: step adjustment)");
  io.output("com_ref", com_ref_).doc("CoM reference with the DCM feedback (measured CoM, commanded acceleration)");
  io.output("swing_ref", swing_ref_).doc("swing-foot reference, re-targeted to the adjusted footstep");
  io.output("step_adjustment", adjustment_)
      .doc("the swing foot's footstep move, for the planner (connect with delay 1): its ZMP goes there");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("dcm_gain", gain_, 10.0).unit("1/s").range(0, 100).doc("k: the DCM error decays as exp(−k t)");
  io.param("zmp_margin", margin_, 0.015).unit("m").range(0, 0.05).doc("the ZMP stays this far inside the soles");
  io.param("clamp_zmp", clamp_zmp_name_, "while_stepping")
      .choices({"while_stepping", "always", "never"})
      .doc("the CoM acceleration from the ZMP clamped to the support polygon: while the swing foot's move can take "
           "the rest of the DCM error (within its limits and before the freeze), always, or never (the QP's "
           "contact limits and the angular momentum take the rest)");
  io.param("step_adjustment", step_adjustment_, true).doc("move the swing foot's footstep by the DCM error");
  io.param("step_deadband", deadband_, 0.01).unit("m").range(0, 0.2)
      .doc("predicted DCM offsets up to this are left to the ZMP (a nominal walk keeps its footsteps)");
  io.param("max_adjustment", max_adjust_, 0.25).unit("m").range(0, 1).doc("largest footstep move");
  io.param("max_adjustment_rate", max_rate_, 2.0).unit("m/s").range(0.01, 20).doc("how fast the target moves");
  io.param("min_width", min_width_, 0.14).unit("m").range(0, 1)
      .doc("a footstep, moved or not, lands at least this far beside where the stance foot landed, or as far as "
           "the plan's own footsteps are apart there where that is less (no crossing)");
  io.param("max_width", max_width_, 0.4).unit("m").range(0, 2).doc("and at most this far");
  io.param("max_reach", max_reach_, 0.55).unit("m").range(0.05, 2).doc("horizontal reach from the stance foot");
  io.param("freeze_time", freeze_time_, 0.05).unit("s").range(0, 1).doc("the footstep stays put this long before touchdown");
}

void DcmStabilizer::configure() {
  clamp_ = clamp_zmp_name_ == "always"  ? ZmpClamp::Always
           : clamp_zmp_name_ == "never" ? ZmpClamp::Never
                                        : ZmpClamp::WhileStepping;
  model_ = build_model(load_robot_parameter(robot_file_));
  data_ = std::make_unique<Data>(model_);
  q_.setZero(model_.nq);
  v_.setZero(model_.nv);
  const RobotDescription& r = model_.description;
  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = r.feet[k];
    sole_[k] = model_.frame(r.sites[f.sole_site].name);
    Eigen::Vector2d mid, half;
    sole_footprint(r, k, mid, half);
    half.array() -= margin_;
    if ((half.array() <= 0).any()) throw ParamError("zmp_margin", "leaves nothing of the sole (" + Summary::number(margin_) + " m)");
    corners_[k] = {mid + Eigen::Vector2d(half.x(), half.y()), mid + Eigen::Vector2d(-half.x(), half.y()),
                   mid + Eigen::Vector2d(-half.x(), -half.y()), mid + Eigen::Vector2d(half.x(), -half.y())};
  }
}

void DcmStabilizer::start() {
  swing_foot_ = swing_step_ = -1;
  offset_.setZero();
  swing_time_ = 0;
  max_error_ = max_offset_ = max_zmp_clamp_ = 0;
  adjusted_steps_ = 0;
  adjusted_this_step_ = false;
  *adjustment_ = StepAdjustment{};
}

SupportPolygon DcmStabilizer::support_polygon(const Support& sup) const {
  Eigen::Vector2d pts[SupportPolygon::kMax];
  int n = 0;
  for (int k = 0; k < 2; ++k) {
    if (!sup.in_support[k]) continue;
    const Eigen::Vector3d p = frame_position(model_, *data_, sole_[k]);
    const Eigen::Matrix3d R = frame_rotation(model_, *data_, sole_[k]);
    for (const Eigen::Vector2d& c : corners_[k]) pts[n++] = p.head<2>() + R.topLeftCorner<2, 2>() * c;
  }
  return convex_hull(pts, n);
}

void DcmStabilizer::update(const Tick& tick) {
  const CentroidalReference& plan = *plan_com_;
  const Support& sup = *support_;
  *com_ref_ = plan;
  *swing_ref_ = *plan_swing_;
  if (!plan.valid || !sup.valid) {  // standing before a walk: as the planner says
    swing_foot_ = -1;
    return;
  }
  state_to_configuration(model_.description, *state_, q_, &v_);
  compute_all(model_, *data_, q_, v_);
  const Eigen::Vector2d c = data_->com.head<2>(), cdot = com_velocity(model_, *data_).head<2>();
  const double height = std::max(plan.com[2] - plan.zmp[2], 0.1), w = std::sqrt(-model_.gravity.z() / height);
  const Eigen::Vector2d cd(plan.com[0], plan.com[1]), vd(plan.com_vel[0], plan.com_vel[1]),
      ad(plan.com_acc[0], plan.com_acc[1]);
  const Eigen::Vector2d pd = cd - ad / (w * w);  // the plan's ZMP (its LIPM's, not the table's)
  const Eigen::Vector2d xi = c + cdot / w, xid = cd + vd / w, e = xi - xid;
  const Eigen::Vector2d p = pd + (1 + gain_ / w) * e;
  const Eigen::Vector2d ps = clamp_to_polygon(support_polygon(sup), p);
  const Eigen::Vector2d acc = w * w * (c - (clamp_ == ZmpClamp::Always ? ps : p));
  CentroidalReference& out = *com_ref_;
  for (int i = 0; i < 2; ++i) {
    out.com[i] = c[i];
    out.com_vel[i] = cdot[i];
    out.com_acc[i] = acc[i];
  }
  max_error_ = std::max(max_error_, e.norm());
  max_zmp_clamp_ = std::max(max_zmp_clamp_, (p - ps).norm());

  // Step adjustment of the swing foot's footstep.
  const SwingFootReference& sw = *plan_swing_;
  const bool swinging = sw.foot >= 0 && sw.foot < 2 && !sup.in_support[sw.foot];
  const bool adjusting = swinging && step_adjustment_ && footsteps_.connected() && sup.step >= 0 &&
                         sup.step < static_cast<int>(footsteps_->steps.size());
  // A swing that ended (its foot down, or another swing begun): its move goes to the planner,
  // which re-makes its ZMP reference through where the foot landed. Not during the swing: a plan
  // that followed the move would shrink the DCM error the move is made from.
  if (swing_foot_ >= 0 && (!adjusting || sw.foot != swing_foot_ || sup.step != swing_step_)) {
    adjustment_->step = swing_step_;
    adjustment_->offset = {offset_.x(), offset_.y()};
    if (adjusted_this_step_) ++adjusted_steps_;
    adjusted_this_step_ = false;
    swing_foot_ = -1;
  }
  if (!adjusting) return;
  const int f = sw.foot;
  if (swing_foot_ < 0) {  // a new swing
    swing_foot_ = f;
    swing_step_ = sup.step;
    offset_.setZero();
    swing_time_ = 0;
    adjusted_this_step_ = false;
  } else if (sw.phase > last_phase_) {
    swing_time_ = tick.dt / (sw.phase - last_phase_);
  }
  last_phase_ = sw.phase;
  if (swing_time_ <= 0) return;
  const double phase = std::clamp(sw.phase, 0.0, 1.0), left = (1 - phase) * swing_time_;
  const FootstepPlan::Step& step = footsteps_->steps[sup.step];
  const Eigen::Vector2d planned(step.pos[0], step.pos[1]);
  if (left > freeze_time_) {
    bool reachable = true;  // the move its limits leave is the one wanted (to the deadband)
    const double E = std::exp(w * left);
    const Eigen::Vector2d raw = (ps + (xi - ps) * E) - (pd + (xid - pd) * E);
    const double n = raw.norm();
    Eigen::Vector2d want = n > deadband_ ? Eigen::Vector2d(raw * (1 - deadband_ / n)) : Eigen::Vector2d::Zero();
    const Eigen::Vector2d wanted = want;
    if (want.norm() > max_adjust_) {
      want *= max_adjust_ / want.norm();
      reachable = false;
    }
    {
      // Within reach of the stance foot and on the swing foot's own side of it: never narrower
      // than min_width or the plan's own width at this step, never wider than the plan or
      // max_width — also when no move is wanted. The plan's width is its footstep beside the
      // stance foot's planned one, not beside where the stance foot landed: a closing step planned
      // beside a foot that a push moved onto its place would land on that foot.
      const Eigen::Vector3d sp = frame_position(model_, *data_, sole_[1 - f]);
      const Eigen::Matrix3d R = frame_rotation(model_, *data_, sole_[1 - f]);
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      const Eigen::Rotation2Dd to_world(yaw);
      const Eigen::Vector2d stance = sp.head<2>(), nominal = to_world.inverse() * (planned - stance);
      const Eigen::Vector2d wanted_rel = to_world.inverse() * (planned + want - stance);
      Eigen::Vector2d r = wanted_rel;
      const double side = f == 0 ? 1.0 : -1.0;
      double plan_width = side * nominal.y();
      for (int j = sup.step - 1; j >= 0; --j) {
        const FootstepPlan::Step& other = footsteps_->steps[j];
        if (other.foot == f) continue;
        const Eigen::Vector2d d = planned - Eigen::Vector2d(other.pos[0], other.pos[1]);
        plan_width = side * (Eigen::Rotation2Dd(other.yaw).inverse() * d).y();
        break;
      }
      const double lo = std::min(min_width_, plan_width), hi = std::max(max_width_, side * nominal.y());
      r.y() = side * std::clamp(side * r.y(), lo, hi);
      const double reach = std::max(max_reach_, nominal.norm());
      if (r.norm() > reach) {
        const double xmax = std::sqrt(std::max(reach * reach - r.y() * r.y(), 0.0));
        r.x() = std::clamp(r.x(), -xmax, xmax);
      }
      if (want.squaredNorm() > 0 || r != wanted_rel) {  // (the plan's footstep as it is, to the bit)
        const Eigen::Vector2d limited = stance + to_world * r - planned;
        reachable = reachable && (limited - wanted).norm() <= deadband_;
        want = limited;
      }
    }
    if (reachable && clamp_ == ZmpClamp::WhileStepping) {  // the move takes what the polygon cannot
      const Eigen::Vector2d clamped = w * w * (c - ps);
      for (int i = 0; i < 2; ++i) out.com_acc[i] = clamped[i];
    }
    Eigen::Vector2d move = want - offset_;
    const double most = max_rate_ * tick.dt;
    if (move.norm() > most) move *= most / move.norm();
    offset_ += move;
  }
  if (offset_.norm() > 1e-3) adjusted_this_step_ = true;
  max_offset_ = std::max(max_offset_, offset_.norm());
  // The offset enters the swing as a smoothstep of its phase: nothing at lift-off, all of it at
  // touchdown, continuous in position, velocity and acceleration for a constant offset.
  const double s = phase * phase * (3 - 2 * phase), ds = 6 * phase * (1 - phase) / swing_time_,
               dds = (6 - 12 * phase) / (swing_time_ * swing_time_);
  SwingFootReference& o = *swing_ref_;
  for (int i = 0; i < 2; ++i) {
    o.pos[i] += offset_[i] * s;
    o.vel[i] += offset_[i] * ds;
    o.acc[i] += offset_[i] * dds;
  }
}

void DcmStabilizer::summarize(Summary& s) const {
  s.set("dcm_error_max_m", max_error_);
  s.set("dcm_zmp_clamp_max_m", max_zmp_clamp_);
  s.set("step_adjustments", adjusted_steps_ + (adjusted_this_step_ ? 1 : 0));  // a swing still going counts
  s.set("step_adjustment_max_m", max_offset_);
}

}  // namespace wbc::plugins
