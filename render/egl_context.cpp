#include "egl_context.hpp"

#include <EGL/eglext.h>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace wbc::render {

namespace {

std::runtime_error egl_error(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", eglGetError());
  return std::runtime_error(std::string("no OpenGL: ") + step + " failed (EGL error " + code +
                            "; headless rendering needs Mesa's EGL, Debian's libegl-mesa0 and libgl1-mesa-dri)");
}

}  // namespace

EglContext::EglContext() {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) throw egl_error("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display_ == EGL_NO_DISPLAY) throw egl_error("eglGetPlatformDisplayEXT(surfaceless)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display_, &major, &minor)) throw egl_error("eglInitialize");
  const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                            EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1) {
    const EGLint any[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(display_, any, &config, 1, &n) || n < 1) throw egl_error("eglChooseConfig");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw egl_error("eglBindAPI(OpenGL)");
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
  if (context_ == EGL_NO_CONTEXT) throw egl_error("eglCreateContext");
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) throw egl_error("eglMakeCurrent");
}

EglContext::~EglContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace wbc::render
