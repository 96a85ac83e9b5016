#include "mujoco_backend.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "friction_reference.hpp"
#include "mujoco_world.hpp"
#include "wbc/error.hpp"

namespace wbc {

MujocoBackend::~MujocoBackend() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

namespace {
// MuJoCo's default handlers write MUJOCO_LOG.TXT into the working directory, and its error handler
// waits for a key press: one line on stderr instead (an error is fatal to MuJoCo: exit 1).
extern "C" void mujoco_warning(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }
extern "C" void mujoco_error(const char* msg) {
  std::fprintf(stderr, "wbc_host: MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(1);
}
}  // namespace

void MujocoBackend::load(const RobotDescription& robot, const Scene& scene, const SimSettings& s) {
  mju_user_warning = mujoco_warning;
  mju_user_error = mujoco_error;
  m_ = load_mujoco_world(robot, scene, s.timestep, s.friction);
  friction_timeconst_ = friction_time_constant(m_, robot.file);
  d_ = mj_makeData(m_);
  if (m_->nq != robot.nq || m_->nv != robot.nv)
    throw RunError("MuJoCo world and robot description disagree on nq/nv");

  nj_ = static_cast<int>(robot.joints.size());
  actuator_of_joint_.assign(nj_, -1);
  for (int a = 0; a < m_->nu; ++a) {
    const char* jn = mj_id2name(m_, mjOBJ_JOINT, m_->actuator_trnid[2 * a]);
    int j = robot.joint_id(jn ? jn : "");
    if (j >= 0) actuator_of_joint_[j] = a;
  }
  for (int k = 0; k < 2; ++k) {
    const FootDesc& f = robot.feet[k];
    foot_body_[k] = mj_name2id(m_, mjOBJ_BODY, robot.bodies[f.body].name.c_str());
    int site = mj_name2id(m_, mjOBJ_SITE, robot.sites[f.ft_site].name.c_str());
    sole_site_[k] = mj_name2id(m_, mjOBJ_SITE, robot.sites[f.sole_site].name.c_str());
    for (int n = 0; n < m_->nsensor; ++n) {
      if (m_->sensor_objtype[n] != mjOBJ_SITE || m_->sensor_objid[n] != site) continue;
      if (m_->sensor_type[n] == mjSENS_FORCE) force_adr_[k] = m_->sensor_adr[n];
      if (m_->sensor_type[n] == mjSENS_TORQUE) torque_adr_[k] = m_->sensor_adr[n];
    }
  }
  is_world_geom_.assign(m_->ngeom, 0);
  for (int g = 0; g < m_->ngeom; ++g) is_world_geom_[g] = m_->geom_bodyid[g] == 0;
  // MuJoCo takes the larger friction of the two geoms in contact; with the robot's geoms at
  // sim.friction too, every contact has exactly sim.friction (also below the robot file's 1).
  for (int g = 0; g < m_->ngeom; ++g)
    if (!is_world_geom_[g]) m_->geom_friction[3 * g] = s.friction;
}

void MujocoBackend::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  mj_resetData(m_, d_);
  mju_copy(d_->qpos, q.data(), m_->nq);
  mju_copy(d_->qvel, v.data(), m_->nv);
  mj_forward(m_, d_);
  prepared_ = false;
}

// mj_step1 + mj_step2 is mj_step for the Euler integrator, split where the controls enter; the
// step is always made of the two halves, prepared ahead or not, so both ways give the same bits.
// (RK4 has no split: mj_step2 would integrate with Euler; such a model steps whole.)
void MujocoBackend::prepare_step() {
  if (prepared_ || m_->opt.integrator == mjINT_RK4) return;
  mj_step1(m_, d_);
  prepared_ = true;
}

void MujocoBackend::step(const double* tau, const Eigen::Vector3d& base_force) {
  const bool split = m_->opt.integrator != mjINT_RK4;
  const double t = d_->time;
  if (split && !prepared_) mj_step1(m_, d_);
  prepared_ = false;
  for (int j = 0; j < nj_; ++j) d_->ctrl[actuator_of_joint_[j]] = tau[j];
  mju_copy3(d_->xfrc_applied + 6 * base_body_, base_force.data());
  if (split) {
    if (friction_timeconst_ > 0) apply_friction_time_constant(m_, d_, friction_timeconst_);
    mj_step2(m_, d_);
  } else {
    mj_step(m_, d_);
  }
  // MuJoCo meets a non-finite or huge acceleration, position or velocity by resetting the state to
  // the model's and going on, with a warning: the run would continue from the initial pose. That
  // is a simulator instability, and the end of the run.
  for (const int w : {mjWARN_BADQACC, mjWARN_BADQPOS, mjWARN_BADQVEL})
    if (d_->warning[w].number > 0) {
      char when[32];
      std::snprintf(when, sizeof when, "%.4g", t);
      throw RunError(std::string("MuJoCo: the simulation became unstable at t = ") + when + " s (" +
                     (w == mjWARN_BADQACC ? "acceleration" : w == mjWARN_BADQPOS ? "position" : "velocity") +
                     " not finite or huge at DOF " + std::to_string(d_->warning[w].lastinfo) + ")");
    }
}

void MujocoBackend::read(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v,
                         std::array<Wrench, 2>& ft, std::array<bool, 2>& foot_contact) const {
  q = Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq);
  v = Eigen::Map<const Eigen::VectorXd>(d_->qvel, m_->nv);
  // MuJoCo's force/torque sensors give the interaction of the foot (child) with the leg (parent)
  // as the force the parent exerts on the child; the foot's push on the leg is its negative.
  // Note: sensors are evaluated at the start of the last physics step (one timestep old).
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) {
      ft[k].force[i] = -d_->sensordata[force_adr_[k] + i];
      ft[k].torque[i] = -d_->sensordata[torque_adr_[k] + i];
    }
  foot_contact = {false, false};
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    if (con.dist > 0) continue;
    for (int k = 0; k < 2; ++k) {
      int b1 = m_->geom_bodyid[con.geom1], b2 = m_->geom_bodyid[con.geom2];
      if ((b1 == foot_body_[k] && is_world_geom_[con.geom2]) || (b2 == foot_body_[k] && is_world_geom_[con.geom1]))
        foot_contact[k] = true;
    }
  }
}

