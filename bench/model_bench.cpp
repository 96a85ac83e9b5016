// One model update of the controller's dynamics (FK, M, bias, both soles' Jacobians and J̇v,
// A_G and Ȧ_G v) against MuJoCo computing the same quantities in the same binary, and one MuJoCo
// physics step of the robot standing on joint PD at 2 kHz; the legs' clearance.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <random>

#include "wbc/model/leg_clearance.hpp"
#include "wbc/model/model.hpp"

namespace {

const std::string kRobot = WBC_BENCH_SOURCE_DIR "/configs/robots/humanoid28.xml";

struct Fixture {
  wbc::RobotDescription desc = wbc::load_robot_description(kRobot);
  wbc::Model model = wbc::build_model(desc);
  Eigen::VectorXd q = desc.q_stand, v = Eigen::VectorXd::Zero(desc.nv);
  Fixture() {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int k = 0; k < desc.nv; ++k) v[k] = u(rng);
    for (const auto& j : desc.joints) q[j.qadr] += 0.2 * u(rng);
  }
};

void BM_OurModelUpdate(benchmark::State& state) {
  Fixture f;
  wbc::Data d(f.model);
  const wbc::FrameRef feet[2] = {f.model.frame("left_sole"), f.model.frame("right_sole")};
  wbc::Matrix6Xd J(6, f.model.nv);
  wbc::Vector6d drift;
  for (auto _ : state) {
    wbc::compute_all(f.model, d, f.q, f.v);  // FK, M, bias, A_G, Ȧ_G v
    for (const auto& foot : feet) {
      wbc::frame_jacobian(f.model, d, foot, J);
      drift = wbc::frame_jdot_v(f.model, d, foot);
      benchmark::DoNotOptimize(J.data());
      benchmark::DoNotOptimize(drift.data());
    }
    benchmark::DoNotOptimize(d.M.data());
  }
}
BENCHMARK(BM_OurModelUpdate);

// The legs' clearance the landing monitor measures every tick (after its forward kinematics).
void BM_LegClearance(benchmark::State& state) {
  Fixture f;
  wbc::Data d(f.model);
  wbc::forward_kinematics(f.model, d, f.q);
  const wbc::LegShapes legs = wbc::leg_shapes(f.model);
  for (auto _ : state) benchmark::DoNotOptimize(wbc::leg_clearance(d, legs));
}
BENCHMARK(BM_LegClearance);

void BM_MujocoModelUpdate(benchmark::State& state) {
  Fixture f;
  char err[1000];
  mjModel* m = mj_loadXML(kRobot.c_str(), nullptr, err, sizeof err);
  mjData* d = mj_makeData(m);
  mju_copy(d->qpos, f.q.data(), m->nq);
  mju_copy(d->qvel, f.v.data(), m->nv);
  mju_zero(d->qacc, m->nv);
  const int sites[2] = {mj_name2id(m, mjOBJ_SITE, "left_sole"), mj_name2id(m, mjOBJ_SITE, "right_sole")};
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv), jcom(3 * m->nv), M(m->nv * m->nv);
  mjtNum acc[6];
  for (auto _ : state) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);                       // M (sparse; mj_fullM below for a dense one like ours)
    mj_fullM(m, M.data(), d->qM);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);      // bias
    mj_subtreeVel(m, d);                // momentum (MuJoCo has no A_G matrix)
    mj_jacSubtreeCom(m, d, jcom.data(), 1);
    mj_rnePostConstraint(m, d);         // body accelerations at qacc = 0 -> J̇v
    for (int s : sites) {
      mj_jacSite(m, d, jacp.data(), jacr.data(), s);
      mj_objectAcceleration(m, d, mjOBJ_SITE, s, acc, 0);
      benchmark::DoNotOptimize(jacp.data());
      benchmark::DoNotOptimize(acc);
    }
    benchmark::DoNotOptimize(M.data());
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_MujocoModelUpdate);

void BM_MujocoStepStanding2kHz(benchmark::State& state) {
  char err[1000];
  mjModel* m = mj_loadXML(WBC_BENCH_SOURCE_DIR "/bench/humanoid28_flat.xml", nullptr, err, sizeof err);
  if (!m) {
    state.SkipWithError(err);
    return;
  }
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, 0);
  std::vector<double> qref(m->nu);
  for (int a = 0; a < m->nu; ++a) qref[a] = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
  auto pd_step = [&] {
    for (int a = 0; a < m->nu; ++a) {
      const int j = m->actuator_trnid[2 * a];
      d->ctrl[a] = 800 * (qref[a] - d->qpos[m->jnt_qposadr[j]]) - 20 * d->qvel[m->jnt_dofadr[j]];
    }
    mj_step(m, d);
  };
  for (int i = 0; i < 2000; ++i) pd_step();  // settle on the ground first
  for (auto _ : state) pd_step();
  state.counters["contacts"] = d->ncon;
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_MujocoStepStanding2kHz);

}  // namespace

BENCHMARK_MAIN();
