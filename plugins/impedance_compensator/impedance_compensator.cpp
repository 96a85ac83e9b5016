#include "impedance_compensator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "wbc/error.hpp"

namespace wbc::plugins {

void ImpedanceCompensator::declare(Interface& io) {
  io.doc("Soft landing: impedance-modified swing-foot reference (eq. 1-3) from the ankle F/T");
  io.input("contact", contact_).doc("the ground's wrench on each sole and the contact flags");
  io.input("support", support_).doc("which feet are in support (resets the modification)");
  io.input("plan", plan_).doc("the planned swing-foot reference");
  io.output("swing_ref", out_).doc("the modified reference x_m, ẋ_m, ẍ_m");
  io.output("task_support", support_out_).doc("the plan's support, with a foot that has landed early held in support");
  io.param("m_z", m_z_, 5.0).unit("kg").min(1e-6).doc("M_d on z");
  io.param("b_z", b_z_, 300.0).unit("N s/m").min(0).doc("B_d on z");
  io.param("k_z", k_z_, 2000.0).unit("N/m").min(0).doc("K_d on z");
  io.param("m_rot", m_rot_, 0.05).unit("kg m^2").min(1e-9).doc("M_d on roll and pitch");
  io.param("b_rot", b_rot_, 3.0).unit("N m s/rad").min(0).doc("B_d on roll and pitch");
  io.param("k_rot", k_rot_, 30.0).unit("N m/rad").min(0).doc("K_d on roll and pitch");
  io.param("hold", hold_, true).doc("a swing foot in contact becomes a support foot (output task_support)");
  io.param("pivot", pivot_, true)
      .doc("roll and pitch turn the foot about its centre of pressure (false: about the sole centre, as the paper)");
  io.param("rehold_rate", rehold_rate_, 10.0).unit("deg/s").range(0, 1e4)
      .doc("a foot let go on an edge that turns slower than this in contact lies on the surface: held again (0: never)");
  io.param("rehold_margin", rehold_margin_, 0.01).unit("m").range(0, 0.1)
      .doc("... and while the ground pushes it at least this far inside the sole's border (not on an edge)");
  io.param("edge_rate", edge_rate_, 60.0).unit("deg/s").range(0, 1e4)
      .doc("a held foot turning away (hold_tilt) about an edge or corner of its sole (its centre of pressure on the "
           "border) is held on that edge and rolls onto the surface at this rate (0: let go instead)");
  io.param("edge_band", edge_band_, 0.005).unit("m").range(0, 0.05)
      .doc("a centre of pressure this close to the sole's border is on that edge");
  io.param("edge_max", edge_max_, 30.0).unit("deg").range(0, 90)
      .doc("the foot held on an edge rolls at most this far from where it came onto it");
  io.param("hold_force", hold_force_, 40.0).unit("N").range(0, 1e4)
      .doc("normal force the task set keeps on a held foot until the plan puts it down");
  io.param("hold_damping", hold_damping_, 60.0).unit("1/s").range(0, 1e4)
      .doc("velocity damping of a held foot's contact rows: its landing velocity decays at this rate");
  io.param("hold_tilt", hold_tilt_, 1.0).unit("deg").range(0, 90)
      .doc("a held foot turning away from the orientation it was to land with by more than this is on an edge: let go");
  io.param("hold_force_rate", hold_force_rate_, 10000.0).unit("N/s").range(0, 1e7)
      .doc("a held foot's normal force is bounded by hold_force + this × the time since its contact, through the double support after it (0: no bound)");
  io.param("detect_after", detect_after_, 0.5).range(0, 1).doc("fraction of the swing before contact checks start");
  io.param("trip_lift", trip_params_.lift, 0.05).unit("m").range(0, 0.3)
      .doc("a swing foot that meets something on its way up (a contact that begins before detect_after, after the "
           "foot was free 3 cm up) rises by this much more, its horizontal motion held meanwhile (0: no trip reflex)");
  io.param("trip_time", trip_params_.time, 0.08).unit("s").range(0.005, 1)
      .doc("how long a tripped foot holds its horizontal reference while it rises");
  io.param("trip_catch_up", trip_params_.catch_up, 0.12).unit("s").range(0.005, 1)
      .doc("over how long it then catches up with the plan");
}

void ImpedanceCompensator::configure() {
  hold_tilt_rad_ = hold_tilt_ * M_PI / 180.0;
  rehold_rate_rad_ = rehold_rate_ * M_PI / 180.0;
  edge_rate_rad_ = edge_rate_ * M_PI / 180.0;
  edge_max_rad_ = edge_max_ * M_PI / 180.0;
  filter_[0].configure(m_z_, b_z_, k_z_, period());
  filter_[1].configure(m_rot_, b_rot_, k_rot_, period());
  filter_[2].configure(m_rot_, b_rot_, k_rot_, period());
  trip_.configure(trip_params_);
}

void ImpedanceCompensator::reset_landing(int foot) {
  for (auto& f : filter_) f.reset();
  pivot_point_.setZero();
  released_ = false;
  still_ticks_ = 0;
  pivot_offset_.setZero();
  edge_ = edge_lost_ = {0, 0};
  mode_ = Mode::Free;
  swing_foot_ = foot;
  trip_.reset();
}

// The bound on a landed foot's normal force at `time` (infinite without a ramp).
double ImpedanceCompensator::force_bound(double time) const {
  if (hold_force_rate_ <= 0) return std::numeric_limits<double>::infinity();
  return hold_force_ + hold_force_rate_ * std::max(0.0, time - contact_time_);
}

// The axis (sole frame) a foot on the borders `edge` (Support::edge) rolls about onto the rest of
// its sole: +x on the right border, −x on the left, +y on the heel, −y on the toe, summed on a corner.
Eigen::Vector3d ImpedanceCompensator::edge_axis(const std::array<int, 2>& edge, bool unit) {
  const Eigen::Vector3d a(edge[1], -edge[0], 0);
  return unit ? Eigen::Vector3d(a.normalized()) : a;
}

// Held on the borders `edge` from the sole orientation R on: its reference rolls from there.
void ImpedanceCompensator::hold_on_edge(const std::array<int, 2>& edge, const Eigen::Matrix3d& R) {
  edge_ = edge;
  edge_R0_ = R;
  edge_angle_ = 0;
  edge_off_ticks_ = 0;
}

// Held on an edge: rolls the reference on; false once the centre of pressure has been at least
// rehold_margin inside each border the foot rested on for kReholdTicks ticks (it lies on the
// surface: the edge is let go, the foot stays held).
bool ImpedanceCompensator::update_edge(const FootContactEstimate& c, double dt) {
  auto inside = [&](int axis) { return edge_[axis] == 0 || c.cop_gap(axis, edge_[axis]) >= rehold_margin_; };
  edge_off_ticks_ = c.cop_valid && inside(0) && inside(1) ? edge_off_ticks_ + 1 : 0;
  if (edge_off_ticks_ >= kReholdTicks) {
    edge_ = {0, 0};
    return false;
  }
  edge_angle_ = std::min(edge_angle_ + edge_rate_rad_ * dt, edge_max_rad_);
  return true;
}

// Held on an edge: the sole rolls about it from where it came onto it, at edge_rate.
void ImpedanceCompensator::edge_reference(SwingFootReference& out) const {
  const double rate = edge_angle_ < edge_max_rad_ ? edge_rate_rad_ : 0.0;
  const Eigen::Vector3d axis = edge_axis(edge_, true);
  const Eigen::Quaterniond qe(edge_R0_ * Eigen::AngleAxisd(edge_angle_, axis));
  const Eigen::Vector3d we = edge_R0_ * axis * rate;
  out.quat = {qe.w(), qe.x(), qe.y(), qe.z()};
  out.ang_vel = {we.x(), we.y(), we.z()};
  out.ang_acc = {0, 0, 0};
}

void ImpedanceCompensator::update(const Tick& tick) {
  const SwingFootReference& plan = *plan_;
  SwingFootReference& out = *out_;
  out = plan;
  *support_out_ = *support_;
  const int k = plan.foot;
  const bool swinging = k >= 0 && k < 2 && !(support_->valid && support_->in_support[k]);
  if (!swinging) {
    // In support: the modification resets to the plan. Through the double support after a step
    // the foot that landed stays pressed down until the shift of the weight loads it (it would
    // otherwise float off the ground at a few newtons).
    if (swing_foot_ >= 0) landed_foot_ = swing_foot_;
    if (swing_foot_ >= 0 || mode_ != Mode::Free) {
      // A foot still held on an edge when the plan puts it down rolls on onto the surface.
      const std::array<int, 2> edge = mode_ == Mode::Held ? edge_ : std::array<int, 2>{0, 0};
      reset_landing(-1);
      edge_ = edge;
    }
    if ((edge_[0] || edge_[1]) && landed_foot_ >= 0 && support_->valid && support_->in_support[landed_foot_]) {
      const FootContactEstimate& c = contact_->foot[landed_foot_];
      if (contact_->valid && c.contact && update_edge(c, tick.dt)) {
        support_out_->edge[landed_foot_] = edge_;
        out.foot = landed_foot_;
        edge_reference(out);
      } else {
        edge_ = {0, 0};
      }
    }
    if (hold_ && k < 0 && landed_foot_ >= 0 && support_->valid && support_->in_support[landed_foot_]) {
      support_out_->min_force[landed_foot_] = std::max(support_out_->min_force[landed_foot_], hold_force_);
      if (!landed_touched_ && contact_->valid && contact_->foot[landed_foot_].contact) {
        landed_touched_ = true;
        contact_time_ = tick.time;
      }
      if (landed_touched_) support_out_->max_force[landed_foot_] = force_bound(tick.time);
    }
    return;
  }
  if (k != swing_foot_) reset_landing(k);  // a new swing
  landed_foot_ = -1;
  if (mode_ == Mode::Free) landed_touched_ = false;

  // λ: the ground's wrench on the foot in its contact frame, torques about the sole centre.
  const FootContactEstimate& c = contact_->foot[k];
  const double lambda[3] = {c.force[2], c.torque[0], c.torque[1]};
  const bool tripped = trip_.tripped();
  trip_.update(tick.time, tick.dt, plan, contact_->valid && c.contact, detect_after_, out);
  if (trip_.tripped() && !tripped) ++trips_;
  if (mode_ == Mode::Free && plan.phase >= detect_after_ && contact_->valid && c.contact) {
    mode_ = hold_ ? Mode::Held : Mode::Engaged;
    hold_quat_ = plan.touchdown_quat;
    contact_time_ = tick.time;
    landed_touched_ = true;
    ++contacts_detected_;
  }
  if (mode_ == Mode::Free) return;  // no contact in swing: the plan goes in unchanged

  // The sole's rate in the frame of the orientation a held foot is checked against (the one it
  // was to land with, or the one it came to rest in when held again).
  const auto& qt = hold_quat_;
  const Eigen::Matrix3d Rt = Eigen::Quaterniond(qt[0], qt[1], qt[2], qt[3]).normalized().toRotationMatrix();
  const Eigen::Vector2d w = (Rt.transpose() * Eigen::Vector3d(c.sole_ang_vel.data())).head<2>();
  const bool in_contact = contact_->valid && c.contact;
  const Eigen::Matrix3d Rs =
      Eigen::Quaterniond(c.sole_quat[0], c.sole_quat[1], c.sole_quat[2], c.sole_quat[3]).normalized().toRotationMatrix();
  if (mode_ == Mode::Held) {
    // The sole's tilt from that orientation. A held foot turning away from it (more than
    // hold_tilt) is on an edge or a corner of a tilted surface: it is let go, and the roll and
    // pitch impedance turns it onto the surface (eq. 2). One whose ground has gone from under it
    // (it slid off an edge, it bounced) is let go as well, and held again once it touches.
    const Eigen::AngleAxisd tilt(Rt.transpose() * Rs);
    const Eigen::Vector2d e = (tilt.angle() * tilt.axis()).head<2>();
    const bool away = (std::fabs(e.x()) > hold_tilt_rad_ && e.x() * w.x() > 0) ||
                      (std::fabs(e.y()) > hold_tilt_rad_ && e.y() * w.y() > 0);
    // Turning away on an edge or a corner (the centre of pressure on the sole's border), onto the
    // surface about it faster than a foot at rest: held on that edge. (A foot coming back to the
    // orientation it was to land with, a heel strike, rolls onto the ground held as it is.)
    auto border = [&](int axis) {
      return !c.cop_valid ? 0 : c.cop_gap(axis, -1) < edge_band_ ? -1 : c.cop_gap(axis, 1) < edge_band_ ? 1 : 0;
    };
    const std::array<int, 2> sides{border(0), border(1)};
    // Its rate about that edge's axis (not normalised: a corner's two axes summed), sole frame.
    const double onto = edge_axis(sides, false).dot(Rs.transpose() * Eigen::Vector3d(c.sole_ang_vel.data()));
    const bool on_edge = edge_[0] || edge_[1];
    if (in_contact && on_edge) {
      if (!update_edge(c, tick.dt)) hold_quat_ = c.sole_quat;  // it lies on the surface now
    } else if (in_contact && away && edge_rate_rad_ > 0 && (sides[0] || sides[1]) && onto > rehold_rate_rad_) {
      hold_on_edge(sides, Rs);
      ++edge_holds_;
    } else if (!in_contact || away) {
      edge_lost_ = in_contact ? std::array<int, 2>{0, 0} : edge_;
      edge_ = {0, 0};
      mode_ = Mode::Engaged;
      released_ = true;
      still_ticks_ = 0;
      release_dir_ = in_contact ? Eigen::Vector2d(e.normalized()) : Eigen::Vector2d::Zero();
      ++holds_released_;
    }
  } else if (released_ && rehold_rate_rad_ > 0) {
    // Let go on an edge, the foot turns onto the surface and stops there: once it turns on
    // (along the way it turned away) slower than rehold_rate, in contact, on kReholdTicks ticks,
    // it lies on the surface and is held again, checked from then on against the orientation it
    // has come to rest in. Let go without ground, it is held again once it touches.
    const bool edge_released = release_dir_.squaredNorm() > 0;
    const bool still = in_contact && w.dot(release_dir_) < rehold_rate_rad_ &&
                       (!edge_released || (c.cop_valid && c.cop_inside() > rehold_margin_));
    still_ticks_ = still ? still_ticks_ + 1 : 0;
    if (still_ticks_ >= kReholdTicks) {
      mode_ = Mode::Held;
      released_ = false;
      hold_quat_ = c.sole_quat;
      ++holds_retaken_;
      // Its contact went while it was held on an edge (the edge chattered): back on the borders of
      // that edge the ground still pushes, it is held on them again, rolling on from where it is.
      std::array<int, 2> still_on{0, 0};
      for (int axis = 0; axis < 2; ++axis)
        if (edge_lost_[axis] && c.cop_valid && c.cop_gap(axis, edge_lost_[axis]) < edge_band_) still_on[axis] = edge_lost_[axis];
      if (still_on[0] || still_on[1]) hold_on_edge(still_on, Rs);
      edge_lost_ = {0, 0};
    }
  }
  if (mode_ == Mode::Held) {
    support_out_->in_support[k] = true;
    support_out_->phase = SupportPhase::Double;
    support_out_->min_force[k] = std::max(support_out_->min_force[k], hold_force_);
    support_out_->damping[k] = hold_damping_;
    support_out_->max_force[k] = force_bound(tick.time);
    support_out_->edge[k] = edge_;
  }

  if (pivot_ && c.cop_valid) pivot_point_ = Eigen::Vector3d(c.cop[0], c.cop[1], 0);
  double delta[3], rate[3], acc[3];
  for (int a = 0; a < 3; ++a) {
    delta[a] = filter_[a].offset();
    rate[a] = filter_[a].rate();
    acc[a] = filter_[a].step(lambda[a]);
  }
  out.pos[2] += delta[0];
  out.vel[2] += rate[0];
  out.acc[2] += acc[0];
  // Roll and pitch about the contact frame's x and y axes.
  const Eigen::Quaterniond qd(plan.quat[0], plan.quat[1], plan.quat[2], plan.quat[3]);
  const Eigen::Matrix3d Rd = qd.normalized().toRotationMatrix();
  auto turn = [](double roll, double pitch) {
    return Eigen::Matrix3d(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  };
  const Eigen::Matrix3d Rm = turn(delta[1], delta[2]);
  const Eigen::Quaterniond qm(Rd * Rm);
  out.quat = {qm.w(), qm.x(), qm.y(), qm.z()};
  const Eigen::Vector3d w_rot(rate[1], rate[2], 0), a_rot(acc[1], acc[2], 0);
  const Eigen::Vector3d w_add = Rd * w_rot, a_add = Rd * a_rot;
  for (int i = 0; i < 3; ++i) {
    out.ang_vel[i] += w_add[i];
    out.ang_acc[i] += a_add[i];
  }
  if (mode_ == Mode::Held && (edge_[0] || edge_[1])) edge_reference(out);
  if (!pivot_) return;
  // Turned about the pivot r, the sole centre moves by r − R r: its rate −ω × r, its
  // acceleration −α × r (the pivot held over the tick). The offset is summed over the ticks so
  // that a centre of pressure moving across the sole moves no reference.
  const Eigen::Vector3d& r = pivot_point_;
  const Eigen::Vector3d p_add = Rd * pivot_offset_, v_add = Rd * (-w_rot.cross(r)), pa_add = Rd * (-a_rot.cross(r));
  for (int i = 0; i < 3; ++i) {
    out.pos[i] += p_add[i];
    out.vel[i] += v_add[i];
    out.acc[i] += pa_add[i];
  }
  pivot_offset_ += Rm * r - turn(filter_[1].offset(), filter_[2].offset()) * r;
}

void ImpedanceCompensator::summarize(Summary& s) const {
  s.set("impedance_contacts_detected", contacts_detected_);
  s.set("impedance_holds_released", holds_released_);
  s.set("impedance_holds_retaken", holds_retaken_);
  s.set("impedance_edge_holds", edge_holds_);
  s.set("impedance_trips", trips_);
}

}  // namespace wbc::plugins
