#pragma once
// The paper's soft-landing compensator (eq. 1–3) between the planner and the task set. On the
// swing foot's contact frame (its sole) it modifies z, roll and pitch of the planned reference
// with the desired impedance (M_d, B_d, K_d per axis) driven by the ankle F/T wrench λ:
//   ẍ_m = ẍ_d + M_d⁻¹(λ − B_d δ̇ − K_d δ),  δ = x_m − x_d  (eq. 2, admittance form),
// and hands (x_m, ẋ_m, ẍ_m) to the task set, whose swing task applies eq. 3,
// ẍ_r = ẍ_m + K_v (ẋ_m − ẋ) + K_p (x_m − x) (tasks.swing_kp / swing_kd).
// λ is the ground's wrench on the sole (plugins/contact_estimator: the ankle F/T without the foot's
// own weight and inertia). Contact: the estimator's flag (F_z > 10 N or |τ_x|, |τ_y| > 3 N·m at
// the sole, confirmed), checked from `detect_after` of the swing on; once seen, the compensator
// stays engaged until the foot is in support, where the modification resets to the plan. Before
// that the plan passes unchanged.
//
// The held landing (beyond the paper, `hold`, on by default): from the contact on, `task_support`
// puts the foot into support for the task set, pressed down with at least `hold_force` and its
// remaining velocity damped out (`hold_damping`), until the plan puts it down; through the double
// support that follows, the foot that landed keeps `hold_force`. A held foot that turns away from
// the orientation it was to land with (more than `hold_tilt`) is on the edge of a tilted surface:
// it is let go, and the roll and pitch impedance turns it onto the surface as in the paper; once it
// has stopped turning there (`rehold_rate`) it lies on the surface and is held again. A held foot
// that loses its contact is let go too, and held again when it touches.
// A held foot that turns away so about an edge or a corner of its sole (its centre of pressure on
// the sole's border: a tilted box's raised edge; not a heel strike, which turns back to flat) is
// instead held on that edge (`edge_rate`, beyond the paper): only the corners there carry force
// and the sole rolls onto
// the surface at `edge_rate`, its orientation a task of the QP; once the ground pushes the sole
// inside its border again it lies on the surface and is held there. Still on its edge when the
// plan puts it down, it rolls on in the support (swing_ref then names that foot).
// It turns the foot about the centre of pressure (`pivot`, beyond the paper): the corner or edge
// the ground pushes stays where it is and the rest of the sole comes down onto the surface;
// turned about the sole centre (the paper, `pivot` false), the edge in contact rises off it.
//
// A contact that begins earlier in the swing, after the foot was free 3 cm up, is a trip
// (trip_reflex.hpp): the foot stops moving across while it rises by `trip_lift`, then goes on.

// Why δ = x_m − x_d and not the paper's e = x_d − x (measured): the filter then depends only on
// λ, not on the QP's tracking error, which eq. 3 already feeds back; using the measured x would
// count that error twice and couple the impedance with the tracking gains.

#include <memory>
#include <string>

#include "impedance_filter.hpp"
#include "trip_reflex.hpp"
#include "wbc/component.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/references.hpp"

namespace wbc::plugins {

class ImpedanceCompensator : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  Input<ContactWrenches> contact_;
  Input<Support> support_;
  Input<SwingFootReference> plan_;
  Output<SwingFootReference> out_;
  Output<Support> support_out_;
  void reset_landing(int foot);
  double force_bound(double time) const;

  double m_z_ = 5, b_z_ = 300, k_z_ = 2000;
  double m_rot_ = 0.05, b_rot_ = 3, k_rot_ = 30;
  double detect_after_ = 0.5, hold_force_ = 40.0, hold_damping_ = 60.0, hold_tilt_ = 1.0, hold_tilt_rad_ = 0;
  double hold_force_rate_ = 10000, contact_time_ = 0;
  bool hold_ = true, pivot_ = true;
  double rehold_rate_ = 10, rehold_rate_rad_ = 0, rehold_margin_ = 0.01;
  double edge_rate_ = 60, edge_rate_rad_ = 0, edge_band_ = 0.005, edge_max_ = 30, edge_max_rad_ = 0;
  std::array<int, 2> edge_{0, 0};      // held on an edge: Support::edge of the foot, {0, 0} off
  std::array<int, 2> edge_lost_{0, 0};  // the edge it was held on when its contact went
  Eigen::Matrix3d edge_R0_ = Eigen::Matrix3d::Identity();  // the sole's orientation when it came onto the edge
  double edge_angle_ = 0;              // how far the reference has rolled
  int edge_off_ticks_ = 0;             // consecutive ticks the centre of pressure has been off the edge
  void hold_on_edge(const std::array<int, 2>& edge, const Eigen::Matrix3d& R);
  bool update_edge(const FootContactEstimate& c, double dt);  // false: the foot has come off its edge
  void edge_reference(SwingFootReference& out) const;         // the orientation of a foot held on an edge
  static Eigen::Vector3d edge_axis(const std::array<int, 2>& edge, bool unit);
  static constexpr int kReholdTicks = 3;  // a released foot at rest this many ticks is held again
  Eigen::Vector2d release_dir_ = Eigen::Vector2d::Zero();  // the way it turned away when let go (roll, pitch; 0: lost its ground)
  bool released_ = false;  // let go on an edge in this swing, not held again yet
  int still_ticks_ = 0;    // consecutive ticks the released foot has turned slower than rehold_rate in contact
  std::array<double, 4> hold_quat_{1, 0, 0, 0};  // the orientation a held foot is checked against
  // The landing's roll and pitch offsets turn the sole about the centre of pressure: its last
  // measured place on the sole, and the sole centre's displacement that rotation has made so far
  // (both in the plan's sole frame).
  Eigen::Vector3d pivot_point_ = Eigen::Vector3d::Zero(), pivot_offset_ = Eigen::Vector3d::Zero();
  bool landed_touched_ = false;  // the landing foot has touched (at contact_time_): its force bound ramps from there
  ImpedanceFilter filter_[3];  // z, roll, pitch
  TripReflexParams trip_params_;
  TripReflex trip_;

  // The landing of the current swing foot: Free (no contact yet), Held (in support for the task
  // set), Engaged (the paper's impedance-modified swing: hold off, or let go on an edge).
  enum class Mode { Free, Held, Engaged };
  Mode mode_ = Mode::Free;
  int swing_foot_ = -1;
  int landed_foot_ = -1;  // the foot of the last swing, through the double support after it
  long long contacts_detected_ = 0, holds_released_ = 0, holds_retaken_ = 0, edge_holds_ = 0, trips_ = 0;
};

}  // namespace wbc::plugins
