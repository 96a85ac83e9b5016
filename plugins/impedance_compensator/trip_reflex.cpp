#include "trip_reflex.hpp"

#include <algorithm>
#include <cmath>

namespace wbc {

void TripReflex::configure(const TripReflexParams& p) {
  p_ = p;
  rise_ = Quintic::make(0, 0, 0, p_.lift, 0, 0, p_.time);
}

void TripReflex::reset() {
  started_ = armed_ = tripped_ = released_ = false;
  phase_rate_ = 0;
}

void TripReflex::update(double time, double dt, const SwingFootReference& plan, bool contact, double detect_after,
                        SwingFootReference& out) {
  if (p_.lift <= 0) return;
  if (!started_) {
    started_ = true;
    z0_ = plan.pos[2];
    last_phase_ = plan.phase;
  }
  if (plan.phase > last_phase_) phase_rate_ = (plan.phase - last_phase_) / dt;
  last_phase_ = plan.phase;
  if (!tripped_) {
    // Armed once the foot is free, kArmHeight up: a trip is a contact that begins after that, not
    // one the foot carried from its lift-off.
    armed_ = armed_ || (!contact && plan.pos[2] >= z0_ + kArmHeight);
    if (!(armed_ && contact && plan.phase < detect_after && phase_rate_ > 0)) return;
    // A trip. x, y are held a little back from where the foot met the obstacle, against the way it
    // was going; the lift rises over `time` and fades over the descent (after the rise, wherever
    // the trip happened).
    tripped_ = true;
    t_trip_ = time;
    const double vx = plan.vel[0], vy = plan.vel[1], v = std::hypot(vx, vy);
    hold_[0] = plan.pos[0] - (v > 0 ? kBackOff * vx / v : 0.0);
    hold_[1] = plan.pos[1] - (v > 0 ? kBackOff * vy / v : 0.0);
    const double swing_time = 1 / phase_rate_;  // s per unit of swing phase
    t_fade_ = std::max(time + (kFadeStart - plan.phase) * swing_time, time + p_.time);
    const double t_end = std::max(time + (kFadeEnd - plan.phase) * swing_time, t_fade_ + p_.time);
    fade_time_ = t_end - t_fade_;
    fade_ = Quintic::make(p_.lift, 0, 0, 0, 0, 0, fade_time_);
  }
  // Times from the trip compared to half a tick, so that a hold of `time` is that many ticks.
  const double t = time - t_trip_, rising = p_.time - 0.5 * dt;
  // Held while rising, and on while the foot still touches what it met (until the fade).
  if (!released_ && !(t < rising || (contact && plan.phase < kFadeStart))) {
    released_ = true;
    t_release_ = time;
    for (int i = 0; i < 2; ++i)  // offset hold − plan, its rate and acceleration, to 0
      catch_[i] = Quintic::make(hold_[i] - plan.pos[i], -plan.vel[i], -plan.acc[i], 0, 0, 0, p_.catch_up);
  }
  double z, vz, az;
  if (t < rising) rise_.eval(t, z, vz, az);
  else if (time < t_fade_) z = p_.lift, vz = az = 0;
  else if (time - t_fade_ < fade_time_ - 0.5 * dt) fade_.eval(time - t_fade_, z, vz, az);
  else z = vz = az = 0;
  out.pos[2] += z;
  out.vel[2] += vz;
  out.acc[2] += az;
  if (!released_) {
    for (int i = 0; i < 2; ++i) {
      out.pos[i] = hold_[i];
      out.vel[i] = out.acc[i] = 0;
    }
    return;
  }
  const double tc = time - t_release_;
  if (tc >= p_.catch_up - 0.5 * dt) return;
  for (int i = 0; i < 2; ++i) {
    double o, vo, ao;
    catch_[i].eval(tc, o, vo, ao);
    out.pos[i] += o;
    out.vel[i] += vo;
    out.acc[i] += ao;
  }
}

}  // namespace wbc
