// wbc_render's hot paths at 640×480: one frame drawn by MuJoCo's renderer (llvmpipe, headless EGL)
// and read back, and one frame through ffmpeg's H.264 encoder. Medians over repetitions:
//   build/bin/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "egl_context.hpp"
#include "ffmpeg_writer.hpp"
#include "log_replay.hpp"
#include "log_view.hpp"

namespace {

using namespace wbc::render;

// The standing robot on the 4 cm box scene, as a one-row log (no files needed).
LogReplay standing() {
  LogReplay log;
  log.graph = "bench";
  log.backend = "mujoco";
  log.robot = wbc::load_robot_description(WBC_BENCH_SOURCE_DIR "/configs/robots/humanoid28.xml");
  log.scene = wbc::load_scene(WBC_BENCH_SOURCE_DIR "/configs/scenes/step_obstacle.xml");
  log.time = {0.0};
  log.qpos = {log.robot.q_stand};
  const double half = 0.5 * log.robot.total_mass * -log.robot.gravity.z();
  log.ground = {{0, 0, half, 0, 0, 0, 0, 0, half, 0, 0, 0}};
  log.contact = {{true, true}};
  return log;
}

// A headless context and one 640×480 view of the standing robot, drawn once.
struct StandingView {
  EglContext gl;
  LogReplay log = standing();
  RenderOptions o;
  LogView view{log, o};
  std::vector<unsigned char> rgb = std::vector<unsigned char>(static_cast<size_t>(o.width) * o.height * 3);
  StandingView() { view.draw(0.0, rgb.data()); }
};

void BM_DrawFrame640x480(benchmark::State& state) {
  StandingView v;
  for (auto _ : state) {
    v.view.draw(0.0, v.rgb.data());
    benchmark::DoNotOptimize(v.rgb.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DrawFrame640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeFrame640x480(benchmark::State& state) {
  StandingView v;
  const auto file = std::filesystem::temp_directory_path() / "wbc_bench_render.mp4";
  FfmpegWriter out(file.string(), FfmpegWriter::Format::Mp4, v.o.width, v.o.height, 30);
  for (auto _ : state) out.write(v.rgb.data());
  out.finish();
  std::filesystem::remove(file);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeFrame640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
