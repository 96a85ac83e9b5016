#include "simulator.hpp"

#include <dlfcn.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "wbc/data_path.hpp"
#include "wbc/error.hpp"

namespace wbc::sim {

namespace {

// The directory of this plugin: backends live next to it.
std::string plugin_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&plugin_dir), &info) && info.dli_fname)
    return std::filesystem::path(info.dli_fname).parent_path().string();
  return ".";
}

}  // namespace

Simulator::~Simulator() = default;

void Simulator::declare(Interface& io) {
  io.doc("Physics simulation of the robot in a scene (MuJoCo or Bullet backend)");
  io.plant();
  io.input("command", command_).optional().doc("joint torques; unconnected: zero torque");
  io.output("state", state_).doc("base pose and twist, joints, F/T wrenches, contacts");
  io.param("backend", backend_name_, "mujoco").choices({"mujoco", "bullet"}).doc("physics engine");
  io.param("robot", robot_file_, "configs/robots/humanoid28.xml").doc("robot MJCF");
  io.param("scene", scene_file_, "configs/scenes/flat.xml").doc("scene file (ground + boxes)");
  io.param_family("scene.", scene_overrides_)
      .doc("scene.BOX.ATTR: height, x, y, size_x, size_y, tilt_x_deg, tilt_y_deg of a named box");
  io.param("timestep", timestep_, 0.0005).unit("s").range(1e-5, 0.01)
      .doc("physics step; must divide the component's period");
  io.param("friction", friction_, 1.0).range(0.0, 10.0).doc("ground and obstacle friction coefficient");
  io.param("push.force", push_force_, {0, 0, 0}).unit("N").doc("fx,fy,fz on the pelvis");
  io.param("push.start", push_start_, 1.0).unit("s").min(0).doc("push start time");
  io.param("push.duration", push_duration_, 0.0).unit("s").min(0).doc("push duration (0: none)");
  io.param("fall.height_ratio", fall_height_ratio_, 0.5).range(0, 1)
      .doc("fall when the pelvis is below this fraction of its initial height");
  io.param("fall.tilt_deg", fall_tilt_deg_, 45.0).unit("deg").range(0, 180)
      .doc("fall when the pelvis tilts more than this from upright");
  io.param("stop_on_fall", stop_on_fall_, true).doc("end the run when the robot falls");
  io.param("ft_noise", ft_noise_, {0, 0}).doc("F/T noise: Gaussian σ of every force (N) and torque (N m) axis, \"σf,στ\"");
  io.param("ft_bias", ft_bias_, {0, 0}).doc("F/T bias: constant offset of every force (N) and torque (N m) axis, \"f,τ\"");
  io.param("seed", seed_, 0).min(0).doc("seed of the F/T noise");
}

void Simulator::configure() {
  if (push_force_.size() != 3) throw ParamError("push.force", "expects 3 numbers fx,fy,fz");
  for (auto [name, v] : {std::pair{"ft_noise", &ft_noise_}, std::pair{"ft_bias", &ft_bias_}}) {
    if (v->size() != 2) throw ParamError(name, "expects 2 numbers: force (N), torque (N m)");
    for (double x : *v)
      if (!std::isfinite(x) || std::fabs(x) > 1e4) throw ParamError(name, "values must be finite, |x| <= 1e4");
  }
  if (ft_noise_[0] < 0 || ft_noise_[1] < 0) throw ParamError("ft_noise", "a standard deviation cannot be negative");
  rng_.seed(static_cast<std::uint64_t>(seed_));
  gauss_.reset();
  const double ratio = period() / timestep_;
  substeps_ = static_cast<int>(std::lround(ratio));
  if (substeps_ < 1 || std::fabs(ratio - substeps_) > 1e-9 * ratio)
    throw ParamError("timestep", "timestep " + Summary::number(timestep_) +
                                     " s does not divide the component period " +
                                     Summary::number(period()) + " s");
  robot_ = load_robot_parameter(robot_file_);
  scene_ = load_scene_parameter(scene_file_, scene_overrides_);
  nj_ = static_cast<int>(robot_.joints.size());
  if (nj_ > kMaxJoints) throw ParamError("robot", "more than " + std::to_string(kMaxJoints) + " joints");

  try {
    backend_ = open_sim_backend(plugin_dir(), backend_name_);  // backends sit next to this plugin
  } catch (const std::runtime_error& e) {
    throw ParamError("backend", e.what());
  }
  backend_->load(robot_, scene_, SimSettings{timestep_, friction_});

  q_ = robot_.q_stand;
  v_ = Eigen::VectorXd::Zero(robot_.nv);
  backend_->set_state(q_, v_);
  tau_limit_.resize(nj_);
  for (int j = 0; j < nj_; ++j) tau_limit_[j] = robot_.joints[j].effort_limit;
  initial_height_ = q_[2];
  state_->nj = nj_;
  publish(0, 0.0);
}

