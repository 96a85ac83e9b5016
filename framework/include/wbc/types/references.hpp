#pragma once
// What planners and compensators hand to the whole-body task set: the CoM (centroidal)
// reference, which feet are in support, and the swing foot's reference. World frame; the swing
// foot's frame is its sole site; quaternions (w, x, y, z).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "wbc/port_type.hpp"

namespace wbc {

struct CentroidalReference {
  bool valid = false;  // false: the task set holds the CoM where it was at start
  std::array<double, 3> com{}, com_vel{}, com_acc{};
  std::array<double, 3> zmp{};  // the planner's ZMP reference (for logs and checks)
  // The heading the pelvis and torso are to turn to: yaw about z from their heading at the start
  // (rad), its rate and acceleration (0 for a walk that does not turn).
  double heading = 0, heading_rate = 0, heading_acc = 0;
};

enum class SupportPhase : int { Double = 0, LeftSupport = 1, RightSupport = 2 };

struct Support {
  bool valid = false;                 // false: both feet in support
  SupportPhase phase = SupportPhase::Double;
  std::array<bool, 2> in_support{true, true};
  int step = 0;                       // footstep index
  bool plan_done = false;
  // Smallest normal force (N) the task set plans on each support foot: a foot held in support
  // after an early landing is pressed onto the ground instead of resting there unloaded.
  std::array<double, 2> min_force{0, 0};
  // Largest normal force (N) the task set plans on each support foot (infinite: no bound): a foot
  // that has just landed takes the weight over a ramp instead of at once.
  std::array<double, 2> max_force{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  // Extra velocity damping k of a support foot's contact rows, J ξ̈ + J̇ ξ̇ = −k J ξ̇ (1/s), on top
  // of the task set's contact_damping: a held foot's landing velocity is taken out.
  std::array<double, 2> damping{0, 0};
  // A support foot resting on an edge or a corner of its sole, per foot and sole axis (x, y): −1
  // on its low (back, right) border, +1 on its high (front, left) one, 0 across. Only the sole's
  // corners on those borders carry force; the foot turns freely about them, that rotation
  // following the swing-foot reference's orientation.
  std::array<std::array<int, 2>, 2> edge{};
};

struct SwingFootReference {
  int foot = -1;  // 0 left, 1 right, -1 none
  double phase = 0;  // progress of the swing, 0 at lift-off, 1 at the planned touchdown
  std::array<double, 3> pos{}, vel{}, acc{};
  std::array<double, 4> quat{1, 0, 0, 0};
  std::array<double, 3> ang_vel{}, ang_acc{};
  std::array<double, 4> touchdown_quat{1, 0, 0, 0};  // the orientation it is to land with
};

// What the task set reports each tick (for logs): measured and reference CoM, contact forces.
struct TaskSetStatus {
  std::array<double, 3> com{}, com_vel{}, com_ref{};
  std::array<double, 3> zmp{};  // ZMP of the measured foot wrenches (z: ground height)
  std::array<double, 2> foot_fz{};
  // Per foot (sole frame): actual position, velocity, roll-pitch-yaw; desired position and
  // velocity (the swing reference, or where a support foot is held).
  std::array<std::array<double, 3>, 2> foot_pos{}, foot_vel{}, foot_rpy{}, foot_des{}, foot_des_vel{};
};

// A walking command for a planner that makes its footsteps online: velocities in the frame of
// the robot's heading, sampled at each footstep. walk = false: stop (close the feet, stand; a
// later walk starts again from standing); with end_run as well, the run then ends once the robot
// has stood planner.settle_time.
struct WalkCommand {
  bool walk = false;
  double vx = 0, vy = 0;  // m/s, forward and to the left
  double yaw_rate = 0;    // rad/s, to the left
  bool end_run = false;
};

// A stabiliser's move of one footstep from the plan (ground plane, world): the planner re-makes
// its ZMP reference through the moved footstep, so that the CoM goes where the foot lands.
struct StepAdjustment {
  int step = -1;  // footstep index, -1: none
  std::array<double, 2> offset{};  // m
};

// The plan's footsteps, for displays (the live viewer's footprints): set when the plan is made.
// Not logged (its length is the plan's); the summary's "planned_footsteps" lists the same.
struct FootstepPlan {
  struct Step {
    int foot = 0;                     // 0 left, 1 right
    std::array<double, 3> pos{};      // sole centre target, world
    double yaw = 0;                   // rad
  };
  std::vector<Step> steps;
  long revision = 0;  // counts changes (a planner making footsteps online changes them each step)
};

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::CentroidalReference> {
  static constexpr const char* name = "CentroidalReference";
  static void columns(const wbc::CentroidalReference&, std::vector<std::string>& c) {
    for (const char* n : {"com_x", "com_y", "com_z", "vel_x", "vel_y", "vel_z", "acc_x", "acc_y",
                          "acc_z", "zmp_x", "zmp_y", "zmp_z", "heading", "heading_rate", "heading_acc"})
      c.push_back(n);
  }
  static void write(const wbc::CentroidalReference& r, double* o) {
    for (const auto* a : {&r.com, &r.com_vel, &r.com_acc, &r.zmp})
      for (double v : *a) *o++ = v;
    *o++ = r.heading;
    *o++ = r.heading_rate;
    *o++ = r.heading_acc;
  }
};

template <>
struct wbc::PortTraits<wbc::Support> {
  static constexpr const char* name = "Support";
  static void columns(const wbc::Support&, std::vector<std::string>& c) {
    for (const char* n : {"phase", "left_support", "right_support", "step", "left_min_force", "right_min_force",
                          "left_max_force", "right_max_force", "left_edge_x", "left_edge_y", "right_edge_x", "right_edge_y"})
      c.push_back(n);
  }
  static void write(const wbc::Support& s, double* o) {
    o[0] = static_cast<double>(s.phase);
    o[1] = s.in_support[0];
    o[2] = s.in_support[1];
    o[3] = s.step;
    o[4] = s.min_force[0];
    o[5] = s.min_force[1];
    o[6] = s.max_force[0];
    o[7] = s.max_force[1];
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 2; ++i) o[8 + 2 * k + i] = s.edge[k][i];
  }
};

template <>
struct wbc::PortTraits<wbc::SwingFootReference> {
  static constexpr const char* name = "SwingFootReference";
  static void columns(const wbc::SwingFootReference&, std::vector<std::string>& c) {
    for (const char* n : {"foot", "phase", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "qw", "qx",
                          "qy", "qz", "wx", "wy", "wz", "dwx", "dwy", "dwz"})
      c.push_back(n);
  }
  static void write(const wbc::SwingFootReference& r, double* o) {
    *o++ = r.foot;
    *o++ = r.phase;
    for (double v : r.pos) *o++ = v;
    for (double v : r.vel) *o++ = v;
    for (double v : r.acc) *o++ = v;
    for (double v : r.quat) *o++ = v;
    for (double v : r.ang_vel) *o++ = v;
    for (double v : r.ang_acc) *o++ = v;
  }
};

template <>
struct wbc::PortTraits<wbc::TaskSetStatus> {
  static constexpr const char* name = "TaskSetStatus";
  static void columns(const wbc::TaskSetStatus&, std::vector<std::string>& c) {
    for (const char* n : {"com_x", "com_y", "com_z", "com_vx", "com_vy", "com_vz", "ref_x", "ref_y",
                          "ref_z", "zmp_x", "zmp_y", "zmp_z", "left_fz", "right_fz"})
      c.push_back(n);
    for (const char* foot : {"left", "right"})
      for (const char* q : {"_x", "_y", "_z", "_vx", "_vy", "_vz", "_roll", "_pitch", "_yaw", "_des_x",
                            "_des_y", "_des_z", "_des_vx", "_des_vy", "_des_vz"})
        c.push_back(std::string(foot) + q);
  }
  static void write(const wbc::TaskSetStatus& s, double* o) {
    for (const auto* a : {&s.com, &s.com_vel, &s.com_ref, &s.zmp})
      for (double v : *a) *o++ = v;
    *o++ = s.foot_fz[0];
    *o++ = s.foot_fz[1];
    for (int k = 0; k < 2; ++k)
      for (const auto* a : {&s.foot_pos[k], &s.foot_vel[k], &s.foot_rpy[k], &s.foot_des[k], &s.foot_des_vel[k]})
        for (double v : *a) *o++ = v;
  }
};

template <>
struct wbc::PortTraits<wbc::WalkCommand> {
  static constexpr const char* name = "WalkCommand";
  static void columns(const wbc::WalkCommand&, std::vector<std::string>& c) {
    for (const char* n : {"walk", "vx", "vy", "yaw_rate"}) c.push_back(n);
  }
  static void write(const wbc::WalkCommand& w, double* o) {
    o[0] = w.walk;
    o[1] = w.vx;
    o[2] = w.vy;
    o[3] = w.yaw_rate;
  }
};

template <>
struct wbc::PortTraits<wbc::StepAdjustment> {
  static constexpr const char* name = "StepAdjustment";
  static void columns(const wbc::StepAdjustment&, std::vector<std::string>& c) {
    for (const char* n : {"step", "dx", "dy"}) c.push_back(n);
  }
  static void write(const wbc::StepAdjustment& a, double* o) {
    o[0] = a.step;
    o[1] = a.offset[0];
    o[2] = a.offset[1];
  }
};

WBC_PORT_TYPE_NAME(wbc::FootstepPlan, "FootstepPlan");
