// wbc_render: a --log directory replayed in MuJoCo's renderer, headless, into an MP4 or a PNG
// (see render_options.cpp for the command line).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "egl_context.hpp"
#include "ffmpeg_writer.hpp"
#include "log_replay.hpp"
#include "log_view.hpp"
#include "render_options.hpp"
#include "wbc/error.hpp"

namespace {

extern "C" void mujoco_warning(const char* msg) { std::fprintf(stderr, "wbc_render: MuJoCo warning: %s\n", msg); }
extern "C" void mujoco_error(const char* msg) {
  std::fprintf(stderr, "wbc_render: MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(1);
}

using namespace wbc::render;

int render(const RenderOptions& o) {
  std::vector<std::unique_ptr<LogReplay>> logs;
  logs.push_back(std::make_unique<LogReplay>(read_log(o.log_dir)));
  if (!o.compare_dir.empty()) logs.push_back(std::make_unique<LogReplay>(read_log(o.compare_dir)));
  double end = 0;
  for (const auto& l : logs) end = std::max(end, l->end_time());
  if (o.still && *o.still > end + 1e-9)
    throw UsageError("--still t=" + std::to_string(*o.still) + ": the log ends at " + std::to_string(end) + " s");
  if (o.from > end) throw UsageError("--from: the log ends at " + std::to_string(end) + " s");

  EglContext gl;  // before any mjr_ call
  std::vector<std::unique_ptr<LogView>> views;
  for (const auto& l : logs) views.push_back(std::make_unique<LogView>(*l, o));
  const int n_views = static_cast<int>(views.size());
  const int width = o.width * n_views, height = o.height;
  std::vector<unsigned char> frame(static_cast<size_t>(width) * height * 3), view(static_cast<size_t>(o.width) * height * 3);
  auto draw = [&](double t) {
    for (int v = 0; v < n_views; ++v) {
      views[v]->draw(t, view.data());
      for (int y = 0; y < height; ++y)
        std::memcpy(frame.data() + (static_cast<size_t>(y) * width + static_cast<size_t>(v) * o.width) * 3,
                    view.data() + static_cast<size_t>(y) * o.width * 3, static_cast<size_t>(o.width) * 3);
    }
  };

  if (o.still) {
    FfmpegWriter out(o.output, FfmpegWriter::Format::Png, width, height, 1);
    draw(*o.still);
    out.write(frame.data());
    out.finish();
    return 0;
  }
  const double to = o.to ? std::min(*o.to, end) : end;
  // Simulated time per video frame: speed / fps, times slow_factor within the --slow window. Frame
  // times are counted in frames from the window's edges (no drift from summing steps).
  const double dt = o.speed / o.fps, dt_slow = dt * o.slow_factor;
  std::vector<double> times;
  const bool slow = o.slow_to > o.slow_from;
  const double a = slow ? std::clamp(o.slow_from, o.from, to) : to, b = slow ? std::clamp(o.slow_to, o.from, to) : to;
  for (long i = 0; o.from + i * dt < a - 1e-9; ++i) times.push_back(o.from + i * dt);
  for (long i = 0; slow && a + i * dt_slow < b - 1e-9; ++i) times.push_back(a + i * dt_slow);
  for (long i = 0; b + i * dt <= to + 1e-9; ++i) times.push_back(b + i * dt);
  FfmpegWriter out(o.output, FfmpegWriter::Format::Mp4, width, height, o.fps);
  for (double t : times) {
    draw(t);
    out.write(frame.data());
  }
  out.finish();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = mujoco_warning;
  mju_user_error = mujoco_error;
  try {
    const RenderOptions o = parse_render_options(argc, argv);
    if (o.help) {
      std::fputs(render_usage(), stdout);
      return 0;
    }
    return render(o);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "wbc_render: %s\n", e.what());
    return 2;
  } catch (const wbc::ConfigError& e) {
    std::fprintf(stderr, "wbc_render: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbc_render: %s\n", e.what());
    return 1;
  }
}
