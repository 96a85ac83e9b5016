#include "render_options.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace wbc::render {

const char* render_usage() {
  return "usage: wbc_render LOGDIR -o FILE.mp4 [--compare LOGDIR2] [--size WxH] [--fps N] [--speed X]\n"
         "                  [--from T] [--to T] [--view side|front|three-quarter] [--distance M]\n"
         "                  [--slow T0:T1[:X]] [--no-overlays]\n"
         "       wbc_render LOGDIR --still t=SECONDS -o FILE.png [options above]\n"
         "\n"
         "Replays sim.state of a wbc_host --log directory (either backend, in-process or the\n"
         "simulator process of a distributed run) in MuJoCo's renderer, offscreen, and encodes it\n"
         "with ffmpeg. The camera tracks the pelvis. Overlays: ground forces on the feet (arrows,\n"
         "a weight is 0.5 m), CoM (red) and ZMP (green: measured, blue: planned) on the ground, the\n"
         "plan's footprints, time, contacts and the plan's phase.\n"
         "  --speed 0.25       slow motion: a quarter of a simulated second per video second\n"
         "  --slow T0:T1[:X]   between simulated times T0 and T1 only, X times the speed (0.25)\n"
         "  --compare LOGDIR2  a second run beside the first, at the same simulated time\n"
         "exit status: 0 written, 1 failure while rendering, 2 bad command line or log\n";
}

namespace {

double number(const std::string& opt, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (!*text || *end || !std::isfinite(v)) throw UsageError(opt + ": '" + text + "' is not a number");
  return v;
}

}  // namespace

RenderOptions parse_render_options(int argc, char** argv) {
  RenderOptions o;
  auto value = [&](int& i) -> const char* {
    if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + ": needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "-o" || a == "--output") {
      o.output = value(i);
    } else if (a == "--compare") {
      o.compare_dir = value(i);
    } else if (a == "--size") {
      const std::string v = value(i);
      int w = 0, h = 0;
      char rest = 0;
      if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &rest) != 2 || w < 16 || h < 16 || w > 4096 || h > 4096 ||
          w % 2 || h % 2)
        throw UsageError("--size: '" + v + "' is not WxH with even W and H in 16..4096");
      o.width = w;
      o.height = h;
    } else if (a == "--fps") {
      o.fps = number(a, value(i));
      if (o.fps < 1 || o.fps > 240) throw UsageError("--fps: must be within 1..240");
    } else if (a == "--speed") {
      o.speed = number(a, value(i));
      if (o.speed < 0.01 || o.speed > 100) throw UsageError("--speed: must be within 0.01..100");
    } else if (a == "--from") {
      o.from = number(a, value(i));
      if (o.from < 0) throw UsageError("--from: must be >= 0");
    } else if (a == "--to") {
      o.to = number(a, value(i));
    } else if (a == "--still") {
      const std::string v = value(i);
      if (v.rfind("t=", 0) != 0) throw UsageError("--still: expects t=SECONDS, got '" + v + "'");
      o.still = number("--still", v.c_str() + 2);
      if (*o.still < 0) throw UsageError("--still: t must be >= 0");
    } else if (a == "--view") {
      const std::string v = value(i);
      if (v == "side") o.view = View::Side;
      else if (v == "front") o.view = View::Front;
      else if (v == "three-quarter") o.view = View::ThreeQuarter;
      else throw UsageError("--view: '" + v + "' is not side, front or three-quarter");
    } else if (a == "--distance") {
      o.distance = number(a, value(i));
      if (o.distance < 0.2 || o.distance > 50) throw UsageError("--distance: must be within 0.2..50 m");
    } else if (a == "--slow") {
      const std::string v = value(i);
      char rest = 0;
      double x = 0.25;
      const int n = std::sscanf(v.c_str(), "%lf:%lf:%lf%c", &o.slow_from, &o.slow_to, &x, &rest);
      if ((n != 2 && n != 3) || !(o.slow_to > o.slow_from) || o.slow_from < 0 || !(x >= 0.01 && x <= 1))
        throw UsageError("--slow: expects T0:T1[:X] with 0 <= T0 < T1 and X in 0.01..1, got '" + v + "'");
      o.slow_factor = x;
    } else if (a == "--no-overlays") {
      o.overlays = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (o.log_dir.empty()) {
      o.log_dir = a;
    } else {
      throw UsageError("one log directory expected, got also '" + a + "' (a second one: --compare)");
    }
  }
  if (o.help) return o;
  if (o.log_dir.empty()) throw UsageError("no log directory given");
  if (o.output.empty()) throw UsageError("-o FILE is required");
  const std::string ext = o.output.size() > 4 ? o.output.substr(o.output.size() - 4) : "";
  if (o.still && ext != ".png") throw UsageError("-o: a --still is written as FILE.png");
  if (!o.still && ext != ".mp4") throw UsageError("-o: a video is written as FILE.mp4 (or give --still t=...)");
  if (o.to && *o.to <= o.from) throw UsageError("--to: must be after --from");
  return o;
}

}  // namespace wbc::render
