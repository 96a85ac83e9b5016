#pragma once
// What the simulator (or the robot) reports each control tick, and what the controller commands.
// Fixed-size (up to kMaxJoints joints): copying never allocates. Joint order is the robot
// description's (its hinges in tree order).
//
// Conventions: quaternion (w, x, y, z); base_linvel in the world frame, base_angvel in the BASE
// frame (so [base_linvel; base_angvel; qd] is the model's generalised velocity v); foot wrenches
// in the F/T sensor frame, the wrench the foot applies to the leg (standing: force z > 0);
// index 0 left, 1 right. ground_wrench is simulation ground truth for evaluation (landing metrics,
// estimator tests), never for a controller: the wrench the ground and obstacles apply to each foot,
// world frame, torque about the sole centre.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "wbc/port_type.hpp"

namespace wbc {

inline constexpr int kMaxJoints = 32;

struct Wrench {
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};

// The yaw (about the world z axis) of a quaternion (w, x, y, z): where its x axis points in the
// ground plane.
inline double quat_yaw(const std::array<double, 4>& q) {
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

struct RobotState {
  std::uint64_t step = 0;  // control tick index k
  double time = 0;
  std::array<double, 3> base_pos{};
  std::array<double, 4> base_quat{1, 0, 0, 0};
  std::array<double, 3> base_linvel{};
  std::array<double, 3> base_angvel{};
  int nj = 0;
  std::array<double, kMaxJoints> q{}, qd{}, tau{};  // tau: the torque applied (after limits)
  std::array<Wrench, 2> foot_wrench{};
  std::array<bool, 2> foot_contact{};
  std::array<Wrench, 2> ground_wrench{};
};

struct JointCommand {
  std::uint64_t step = 0;  // the state step this command answers
  int nj = 0;
  std::array<double, kMaxJoints> tau{};
};

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::RobotState> {
  static constexpr const char* name = "RobotState";
  static void columns(const wbc::RobotState& s, std::vector<std::string>& c) {
    for (const char* n : {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
                          "base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"})
      c.push_back(n);
    for (const char* p : {"q", "qd", "tau"})
      for (int i = 0; i < s.nj; ++i) c.push_back(std::string(p) + std::to_string(i));
    for (const char* f : {"left", "right"})
      for (const char* n : {"_fx", "_fy", "_fz", "_tx", "_ty", "_tz"}) c.push_back(std::string(f) + n);
    c.push_back("left_contact");
    c.push_back("right_contact");
    for (const char* f : {"left", "right"})
      for (const char* n : {"_gfx", "_gfy", "_gfz", "_gtx", "_gty", "_gtz"}) c.push_back(std::string(f) + n);
  }
  static void write(const wbc::RobotState& s, double* o) {
    for (double v : s.base_pos) *o++ = v;
    for (double v : s.base_quat) *o++ = v;
    for (double v : s.base_linvel) *o++ = v;
    for (double v : s.base_angvel) *o++ = v;
    for (int i = 0; i < s.nj; ++i) *o++ = s.q[i];
    for (int i = 0; i < s.nj; ++i) *o++ = s.qd[i];
    for (int i = 0; i < s.nj; ++i) *o++ = s.tau[i];
    for (const auto& w : s.foot_wrench) {
      for (double v : w.force) *o++ = v;
      for (double v : w.torque) *o++ = v;
    }
    for (bool b : s.foot_contact) *o++ = b ? 1.0 : 0.0;
    for (const auto& w : s.ground_wrench) {
      for (double v : w.force) *o++ = v;
      for (double v : w.torque) *o++ = v;
    }
  }
};

template <>
struct wbc::PortTraits<wbc::JointCommand> {
  static constexpr const char* name = "JointCommand";
  static void columns(const wbc::JointCommand& s, std::vector<std::string>& c) {
    for (int i = 0; i < s.nj; ++i) c.push_back("tau" + std::to_string(i));
  }
  static void write(const wbc::JointCommand& s, double* o) {
    for (int i = 0; i < s.nj; ++i) o[i] = s.tau[i];
  }
};
