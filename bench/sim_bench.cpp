// One 2 kHz physics step of the robot standing on joint PD (flat ground, feet in contact), MuJoCo
// against Bullet, the backends loaded as the Simulator loads them. Run e.g.
//   build/bin/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/sim/sim_backend.hpp"

using namespace wbc;

namespace {

void standing_step(benchmark::State& st, const char* name) {
  const RobotDescription robot = load_robot_description(std::string(WBC_BENCH_SOURCE_DIR) + "/configs/robots/humanoid28.xml");
  auto b = open_sim_backend(WBC_BENCH_PLUGIN_DIR, name);
  b->load(robot, Scene{}, SimSettings{0.0005, 1.0});
  Eigen::VectorXd q = robot.q_stand, v = Eigen::VectorXd::Zero(robot.nv);
  b->set_state(q, v);
  const int nj = static_cast<int>(robot.joints.size());
  std::vector<double> tau(nj);
  std::array<Wrench, 2> ft;
  std::array<bool, 2> contact;
  auto pd_step = [&] {
    b->read(q, v, ft, contact);
    for (int j = 0; j < nj; ++j) {
      const JointDesc& jd = robot.joints[j];
      tau[j] = 800 * (robot.q_stand[jd.qadr] - q[jd.qadr]) - 20 * v[jd.vadr];
    }
    b->step(tau.data(), Eigen::Vector3d::Zero());
  };
  for (int k = 0; k < 1000; ++k) pd_step();  // 0.5 s: settled on its feet
  for (auto _ : st) pd_step();
  b->read(q, v, ft, contact);
  if (!contact[0] || !contact[1]) st.SkipWithError("not standing on both feet");
  st.counters["ft_z_sum_N"] = ft[0].force[2] + ft[1].force[2];
}

void BM_StepMujoco(benchmark::State& s) { standing_step(s, "mujoco"); }
void BM_StepBullet(benchmark::State& s) { standing_step(s, "bullet"); }
BENCHMARK(BM_StepMujoco)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepBullet)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
