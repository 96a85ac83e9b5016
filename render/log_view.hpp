#pragma once
// One log drawn by MuJoCo's renderer: its world compiled (robot + boxes), the state of a given
// time set from the log, a camera tracking the pelvis, the overlays added to the scene, the pixels
// read back (RGB, top row first) or left in a window. Needs a current OpenGL context (EglContext,
// or a window's). A live viewer keeps a one-row log and rewrites its row before each draw.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "log_replay.hpp"
#include "render_options.hpp"

namespace wbc::render {

class LogView {
 public:
  LogView(const LogReplay& log, const RenderOptions& o);
  ~LogView();
  LogView(const LogView&) = delete;
  LogView& operator=(const LogView&) = delete;

  // Draws the log at simulated time t into rgb (width × height × 3).
  void draw(double t, unsigned char* rgb);
  // Draws it into the current context's window framebuffer (a live viewer; the caller swaps).
  void draw_window(double t, int width, int height);

 private:
  void render(double t, const mjrRect& viewport);
  void add_overlays(int row);
  const LogReplay& log_;
  RenderOptions o_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjvPerturb pert_;
  mjrContext con_;
  int sole_site_[2] = {-1, -1};
  double weight_ = 1;
  double sole_half_[2][2] = {{0.1, 0.05}, {0.1, 0.05}};  // m, x and y
  std::vector<unsigned char> flip_;
};

}  // namespace wbc::render
