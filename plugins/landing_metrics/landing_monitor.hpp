#pragma once
// Measures every touchdown of a walk for the summary (evaluation, not control: it reads the
// simulator's ground truth, contact flags and ground wrenches). A touchdown is the first contact
// of a foot after the plan lifted it and the foot was off the ground for `airborne_min` (a scuff
// right after lift-off is not one; a foot the plan puts back into swing before it touched, to
// seek lower ground, is the same touchdown); per touchdown: the planned and the actual contact
// time, the largest ground z force within `peak_window` of first contact over the robot's weight,
// the contact losses (contact lost for at least `loss_min` after first contact, before the plan
// lifts that foot again) and the slip (sole-centre travel in the ground plane while in contact).
// A contact that the foot leaves for `graze_flight` or longer while the plan still swings it was no
// touchdown either (the foot grazed an obstacle, or chattered on the one it lifted off): it is
// counted as the landing's `swing_contacts` and the touchdown is the next contact.
// Summary: `landings` (one object per touchdown) and the aggregates `landing_peak_over_weight_max`,
// `landing_contact_losses_total`, `landing_slip_max_m`, `landing_swing_contacts_total`; and
// `leg_clearance_min_m`, how close the legs came over the run (neither simulator collides the
// robot with itself: a foot put through the other is only seen here; not for a robot whose legs
// have no capsule or box).

#include <memory>
#include <string>
#include <vector>

#include "wbc/component.hpp"
#include "wbc/model/leg_clearance.hpp"
#include "wbc/model/model.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class LandingMonitor : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;

 private:
  struct Landing {
    int foot = 0, step = 0;
    double planned_time = -1, contact_time = -1, peak = 0, slip = 0;
    int losses = 0;
    int swing_contacts = 0;  // contacts the foot flew on from before its touchdown
  };
  struct FootTrack {
    int open = -1;          // index of the landing being measured, or -1
    bool lifted = false;    // the foot has been off the ground for airborne_min since its swing began
    double air_since = -1;  // off the ground since (before lifted), or -1
    bool swinging = false;  // the plan's view at the last tick
    double off_since = -1;  // contact lost at (after first contact), or -1
    bool loss_counted = false;
    bool had_contact = false;
    Eigen::Vector3d last_sole = Eigen::Vector3d::Zero();
  };

  Input<RobotState> state_;
  Input<Support> support_;
  std::string robot_file_;
  double peak_window_ = 0.1, loss_min_ = 0.002, airborne_min_ = 0.02, graze_flight_ = 0.1;
  int max_landings_ = 10000;

  Model model_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd q_;
  FrameRef sole_[2];
  double weight_ = 1;
  LegShapes legs_;
  double min_clearance_ = 0;
  std::vector<Landing> landings_;  // capacity reserved in configure
  long long dropped_ = 0;
  FootTrack track_[2];
};

}  // namespace wbc::plugins
