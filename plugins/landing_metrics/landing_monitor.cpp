#include "landing_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "wbc/error.hpp"

namespace wbc::plugins {

void LandingMonitor::declare(Interface& io) {
  io.doc("Landing metrics of every touchdown (ground truth): peak force, contact losses, slip");
  io.input("state", state_).doc("the simulator's state: contact flags, ground wrenches, q");
  io.input("support", support_).doc("the plan's support: which foot swings, the step index");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("peak_window", peak_window_, 0.1).unit("s").range(0.001, 10)
      .doc("the peak force is the largest within this time after first contact");
  io.param("loss_min", loss_min_, 0.002).unit("s").range(0, 1)
      .doc("a contact loss lasts at least this long");
  io.param("airborne_min", airborne_min_, 0.02).unit("s").range(0, 1)
      .doc("a touchdown follows at least this long off the ground since the swing began (a foot "
           "that scuffs the ground right after lift-off has not landed)");
  io.param("graze_flight", graze_flight_, 0.1).unit("s").range(0.001, 10)
      .doc("a contact the foot then leaves for this long while it still swings in the plan was no touchdown (a graze)");
  io.param("max_landings", max_landings_, 10000).range(1, 10000000).doc("landings recorded at most");
}

void LandingMonitor::configure() {
  model_ = build_model(load_robot_parameter(robot_file_));
  data_ = std::make_unique<Data>(model_);
  q_.setZero(model_.nq);
  const RobotDescription& r = model_.description;
  for (int k = 0; k < 2; ++k) sole_[k] = model_.frame(r.sites[r.feet[k].sole_site].name);
  weight_ = r.total_mass * -r.gravity.z();
  legs_ = leg_shapes(model_);
  min_clearance_ = std::numeric_limits<double>::infinity();
  landings_.clear();
  landings_.reserve(static_cast<size_t>(max_landings_));
  for (auto& t : track_) t = FootTrack{};
}

void LandingMonitor::update(const Tick& tick) {
  const RobotState& s = *state_;
  const Support& sup = *support_;
  state_to_configuration(model_.description, s, q_, nullptr);
  forward_kinematics(model_, *data_, q_);
  min_clearance_ = std::min(min_clearance_, leg_clearance(*data_, legs_));
  const double t = tick.time, eps = 1e-9;
  for (int k = 0; k < 2; ++k) {
    FootTrack& f = track_[k];
    const bool swinging = sup.valid && !sup.in_support[k];
    const bool contact = s.foot_contact[k];
    const Eigen::Vector3d sole = frame_position(model_, *data_, sole_[k]);
    // The same step's foot back in swing before it touched (a late foot seeking the ground, as
    // plugins/lipm_planner does): the same landing goes on.
    const bool resumed = swinging && !f.swinging && f.open >= 0 && !f.had_contact &&
                         landings_[f.open].step == sup.step && landings_[f.open].foot == k;
    if (swinging && !f.swinging && !resumed) {  // lift-off in the plan: the last landing's support has ended
      f.open = -1;
      f.lifted = false;
      if (static_cast<int>(landings_.size()) < max_landings_) {
        Landing l;
        l.foot = k;
        l.step = sup.step;
        landings_.push_back(l);  // within the reserved capacity: no allocation
        f.open = static_cast<int>(landings_.size()) - 1;
      } else {
        ++dropped_;
      }
      f.had_contact = false;
      f.off_since = -1;
      f.air_since = -1;
    }
    if (f.open >= 0) {
      Landing& l = landings_[f.open];
      if (!swinging && f.swinging && l.planned_time < 0) l.planned_time = t;  // the planned touchdown
      if (!f.lifted) {
        if (contact) {
          f.air_since = -1;
        } else {
          if (f.air_since < 0) f.air_since = t;
          f.lifted = t - f.air_since >= airborne_min_ - eps;
        }
      }
      if (!f.had_contact && contact && f.lifted) {
        f.had_contact = true;
        l.contact_time = t;
        f.last_sole = sole;
      }
      if (f.had_contact) {
        if (t - l.contact_time <= peak_window_ + eps) l.peak = std::max(l.peak, s.ground_wrench[k].force[2] / weight_);
        if (contact) {
          l.slip += std::hypot(sole.x() - f.last_sole.x(), sole.y() - f.last_sole.y());
          f.off_since = -1;
        } else if (f.off_since < 0) {
          f.off_since = t;
          f.loss_counted = false;
        }
        if (!contact && !f.loss_counted && t - f.off_since >= loss_min_ - eps) {
          ++l.losses;
          f.loss_counted = true;
        }
        f.last_sole = sole;
        if (!contact && swinging && t - f.off_since >= graze_flight_ - eps) {
          // Flown on from it in swing: that contact was a graze; the touchdown is still to come.
          ++l.swing_contacts;
          l.contact_time = -1;
          l.peak = l.slip = 0;
          l.losses = 0;
          f.had_contact = false;
          f.off_since = -1;
        }
      }
    }
    f.swinging = swinging;
  }
}

void LandingMonitor::summarize(Summary& s) const {
  std::ostringstream js;
  js << "[";
  double peak_max = 0, slip_max = 0;
  long long losses = 0, swing_contacts = 0;
  for (size_t i = 0; i < landings_.size(); ++i) {
    const Landing& l = landings_[i];
    const bool landed = l.contact_time >= 0;
    auto num_or_null = [](bool ok, double v) { return ok ? Summary::number(v) : std::string("null"); };
    js << (i ? ",\n    " : "\n    ") << "{\"foot\": \"" << (l.foot == 0 ? "left" : "right") << "\", \"step\": " << l.step
       << ", \"planned_time_s\": " << num_or_null(l.planned_time >= 0, l.planned_time)
       << ", \"contact_time_s\": " << num_or_null(landed, l.contact_time)
       << ", \"peak_fz_over_weight\": " << num_or_null(landed, l.peak) << ", \"contact_losses\": " << l.losses
       << ", \"slip_m\": " << num_or_null(landed, l.slip) << ", \"swing_contacts\": " << l.swing_contacts << "}";
    if (landed) {
      peak_max = std::max(peak_max, l.peak);
      slip_max = std::max(slip_max, l.slip);
    }
    losses += l.losses;
    swing_contacts += l.swing_contacts;
  }
  js << (landings_.empty() ? "]" : "\n  ]");
  s.set_json("landings", js.str());
  s.set("landing_peak_over_weight_max", peak_max);
  s.set("landing_contact_losses_total", losses);
  s.set("landing_slip_max_m", slip_max);
  s.set("landing_swing_contacts_total", swing_contacts);
  if (!legs_.leg[0].empty() && !legs_.leg[1].empty()) s.set("leg_clearance_min_m", min_clearance_);
  if (dropped_) s.set("landings_not_recorded", dropped_);
}

}  // namespace wbc::plugins
