#include "contact_estimator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "wbc/error.hpp"

namespace wbc::plugins {

void ContactEstimator::declare(Interface& io) {
  io.doc("Ground contact wrench of each foot: the ankle F/T minus the foot's own gravity and inertia");
  io.input("state", state_).doc("q, v and the F/T wrenches");
  io.output("contact", out_).doc("per foot: ground wrench at the sole centre (sole frame), contact flag");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml");
  io.param("force_threshold", force_threshold_, 10.0).unit("N").range(0, 1e4).doc("contact when F_z exceeds it");
  io.param("torque_threshold", torque_threshold_, 3.0).unit("N m").range(0, 1e3)
      .doc("contact when |τ_x| or |τ_y| at the sole exceeds it");
  io.param("confirm_ticks", confirm_ticks_, 2).range(1, 50)
      .doc("consecutive ticks over (under) the thresholds that make (end) a contact");
}

void ContactEstimator::configure() {
  model_ = build_model(load_robot_parameter(robot_file_));
  data_ = std::make_unique<Data>(model_);
  q_.setZero(model_.nq);
  v_.setZero(model_.nv);
  const RobotDescription& r = model_.description;
  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = r.feet[k];
    Foot& foot = feet_[k];
    foot.mass = r.bodies[f.body].mass;
    foot.inertia = r.bodies[f.body].inertia;
    foot.com = FrameRef{f.body, r.bodies[f.body].com, Eigen::Matrix3d::Identity()};
    foot.ft = model_.frame(r.sites[f.ft_site].name);
    foot.sole = model_.frame(r.sites[f.sole_site].name);
    if (foot.ft.body != f.body || foot.sole.body != f.body)
      throw ParamError("robot", "the F/T and sole sites of foot '" + f.side + "' must be on the foot body");
    Eigen::Vector2d mid, half;
    sole_footprint(r, k, mid, half);
    foot.sole_lo = mid - half;
    foot.sole_hi = mid + half;
  }
  have_last_ = false;
  out_->valid = false;
}

void ContactEstimator::update(const Tick& tick) {
  const RobotState& s = *state_;
  state_to_configuration(model_.description, s, q_, &v_);
  forward_velocities(model_, *data_, q_, v_);  // the foot's velocities are all it needs
  const Model& m = model_;
  const Data& d = *data_;
  ContactWrenches& out = *out_;
  for (int k = 0; k < 2; ++k) {
    Foot& f = feet_[k];
    const Vector6d vel = frame_velocity(m, d, f.com);
    const Eigen::Vector3d vc = vel.head<3>(), w = vel.tail<3>();
    Eigen::Vector3d ac = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
    if (have_last_) {
      ac = (vc - f.last_vel) / tick.dt;
      alpha = (w - f.last_omega) / tick.dt;
    }
    f.last_vel = vc;
    f.last_omega = w;
    const Eigen::Matrix3d Rs = frame_rotation(m, d, f.ft), Rb = frame_rotation(m, d, f.com);
    const Eigen::Matrix3d Rsole = frame_rotation(m, d, f.sole);
    const Eigen::Vector3d ps = frame_position(m, d, f.ft), pc = frame_position(m, d, f.com);
    const Eigen::Vector3d psole = frame_position(m, d, f.sole);
    const Eigen::Vector3d inertial = f.mass * (ac - m.gravity);
    const Eigen::Matrix3d Iw = Rb * f.inertia * Rb.transpose();
    const Eigen::Vector3d F = Rs * Eigen::Vector3d(s.foot_wrench[k].force.data()) + inertial;
    const Eigen::Vector3d Ts = Rs * Eigen::Vector3d(s.foot_wrench[k].torque.data()) + (pc - ps).cross(inertial) +
                               Iw * alpha + w.cross(Iw * w);
    const Eigen::Vector3d T = Ts + (ps - psole).cross(F);  // about the sole centre
    const Eigen::Vector3d Fl = Rsole.transpose() * F, Tl = Rsole.transpose() * T;
    FootContactEstimate& e = out.foot[k];
    for (int i = 0; i < 3; ++i) {
      e.force[i] = Fl[i];
      e.torque[i] = Tl[i];
      e.sole_ang_vel[i] = w[i];  // one rigid body: the sole turns with the foot's CoM frame
    }
    const Eigen::Quaterniond qs(Rsole);
    e.sole_quat = {qs.w(), qs.x(), qs.y(), qs.z()};
    e.cop_valid = Fl.z() > force_threshold_;
    if (e.cop_valid) {
      const Eigen::Vector2d cop = Eigen::Vector2d(-Tl.y(), Tl.x()) / Fl.z();
      e.cop[0] = std::clamp(cop.x(), f.sole_lo.x(), f.sole_hi.x());
      e.cop[1] = std::clamp(cop.y(), f.sole_lo.y(), f.sole_hi.y());
      for (int i = 0; i < 2; ++i) {
        e.cop_gap_lo[i] = cop[i] - f.sole_lo[i];
        e.cop_gap_hi[i] = f.sole_hi[i] - cop[i];
      }
    } else {
      e.cop_gap_lo = e.cop_gap_hi = {0, 0};
    }
    const bool over = Fl.z() > force_threshold_ || std::fabs(Tl.x()) > torque_threshold_ ||
                      std::fabs(Tl.y()) > torque_threshold_;
    f.over = over ? f.over + 1 : 0;
    f.under = over ? 0 : f.under + 1;
    if (!e.contact && f.over >= confirm_ticks_) e.contact = true;
    if (e.contact && f.under >= confirm_ticks_) e.contact = false;
  }
  have_last_ = true;
  out.valid = true;
}

}  // namespace wbc::plugins
