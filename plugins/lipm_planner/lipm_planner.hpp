#pragma once
// The walking pattern of the paper: footsteps (a plan file, `footsteps`, or straight along x), the
// CoM by ZMP preview control on the LIPM, swing-foot trajectories from the foot's actual pose at
// lift-off, and the support-phase state machine.
//
// ZMP transitions are smoothsteps. Timeline: initial double support (`initial_double_support` s) while the ZMP moves from under the
// CoM to the first support foot; then per step single support (its step_time − double_support_time) with the other
// foot swinging, and double support while the ZMP moves to the foot that landed. Without a plan
// file step k places the swing foot at x0 + (k + 1)·stride (the last step closes beside the other
// foot), keeping its y (footsteps/straight_line.hpp). After the last step the ZMP goes to the
// middle of the feet; the run ends `settle_time` later. A swing foot turns from its last yaw to
// its footstep's over the swing (a quintic); the heading the planner publishes for the pelvis
// and torso is the mean of the feet's yaws. Footstep heights (known terrain) move the CoM height
// with the support (height_keys_).
//
// Late contact (beyond the paper; on when the `contact` input is connected). A foot without
// contact at its planned touchdown is first left to the plan (late by its tracking lag, it lands
// as planned); once it is kPitDepth below its footstep, or kLateAfter has passed, still without
// contact, the ground is lower than planned: the foot goes back to swing and seeks it from where
// it is, heel first, at `descent_speed` (SwingTrajectory::eval_seek), and the plan waits for it —
// its clock stops kLateDoubleSupport before that double support ends, so the found foot takes the
// weight over that much double support — until contact, `max_wait` after the planned touchdown
// or `max_extension` below the footstep. The CoM goes down with the seeking sole and stays at the
// depth where the foot was found while that foot is in support (kComHeightRate, at most
// kComAccMax), so that the leg in the pit meets its floor bent and the other leg bends.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "footstep.hpp"
#include "liftoff_reach.hpp"
#include "preview_control.hpp"
#include "swing_trajectory.hpp"
#include "wbc/component.hpp"
#include "wbc/model/model.hpp"
#include "wbc/model/support_polygon.hpp"
#include "wbc/types/contact.hpp"
#include "wbc/types/references.hpp"
#include "wbc/types/robot_state.hpp"

namespace wbc::plugins {

class LipmPlanner : public Component {
 public:
  void declare(Interface& io) override;
  void configure() override;
  void start() override;
  void update(const Tick& tick) override;
  void summarize(Summary& s) const override;
  const char* progress() const override { return phase_text_.load(std::memory_order_relaxed); }

  // For tests: the ZMP reference at time t (after the first update).
  Eigen::Vector2d zmp_reference(double t) const;
  const PreviewGains& gains() const { return gains_; }

 private:
  void make_plan(const RobotState& s);
  Eigen::Vector2d zmp_at(long tick) const;
  void preview_step(long tick);
  Eigen::Vector3d sole_position(int foot) const;  // after forward_kinematics
  SupportPolygon sole_polygon(int foot, int margin) const;  // after forward_kinematics
  double sole_yaw(int foot) const;                 // after forward_kinematics
  // The timeline: the step at plan time t (−1 before the first; steps_ and beyond after the
  // last), when step k starts, and the time t into step k. Steps of equal step_time form runs
  // (run_start_: from the end of the initial double support): within a run a start is the run's
  // start plus a multiple of the step time, so that a plan of equal steps has the times of
  // t0 + k·T exactly.
  int step_at(double t) const;
  double step_start(int k) const;
  double time_in_step(double t, int k) const;
  double single_support(int k) const { return plan_[k].step_time - plan_[k].double_support_time; }
  void load_plan();  // configure: the plan file, or the straight line's timing
  void fill_zmp(size_t from);
  // Online (walk_command connected): the command sampled within its limits, and footsteps
  // first .. first + preview_steps_ − 1 made from it (or the closing step when it says stop).
  void sample_command();
  int first_foot_for_command() const;  // the foot on the side the sampled command moves to
  // Footsteps from `first` on; the ZMP reference re-made from tick fill_from (default: the
  // start of footstep first).
  void replan_from(int first, long fill_from = -1);
  // Standing after a stop, a command to walk: a new run of footsteps from plan tick k, its first
  // a preview horizon and a double support later (false: no room left in the plan's capacity).
  bool restart_walk(long k);
  void restart_lipm_from_state(const RobotState& s, long k);
  // The planned pose of `foot` before footstep j: its last footstep, or where it stood.
  void pose_before(int foot, int j, Eigen::Vector2d& p, double& yaw) const;
  void unwrap_yaw(int j);             // yaw_before_[j + 1] from footstep j
  void publish_footsteps(int first);  // footstep_plan from footstep first on

