#include "impedance_compensator.hpp"

#include <Eigen/Geometry>
#include <cmath>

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
  io.param("hold", hold_, false).doc("a swing foot in contact becomes a support foot (output task_support)");
  io.param("hold_force", hold_force_, 40.0).unit("N").range(0, 1e4)
      .doc("normal force the task set keeps on a held foot until the plan puts it down");
  io.param("hold_cop", hold_cop_, {1.0, 1.0}).unit("m")
      .doc("a foot is held once its centre of pressure is within ±x, ±y of the sole centre (flat on the ground; default 1,1: at once)");
  io.param("detect_after", detect_after_, 0.5).range(0, 1).doc("fraction of the swing before contact checks start");
}

void ImpedanceCompensator::configure() {
  if (hold_cop_.size() != 2 || !(hold_cop_[0] >= 0) || !(hold_cop_[1] >= 0))
    throw ParamError("hold_cop", "expects 2 non-negative numbers x,y (m)");
  filter_[0].configure(m_z_, b_z_, k_z_, period());
  filter_[1].configure(m_rot_, b_rot_, k_rot_, period());
  filter_[2].configure(m_rot_, b_rot_, k_rot_, period());
}

void ImpedanceCompensator::update(const Tick&) {
  const SwingFootReference& plan = *plan_;
  SwingFootReference& out = *out_;
  out = plan;
  *support_out_ = *support_;
  const int k = plan.foot;
  const bool swinging = k >= 0 && k < 2 && !(support_->valid && support_->in_support[k]);
  if (!swinging || k != swing_foot_) {
    // In support (or a new swing): the modification resets to the plan.
    for (auto& f : filter_) f.reset();
    engaged_ = false;
    held_ = false;
    swing_foot_ = swinging ? k : -1;
  }
  if (!swinging) return;

  // λ: the ground's wrench on the foot in its contact frame, torques about the sole centre.
  const FootContactEstimate& c = contact_->foot[k];
  const double lambda[3] = {c.force[2], c.torque[0], c.torque[1]};
  if (!engaged_ && plan.phase >= detect_after_ && contact_->valid && c.contact) {
    engaged_ = true;
    ++contacts_detected_;
  }
  // Held once flat on the ground: the centre of pressure well inside the sole (an edge contact
  // first turns the foot onto the surface through the roll and pitch impedance).
  const bool flat = c.force[2] > 0 && std::fabs(c.torque[1]) <= hold_cop_[0] * c.force[2] &&
                    std::fabs(c.torque[0]) <= hold_cop_[1] * c.force[2];
  if (engaged_ && hold_ && flat) held_ = true;
  if (held_) {
    support_out_->in_support[k] = true;
    support_out_->phase = SupportPhase::Double;
    support_out_->min_force[k] = hold_force_;
  }
  if (!engaged_) return;  // no contact in swing: the plan goes in unchanged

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
  const Eigen::Quaterniond qm(Rd * Eigen::AngleAxisd(delta[1], Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(delta[2], Eigen::Vector3d::UnitY()));
  out.quat = {qm.w(), qm.x(), qm.y(), qm.z()};
  const Eigen::Vector3d w_add = Rd * Eigen::Vector3d(rate[1], rate[2], 0);
  const Eigen::Vector3d a_add = Rd * Eigen::Vector3d(acc[1], acc[2], 0);
  for (int i = 0; i < 3; ++i) {
    out.ang_vel[i] += w_add[i];
    out.ang_acc[i] += a_add[i];
  }
}

void ImpedanceCompensator::summarize(Summary& s) const {
  s.set("impedance_contacts_detected", contacts_detected_);
}

}  // namespace wbc::plugins
