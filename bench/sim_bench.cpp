// One 2 kHz physics step of the robot standing on joint PD (flat ground, feet in contact), MuJoCo
// against Bullet, the backends loaded as the Simulator loads them; and the split of a MuJoCo step
// into the part prepared ahead (prepare_step, while a distributed simulator waits for its command)
// and the part left for step(). Run e.g.
//   build/bin/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include "wbc/model/robot_description.hpp"
#include "wbc/sim/scene.hpp"
#include "wbc/sim/sim_backend.hpp"

using namespace wbc;

namespace {

// What each iteration times: the whole step, only prepare_step(), or only the step() after it.
enum class Part { Whole, Prepare, AfterPrepare };

void standing_step(benchmark::State& st, const char* name, Part part = Part::Whole) {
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
  if (part == Part::Whole) {
    for (auto _ : st) pd_step();
  } else {
    // Manual timing: the untimed half would otherwise need PauseTiming, which costs more than it.
    for (auto _ : st) {
      const auto a = std::chrono::steady_clock::now();
      b->prepare_step();
      const auto m = std::chrono::steady_clock::now();
      pd_step();
      const auto z = std::chrono::steady_clock::now();
      st.SetIterationTime(std::chrono::duration<double>(part == Part::Prepare ? m - a : z - m).count());
    }
  }
  b->read(q, v, ft, contact);
  if (!contact[0] || !contact[1]) st.SkipWithError("not standing on both feet");
  st.counters["ft_z_sum_N"] = ft[0].force[2] + ft[1].force[2];
}

void BM_StepMujoco(benchmark::State& s) { standing_step(s, "mujoco"); }
void BM_StepBullet(benchmark::State& s) { standing_step(s, "bullet"); }
void BM_StepMujocoPrepare(benchmark::State& s) { standing_step(s, "mujoco", Part::Prepare); }
void BM_StepMujocoAfterPrepare(benchmark::State& s) { standing_step(s, "mujoco", Part::AfterPrepare); }
BENCHMARK(BM_StepMujoco)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepMujocoPrepare)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_StepMujocoAfterPrepare)->Unit(benchmark::kMicrosecond)->UseManualTime();
BENCHMARK(BM_StepBullet)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