void Simulator::publish(std::uint64_t step, double time, bool averaged) {
  RobotState& s = *state_;
  backend_->read(q_, v_, s.foot_wrench, s.foot_contact);
  if (averaged) {  // the tick's F/T and ground wrenches: means over its substeps
    s.foot_wrench = ft_mean_;
    s.ground_wrench = ground_mean_;
  } else {
    backend_->read_ground_wrench(s.ground_wrench);
  }
  if (ft_noise_[0] > 0 || ft_noise_[1] > 0 || ft_bias_[0] != 0 || ft_bias_[1] != 0)
    for (auto& w : s.foot_wrench)
      for (int i = 0; i < 3; ++i) {
        w.force[i] += ft_bias_[0] + (ft_noise_[0] > 0 ? ft_noise_[0] * gauss_(rng_) : 0.0);
        w.torque[i] += ft_bias_[1] + (ft_noise_[1] > 0 ? ft_noise_[1] * gauss_(rng_) : 0.0);
      }
  s.step = step;
  s.time = time;  // the tick's time, exact (the backend's clock accumulates rounding)
  for (int i = 0; i < 3; ++i) {
    s.base_pos[i] = q_[i];
    s.base_linvel[i] = v_[i];
    s.base_angvel[i] = v_[3 + i];
  }
  for (int i = 0; i < 4; ++i) s.base_quat[i] = q_[3 + i];
  for (int j = 0; j < nj_; ++j) {
    const JointDesc& jd = robot_.joints[j];
    s.q[j] = q_[jd.qadr];
    s.qd[j] = v_[jd.vadr];
    s.tau[j] = tau_[j];
  }
}

