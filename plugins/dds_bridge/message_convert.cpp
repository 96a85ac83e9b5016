#include "message_convert.hpp"

#include <cmath>

namespace wbc::dds {

const char* to_string(SampleCheck c) {
  switch (c) {
    case SampleCheck::Ok: return "ok";
    case SampleCheck::WrongJointCount: return "wrong joint count";
    case SampleCheck::NotFinite: return "not finite";
  }
  return "?";
}

namespace {

template <class It>
bool finite(It b, It e) {
  for (; b != e; ++b)
    if (!std::isfinite(*b)) return false;
  return true;
}

bool joint_count_ok(size_t n, int expected) {
  return n <= static_cast<size_t>(kMaxJoints) && (expected < 0 || n == static_cast<size_t>(expected));
}

void copy_joints(const std::array<double, kMaxJoints>& a, int nj, std::vector<double>& v) {
  v.resize(nj);
  for (int j = 0; j < nj; ++j) v[j] = a[j];
}

}  // namespace

void to_message(const RobotState& s, msg::RobotState& m) {
  m.step(s.step);
  m.time(s.time);
  auto& p = m.base_pose();
  p.position().v(s.base_pos);
  p.orientation().w(s.base_quat[0]);
  p.orientation().x(s.base_quat[1]);
  p.orientation().y(s.base_quat[2]);
  p.orientation().z(s.base_quat[3]);
  m.base_twist().linear().v(s.base_linvel);
  m.base_twist().angular().v(s.base_angvel);
  copy_joints(s.q, s.nj, m.q());
  copy_joints(s.qd, s.nj, m.qd());
  copy_joints(s.tau, s.nj, m.tau());
  for (int k = 0; k < 2; ++k) {
    m.foot_wrench()[k].force().v(s.foot_wrench[k].force);
    m.foot_wrench()[k].torque().v(s.foot_wrench[k].torque);
    m.foot_contact()[k] = s.foot_contact[k];
    m.ground_wrench()[k].force().v(s.ground_wrench[k].force);
    m.ground_wrench()[k].torque().v(s.ground_wrench[k].torque);
  }
}

SampleCheck from_message(const msg::RobotState& m, int expected_nj, RobotState& out) {
  const size_t n = m.q().size();
  if (!joint_count_ok(n, expected_nj) || m.qd().size() != n || m.tau().size() != n) return SampleCheck::WrongJointCount;
  const auto& p = m.base_pose();
  const auto& o = p.orientation();
  const double quat[4] = {o.w(), o.x(), o.y(), o.z()};
  bool ok = std::isfinite(m.time()) && finite(p.position().v().begin(), p.position().v().end()) &&
            finite(quat, quat + 4) && finite(m.base_twist().linear().v().begin(), m.base_twist().linear().v().end()) &&
            finite(m.base_twist().angular().v().begin(), m.base_twist().angular().v().end()) &&
            finite(m.q().begin(), m.q().end()) && finite(m.qd().begin(), m.qd().end()) &&
            finite(m.tau().begin(), m.tau().end());
  for (const auto& w : m.foot_wrench())
    ok = ok && finite(w.force().v().begin(), w.force().v().end()) && finite(w.torque().v().begin(), w.torque().v().end());
  for (const auto& w : m.ground_wrench())
    ok = ok && finite(w.force().v().begin(), w.force().v().end()) && finite(w.torque().v().begin(), w.torque().v().end());
  if (!ok) return SampleCheck::NotFinite;
  out.step = m.step();
  out.time = m.time();
  out.base_pos = p.position().v();
  out.base_quat = {o.w(), o.x(), o.y(), o.z()};
  out.base_linvel = m.base_twist().linear().v();
  out.base_angvel = m.base_twist().angular().v();
  out.nj = static_cast<int>(n);
  for (size_t j = 0; j < n; ++j) {
    out.q[j] = m.q()[j];
    out.qd[j] = m.qd()[j];
    out.tau[j] = m.tau()[j];
  }
  for (int k = 0; k < 2; ++k) {
    out.foot_wrench[k].force = m.foot_wrench()[k].force().v();
    out.foot_wrench[k].torque = m.foot_wrench()[k].torque().v();
    out.foot_contact[k] = m.foot_contact()[k];
    out.ground_wrench[k].force = m.ground_wrench()[k].force().v();
    out.ground_wrench[k].torque = m.ground_wrench()[k].torque().v();
  }
  return SampleCheck::Ok;
}

void to_message(const JointCommand& c, msg::JointCommand& m) {
  m.step(c.step);
  copy_joints(c.tau, c.nj, m.tau());
}

SampleCheck from_message(const msg::JointCommand& m, int expected_nj, JointCommand& out) {
  const size_t n = m.tau().size();
  if (!joint_count_ok(n, expected_nj)) return SampleCheck::WrongJointCount;
  if (!finite(m.tau().begin(), m.tau().end())) return SampleCheck::NotFinite;
  out.step = m.step();
  out.nj = static_cast<int>(n);
  for (size_t j = 0; j < n; ++j) out.tau[j] = m.tau()[j];
  return SampleCheck::Ok;
}

}  // namespace wbc::dds
