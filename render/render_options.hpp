#pragma once
// wbc_render's command line, parsed and validated once (a UsageError names the option).

#include <optional>
#include <stdexcept>
#include <string>

namespace wbc::render {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class View { Side, Front, ThreeQuarter };

struct RenderOptions {
  std::string log_dir;
  std::string compare_dir;         // --compare: a second log, drawn beside the first
  std::string output;              // -o: FILE.mp4, or FILE.png with --still
  int width = 640, height = 480;   // of one view
  double fps = 30;                 // video frames per second
  double speed = 1;                // simulated seconds per video second (0.25: slow motion)
  double from = 0;                 // simulated time range
  std::optional<double> to;        // default: the end of the log
  std::optional<double> still;     // --still t=SECONDS: one PNG of that instant
  double slow_from = 0, slow_to = 0, slow_factor = 0.25;  // --slow T0:T1[:X]: slower there
  View view = View::Side;
  double distance = 3.5;           // camera distance to the pelvis, m
  bool overlays = true;
  bool help = false;
};

RenderOptions parse_render_options(int argc, char** argv);
const char* render_usage();

}  // namespace wbc::render