  Input<RobotState> state_;
  Input<ContactWrenches> contact_;
  Input<WalkCommand> command_;
  Input<StepAdjustment> adjust_;
  Output<CentroidalReference> com_ref_;
  Output<Support> support_;
  Output<SwingFootReference> swing_;
  Output<FootstepPlan> footsteps_out_;

  // parameters
  std::string robot_file_, first_foot_, footsteps_file_;
  double max_reach_ = 0.6, max_turn_deg_ = 45, max_rise_ = 0.2;
  // online
  int max_steps_ = 400;
  double max_speed_ = 0.35, max_side_speed_ = 0.15, max_yaw_rate_deg_ = 30, max_acceleration_ = 0.5;
  int steps_ = 6;
  double stride_ = 0.35, step_time_ = 0.7, ds_time_ = 0.14, initial_ds_ = 1.0, settle_ = 2.0;
  double lift_ = 0.12, touchdown_velocity_ = -0.1, landing_height_ = 0, preview_time_ = 1.6, qe_ = 1.0, r_ = 1e-6;
  double com_height_ = 0.0;
  double com_drop_ = 0;  // standing CoM height above the soles less com_height (0: not set)
  // A plan's reach (liftoff_reach.hpp): the CoM height lowered (com_drop_) until the CoM at each
  // lift-off is within max_com_reach of the lifting sole; the plan's reach at the standing height.
  double max_com_reach_ = 0.91, max_com_lowering_ = 0.08, liftoff_reach_ = 0;
  bool reach_lowered_ = false;
  static constexpr long kReachSearchTicks = 5;  // the search's servo step, in planner ticks
  void lower_for_reach();     // make_plan, after the ZMP reference (a plan of footsteps)
  void lower_for_commands();  // configure (online)
  void lower_to_reach(const ZmpReference& zmp, const std::vector<LiftOff>& lifts);  // zc_, gains_
  double descent_speed_ = 0.3, max_wait_ = 0.4, max_extension_ = 0.08;

  Model model_;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd q_, v_;
  FrameRef sole_[2];
  std::vector<FrameRef> corners_[2];  // sole corner points
  double lowest_sole_point(int foot) const;
  PreviewGains gains_;
  int first_ = 0;  // foot of the first step
  double zc_ = 0, ground_z_ = 0, dt_ = 0.001;