void Simulator::update(const Tick& tick) {
  if (tick.index > 0) {
    // The command of the previous tick; a malformed one (wrong size, NaN) is rejected and the
    // joints get zero torque (they keep their damping) for this tick.
    const JointCommand& c = *command_;
    bool ok = command_.connected() && c.nj == nj_;
    for (int j = 0; ok && j < nj_; ++j) ok = std::isfinite(c.tau[j]);
    if (command_.connected() && !ok) ++rejected_commands_;
    for (int j = 0; j < nj_; ++j)
      tau_[j] = ok ? std::clamp(c.tau[j], -tau_limit_[j], tau_limit_[j]) : 0.0;
    for (int k = 0; k < substeps_; ++k) {
      // Exact substep time (the backend's clock accumulates rounding over long runs).
      const double t = static_cast<double>(tick.index - 1) * period() + k * timestep_;
      Eigen::Vector3d push = Eigen::Vector3d::Zero();
      if (push_duration_ > 0 && t >= push_start_ - 1e-12 && t < push_start_ + push_duration_ - 1e-12)
        push << push_force_[0], push_force_[1], push_force_[2];
      backend_->step(tau_.data(), push);
      // A sensor sampled at the control rate sees the mean over its sample period (its
      // anti-aliasing), which is also what the velocity change over the tick integrates.
      backend_->read(q_, v_, ft_sub_, contact_sub_);
      // A diverged integration: a non-finite state, or a base faster than any robot moves (Bullet
      // clamps a blow-up at ~1,000 m/s rather than going non-finite).
      if (!q_.allFinite() || !v_.allFinite())
        throw RunError("simulator (" + backend_name_ + "): the state is not finite at t = " + Summary::number(t + timestep_) +
                       " s: the physics diverged");
      if (v_.head<3>().norm() > kDivergedSpeed)
        throw RunError("simulator (" + backend_name_ + "): the base moves at " + Summary::number(v_.head<3>().norm()) +
                       " m/s at t = " + Summary::number(t + timestep_) + " s: the physics diverged");
      backend_->read_ground_wrench(ground_sub_);
      if (k == 0) ft_mean_ = ground_mean_ = {};
      const double w = 1.0 / substeps_;
      for (int f = 0; f < 2; ++f)
        for (int i = 0; i < 3; ++i) {
          ft_mean_[f].force[i] += w * ft_sub_[f].force[i];
          ft_mean_[f].torque[i] += w * ft_sub_[f].torque[i];
          ground_mean_[f].force[i] += w * ground_sub_[f].force[i];
          ground_mean_[f].torque[i] += w * ground_sub_[f].torque[i];
        }
    }
  }
  publish(tick.index, tick.time, tick.index > 0);

  const RobotState& s = *state_;
  for (int k = 0; k < 2; ++k) peak_fz_[k] = std::max(peak_fz_[k], s.foot_wrench[k].force[2]);
  const Eigen::Quaterniond quat(s.base_quat[0], s.base_quat[1], s.base_quat[2], s.base_quat[3]);
  const double up = quat.normalized().toRotationMatrix()(2, 2);
  const double tilt = std::acos(std::clamp(up, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  max_tilt_deg_ = std::max(max_tilt_deg_, tilt);
  if (!fell_) {
    const char* body = backend_->body_in_contact();
    if (s.base_pos[2] < fall_height_ratio_ * initial_height_) fall_cause_ = "pelvis too low";
    else if (tilt > fall_tilt_deg_) fall_cause_ = "pelvis tilted";
    else if (body) {
      fall_cause_ = "a body other than a foot touches the ground";
      fall_body_ = body;
    }
    if (*fall_cause_) {
      fell_ = true;
      fall_time_ = s.time;
      if (stop_on_fall_) tick.request_stop("fell");
    }
  }
}

void Simulator::prepare_next_update() { backend_->prepare_step(); }

void Simulator::summarize(Summary& s) const {
  s.set("backend", backend_name_);
  s.set("fell", fell_);
  s.set("fall_time_s", fell_ ? std::optional<double>(fall_time_) : std::nullopt);
  if (fell_) s.set("fall_cause", fall_cause_);
  if (fell_ && *fall_body_) s.set("fall_body", fall_body_);  // which one
  s.set("max_base_tilt_deg", max_tilt_deg_);
  s.set("robot_weight_n", robot_.total_mass * -robot_.gravity.z());
  s.set("peak_foot_force_z_n", std::vector<std::pair<std::string, double>>{{"left", peak_fz_[0]},
                                                                           {"right", peak_fz_[1]}});
  s.set("base_final_pos", std::vector<double>{state_->base_pos[0], state_->base_pos[1], state_->base_pos[2]});
  s.set("base_final_yaw_deg", quat_yaw(state_->base_quat) * 180.0 / M_PI);  // the pelvis's heading
  s.set("sim_substeps", substeps_);
  s.set("rejected_commands", rejected_commands_);
  // The world as simulated (the scene after its sim.scene.* overrides), so that a log directory
  // can be replayed by itself (wbc_render).
  std::string w = "{\"robot\": " + Summary::quote(std::filesystem::absolute(robot_.file).string()) +
                  ", \"timestep\": " + Summary::number(timestep_) + ", \"friction\": " + Summary::number(friction_) +
                  ", \"ground_z\": " + Summary::number(scene_.ground_z) + ", \"boxes\": [";
  for (size_t i = 0; i < scene_.boxes.size(); ++i) {
    const SceneBox& b = scene_.boxes[i];
    w += (i ? ", " : "") + std::string("{\"name\": ") + Summary::quote(b.name);
    const std::pair<const char*, double> attrs[] = {{"x", b.x}, {"y", b.y}, {"height", b.height}, {"size_x", b.size_x},
                                                    {"size_y", b.size_y}, {"tilt_x_deg", b.tilt_x_deg},
                                                    {"tilt_y_deg", b.tilt_y_deg}};
    for (const auto& [key, v] : attrs) w += std::string(", \"") + key + "\": " + Summary::number(v);
    w += "}";
  }
  s.set_json("world", w + "]}");
}

}  // namespace wbc::sim