void MujocoBackend::read_ground_wrench(std::array<Wrench, 2>& w) const {
  Eigen::Vector3d F[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d T[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    if (con.efc_address < 0) continue;  // excluded or inactive: no force
    const int b1 = m_->geom_bodyid[con.geom1], b2 = m_->geom_bodyid[con.geom2];
    for (int k = 0; k < 2; ++k) {
      const bool on2 = b2 == foot_body_[k] && is_world_geom_[con.geom1];
      const bool on1 = b1 == foot_body_[k] && is_world_geom_[con.geom2];
      if (!on1 && !on2) continue;
      mjtNum f6[6];
      mj_contactForce(m_, d_, c, f6);
      // The contact frame's rows are the normal (from geom1 to geom2) and two tangents; the
      // force in it is the one geom1 exerts on geom2.
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(con.frame);
      Eigen::Vector3d fw = frame.transpose() * Eigen::Vector3d(f6[0], f6[1], f6[2]);
      if (on1) fw = -fw;
      const Eigen::Vector3d sole(d_->site_xpos + 3 * sole_site_[k]);
      F[k] += fw;
      T[k] += (Eigen::Vector3d(con.pos) - sole).cross(fw);
    }
  }
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) {
      w[k].force[i] = F[k][i];
      w[k].torque[i] = T[k][i];
    }
}

const char* MujocoBackend::body_in_contact() const {
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    if (con.dist > 0) continue;
    int robot_geom = is_world_geom_[con.geom1] ? con.geom2 : is_world_geom_[con.geom2] ? con.geom1 : -1;
    if (robot_geom < 0) continue;
    int b = m_->geom_bodyid[robot_geom];
    if (b != foot_body_[0] && b != foot_body_[1]) return mj_id2name(m_, mjOBJ_BODY, b);
  }
  return nullptr;
}

}  // namespace wbc

WBC_SIM_BACKEND("mujoco", wbc::MujocoBackend)
