#pragma once
// What the ground does to each foot, as the controller estimates it from the ankle F/T sensors:
// the sensor wrench minus the foot's own gravity and inertia below the sensor
// (plugins/contact_estimator). Index 0 left, 1 right.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "wbc/port_type.hpp"

namespace wbc {

struct FootContactEstimate {
  std::array<double, 3> force{};   // ground on foot, sole frame (z up out of the sole), N
  std::array<double, 3> torque{};  // about the sole centre, sole frame, N m
  bool contact = false;            // over the contact thresholds, confirmed over a few ticks
  // The sole's measured motion (from q, v through the model): orientation (w, x, y, z) and
  // angular velocity, world frame; how a landing foot turns tells an edge from a flat contact.
  std::array<double, 4> sole_quat{1, 0, 0, 0};
  std::array<double, 3> sole_ang_vel{};
  // The centre of pressure: where on the sole (x, y from its centre, sole frame) the ground's
  // force acts, kept inside the sole's footprint; meaningful only while cop_valid (F_z over the
  // contact force threshold).
  std::array<double, 2> cop{};
  // How far it lies inside the footprint's low (back, right) and high (front, left) border in x, y
  // (m, ≤ 0 on or beyond it; 0 without a centre of pressure).
  std::array<double, 2> cop_gap_lo{}, cop_gap_hi{};
  bool cop_valid = false;
  // ... inside the border on `side` (−1 low, +1 high) of `axis` (0 x, 1 y).
  double cop_gap(int axis, int side) const { return side < 0 ? cop_gap_lo[axis] : cop_gap_hi[axis]; }
  // ... inside the nearest border.
  double cop_inside() const {
    return std::min(std::min(cop_gap_lo[0], cop_gap_lo[1]), std::min(cop_gap_hi[0], cop_gap_hi[1]));
  }
};

struct ContactWrenches {
  bool valid = false;  // false before the first estimate
  std::array<FootContactEstimate, 2> foot{};
};

}  // namespace wbc

template <>
struct wbc::PortTraits<wbc::ContactWrenches> {
  static constexpr const char* name = "ContactWrenches";
  static void columns(const wbc::ContactWrenches&, std::vector<std::string>& c) {
    for (const char* f : {"left", "right"})
      for (const char* n : {"_fx", "_fy", "_fz", "_tx", "_ty", "_tz", "_contact"}) c.push_back(std::string(f) + n);
  }
  static void write(const wbc::ContactWrenches& w, double* o) {
    for (const auto& f : w.foot) {
      for (double v : f.force) *o++ = v;
      for (double v : f.torque) *o++ = v;
      *o++ = f.contact ? 1.0 : 0.0;
    }
  }
};
