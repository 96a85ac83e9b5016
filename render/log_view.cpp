#include "log_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "mujoco_world.hpp"

namespace wbc::render {

LogView::LogView(const LogReplay& log, const RenderOptions& o) : log_(log), o_(o) {
  m_ = load_mujoco_world(log.robot, log.scene, log.timestep, log.friction);
  d_ = mj_makeData(m_);
  m_->vis.global.offwidth = std::max(o.width, m_->vis.global.offwidth);
  m_->vis.global.offheight = std::max(o.height, m_->vis.global.offheight);
  m_->vis.quality.shadowsize = 2048;
  m_->vis.headlight.ambient[0] = m_->vis.headlight.ambient[1] = m_->vis.headlight.ambient[2] = 0.35f;
  m_->vis.headlight.diffuse[0] = m_->vis.headlight.diffuse[1] = m_->vis.headlight.diffuse[2] = 0.6f;
  mjv_defaultScene(&scn_);
  mjv_makeScene(m_, &scn_, 4000);
  mjv_defaultCamera(&cam_);
  mjv_defaultOption(&opt_);
  mjv_defaultPerturb(&pert_);
  mjr_defaultContext(&con_);
  mjr_makeContext(m_, &con_, o.height >= 720 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("MuJoCo's offscreen framebuffer is not available");
  // A free camera whose lookat follows the pelvis in x, y at its standing height (the pelvis' bob
  // would shake the ground).
  cam_.type = mjCAMERA_FREE;
  cam_.distance = o.distance;
  cam_.elevation = -12;
  cam_.azimuth = o.view == View::Side ? 90 : o.view == View::Front ? 180 : 135;
  for (int k = 0; k < 2; ++k)
    sole_site_[k] = mj_name2id(m_, mjOBJ_SITE, log.robot.sites[log.robot.feet[k].sole_site].name.c_str());
  weight_ = log.robot.total_mass * -log.robot.gravity.z();
  for (int k = 0; k < 2; ++k) {  // the sole's half size from its contact points (foot frame)
    const auto& c = log.robot.feet[k].contacts;
    for (int a = 0; a < 2 && !c.empty(); ++a) {
      double lo = c[0][a], hi = c[0][a];
      for (const auto& p : c) {
        lo = std::min(lo, p[a]);
        hi = std::max(hi, p[a]);
      }
      if (hi > lo) sole_half_[k][a] = 0.5 * (hi - lo);
    }
  }
  flip_.resize(static_cast<size_t>(o.width) * o.height * 3);
}

LogView::~LogView() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

namespace {

constexpr double kArrowOffset = 0.12;  // m, beside the foot, outwards

mjvGeom* new_geom(mjvScene& scn) { return scn.ngeom < scn.maxgeom ? &scn.geoms[scn.ngeom++] : nullptr; }

void marker(mjvScene& scn, double x, double y, double z, double radius, const float rgba[4]) {
  mjvGeom* g = new_geom(scn);
  if (!g) return;
  const mjtNum size[3] = {radius, radius, radius}, pos[3] = {x, y, z};
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
}

}  // namespace

void LogView::add_overlays(int row) {
  static constexpr float kForce[4] = {1.0f, 0.55f, 0.1f, 1}, kCom[4] = {0.9f, 0.1f, 0.1f, 1},
                         kZmp[4] = {0.1f, 0.75f, 0.2f, 1}, kPlan[4] = {0.15f, 0.35f, 0.95f, 1};
  const auto& g = log_.ground[row];
  const double floor_z = log_.scene.ground_z + 0.002;
  double fz_sum = 0, zx = 0, zy = 0;
  for (int k = 0; k < 2; ++k) {
    const double* f = &g[6 * k];
    const double* tq = &g[6 * k + 3];
    const mjtNum* p = d_->site_xpos + 3 * sole_site_[k];
    if (f[2] > 1) {
      // The ground force on this foot at its centre of pressure (a dot), drawn as an arrow beside
      // the foot, outside it (along the leg it would be hidden in it): 0.5 m per weight.
      const double cx = p[0] - tq[1] / f[2], cy = p[1] + tq[0] / f[2];
      marker(scn_, cx, cy, p[2], 0.012, kForce);
      const double s = 0.5 / weight_, ox = cx, oy = cy + (k == 0 ? kArrowOffset : -kArrowOffset);
      if (mjvGeom* a = new_geom(scn_)) {
        const mjtNum size[3] = {0.01, 0.01, 0.1};
        mjv_initGeom(a, mjGEOM_ARROW, size, nullptr, nullptr, kForce);
        // MuJoCo 2.2 draws an arrow connector at half the distance it is given (measured against a
        // cylinder connector between the same points): twice the force's end point.
        mjv_makeConnector(a, mjGEOM_ARROW, 0.012, ox, oy, p[2], ox + 2 * s * f[0], oy + 2 * s * f[1], p[2] + 2 * s * f[2]);
        a->category = mjCAT_DECOR;
      }
      fz_sum += f[2];
      zx += cx * f[2];
      zy += cy * f[2];
    }
  }
  if (fz_sum > 1) marker(scn_, zx / fz_sum, zy / fz_sum, floor_z, 0.018, kZmp);
  // The plan's footprints: the sole's outline at each footstep, translucent (left blue, right red).
  static constexpr float kLeft[4] = {0.2f, 0.4f, 1.0f, 0.35f}, kRight[4] = {1.0f, 0.25f, 0.2f, 0.35f};
  for (const auto& f : log_.footsteps)
    if (mjvGeom* b = new_geom(scn_)) {
      const mjtNum size[3] = {sole_half_[f.foot][0], sole_half_[f.foot][1], 0.001}, pos[3] = {f.x, f.y, f.z + 0.002};
      const mjtNum c = std::cos(f.yaw), s = std::sin(f.yaw), mat[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
      mjv_initGeom(b, mjGEOM_BOX, size, pos, mat, f.foot == 0 ? kLeft : kRight);
      b->category = mjCAT_DECOR;
    }
  const mjtNum* com = d_->subtree_com + 3;  // the base's subtree: the whole robot
  marker(scn_, com[0], com[1], floor_z, 0.02, kCom);
  if (log_.has_plan) {
    const auto& p = log_.plan[row];
    marker(scn_, p[2], p[3], floor_z, 0.014, kPlan);
  }
}

void LogView::render(double t, const mjrRect& viewport) {
  const int row = log_.row_at(t);
  mju_copy(d_->qpos, log_.qpos[row].data(), m_->nq);
  mju_zero(d_->qvel, m_->nv);
  mj_forward(m_, d_);
  cam_.lookat[0] = log_.qpos[row][0];
  cam_.lookat[1] = log_.qpos[row][1];
  cam_.lookat[2] = log_.robot.q_stand[2];
  mjv_updateScene(m_, d_, &opt_, &pert_, &cam_, mjCAT_ALL, &scn_);
  if (o_.overlays) add_overlays(row);
  mjr_render(viewport, &scn_, &con_);
  if (o_.overlays) {
    char time_text[64], speed_text[32] = "";
    std::snprintf(time_text, sizeof time_text, "t = %.3f s", log_.time[row]);
    if (o_.speed != 1) std::snprintf(speed_text, sizeof speed_text, "x %g", o_.speed);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, time_text, speed_text, &con_);
    const std::string run = std::filesystem::path(log_.graph).filename().string() + " (" + log_.backend + ")";
    const auto& c = log_.contact[row];
    std::string feet = std::string("left ") + (c[0] ? "contact" : "air") + ", right " + (c[1] ? "contact" : "air");
    if (log_.has_support) {
      const auto& sp = log_.support[row];
      feet += sp[0] && sp[1] ? "   plan: double support" : sp[0] ? "   plan: right swing" : sp[1] ? "   plan: left swing" : "";
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, run.c_str(), feet.c_str(), &con_);
  }
}

void LogView::draw_window(double t, int width, int height) {
  mjr_setBuffer(mjFB_WINDOW, &con_);
  render(t, mjrRect{0, 0, width, height});
}

void LogView::draw(double t, unsigned char* rgb) {
  const mjrRect viewport = {0, 0, o_.width, o_.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);  // this view's framebuffer (another view may have bound its own)
  render(t, viewport);
  mjr_readPixels(flip_.data(), nullptr, viewport, &con_);
  const size_t stride = static_cast<size_t>(o_.width) * 3;
  for (int y = 0; y < o_.height; ++y)
    std::memcpy(rgb + y * stride, flip_.data() + (o_.height - 1 - y) * stride, stride);
}

}  // namespace wbc::render
