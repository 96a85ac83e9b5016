#pragma once
// A headless OpenGL context: EGL on Mesa's surfaceless platform (no display, no window), desktop
// OpenGL bound, made current on the calling thread. MuJoCo's renderer draws into its own
// offscreen framebuffer in it.

#include <EGL/egl.h>

namespace wbc::render {

class EglContext {
 public:
  EglContext();  // throws std::runtime_error with the EGL step that failed
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace wbc::render