  // plan (sized in configure, filled at the first tick)
  std::vector<Eigen::Vector2d> zmp_;      // ZMP reference per tick, plus the preview horizon
  std::vector<Footstep> plan_;            // the footsteps (targets filled at start for the straight line)
  // A stabiliser's moves of the footsteps (step_adjustment input): the ZMP reference goes through
  // plan_[k].pos + moved_[k]; the swing trajectory stays the plan's (the stabiliser adds its move).
  std::vector<Eigen::Vector2d> moved_;
  // A landed foot's offset from its footstep (reanchor): the ZMP reference goes through it.
  std::vector<Eigen::Vector2d> landed_off_;
  bool reanchor_ = true, late_contact_ = true;
  double reanchor_margin_ = 0.03;
  int reanchors_ = 0;
  Eigen::Vector2d planned_xy(int k) const;
  Eigen::Vector2d target_xy(int k) const;
  std::array<std::array<Eigen::Vector2d, 4>, 2> footprint_[2];  // sole frame: [foot][margin 0, reanchor_margin]
  std::vector<int> run_first_;            // first step of each run of equal step times
  std::vector<double> run_start_;         // its start, from the end of the initial double support
  // Each foot's yaw from its yaw at the start (unwrapped: a plan may turn beyond ±180°) before
  // step k, k = 0..steps_.
  std::vector<std::array<double, 2>> yaw_before_;
  Quintic swing_yaw_;                      // the swing foot's yaw offset over the swing
  // The support height the CoM keeps its height above (known footstep heights): rest-to-rest
  // quintics between keys (plan time, height). A step up rises after its touchdown, over its
  // double support and the next single support (the leg that landed higher extends, never
  // beyond its standing length); a step down is lowered over its swing, reached at touchdown.
  struct HeightKey {
    double t, z;
  };
  std::vector<HeightKey> height_keys_;
  std::vector<double> step_from_z_;  // the planned height each step's foot leaves from
  static constexpr double kLevel = 0.005;  // m: footsteps closer than this in height are level
  void support_height(double t, double& z, double& v, double& a) const;
  Eigen::Vector3d foot_pos_[2];           // nominal sole positions (updated at landing)
  double yaw0_[2] = {0, 0};  // the feet's yaws at the start
  double heading0_ = 0;      // the pelvis's yaw at the start
  PreviewState lipm_;
  Eigen::Vector3d com0_ = Eigen::Vector3d::Zero(), base0_ = Eigen::Vector3d::Zero();
  double heel_pitch_ = 4.0, heel_pitch_swing_ = 0.56, apex_phase_ = 0.5;
  SwingTrajectory swing_traj_;
  int swing_step_ = -1;                   // step whose swing is planned
  int steps_completed_ = 0;
  int checked_step_ = -1;
  // The next step's completion: its foot's contact ticks in the last kHeldWindow before its due
  // tick (the end of the double support after it), that tick, the last plan tick counted.
  static constexpr double kHeldWindow = 0.02;  // s
  long held_ticks_ = 0, held_due_ = -1, held_k_ = -1;
  long long end_tick_ = 0;
  // late contact: plan tick = tick − delay_
  long delay_ = 0;
  double delay_time_ = 0;
  int watch_step_ = -1;         // step whose foot is late, watched for a pit, or -1
  int waiting_step_ = -1;       // step whose foot seeks the ground (the plan waits for it), or -1
  int checked_touchdown_ = -1;  // last step whose touchdown was checked for contact
  int reanchor_step_ = -1, reanchor_wait_ = 0;  // a touchdown's re-anchor check waiting for the stabiliser's move
  static constexpr int kReanchorWait = 3;        // ticks it waits at most
  void reanchor_if_off(int step, const RobotState& s, long k);
  long late_ticks_ = 0, seek_ticks_ = 0;  // since the planned touchdown, since the seek began
  double seek_z0_ = 0, seek_v0_ = 0;      // the sole's height and vertical velocity when it began
  static constexpr double kPitDepth = 0.005, kLateAfter = 0.04;  // m, s
  double landed_depth_[2] = {0, 0};  // how far below its footstep each foot was found
  double com_off_ = 0, com_off_vel_ = 0, com_off_acc_ = 0;  // CoM height offset from the plan's
  static constexpr double kComHeightRate = 40;  // rad/s
  static constexpr double kComLoweringBlend = 0.005;  // m
  static constexpr double kComAccMax = 3.0;           // m/s², the CoM height offset's acceleration
  static double com_lowering(double depth);
  static double com_lowering_slope(double depth);
  static double com_lowering_curvature(double depth);
  static constexpr double kLateDoubleSupport = 0.06;  // s of double support left after a late contact
  long long late_contacts_ = 0, footstep_moves_ = 0;
  double longest_wait_ = 0, deepest_found_ = 0;  // s, m below the footstep (measured)
  // Each completed footstep's sole against its plan: ground-plane position and yaw errors.
  double fs_pos_max_ = 0, fs_pos_sum_ = 0, fs_yaw_max_ = 0, fs_yaw_sum_ = 0;
  int fs_count_ = 0;
  // Online: the footsteps follow the ideal path of the feet's mid-point (x, y, yaw) the sampled
  // commands integrate, mid_[j] before footstep j; lateral motion and turns are taken by the foot
  // on their side (twice the step's share; the other foot closes to the standing width).
  bool online_ = false, closed_ = false, started_ = true;
  size_t filled_ = 0;                 // ZMP ticks filled
  // closes_[k]: footstep k closed a walk and footstep k + 1 starts the next one from standing (its
  // run starts after an initial double support). While the robot stands after a stop the plan's
  // clock holds at hold_tick_ (the closing double support's end: the preview sees the standing
  // ZMP), for stand_ticks_ so far.
  std::vector<unsigned char> closes_;
  long hold_tick_ = 0;
  long long stand_ticks_ = 0, restarts_ = 0, restarts_refused_ = 0;
  bool refused_ = false;  // a restart refused since the last stop
  int sampled_step_ = -1, preview_steps_ = 0;
  std::vector<Eigen::Vector3d> mid_;
  Eigen::Vector3d cmd_ = Eigen::Vector3d::Zero();  // vx, vy, yaw rate in force (limited)
  bool walk_ = false;
  bool replan_from_state_ = true;
  double half_width_ = 0.09;
  long long commands_limited_ = 0;
  std::atomic<const char*> phase_text_{"not started"};
};

}  // namespace wbc::plugins
