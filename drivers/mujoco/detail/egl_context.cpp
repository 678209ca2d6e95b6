// SPDX-License-Identifier: MIT
// EGL surfaceless context creation (EGL_MESA_platform_surfaceless).
#include "drivers/mujoco/detail/egl_context.h"

#include <mutex>
#include <stdexcept>

#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace rkg::drivers::mujoco::detail {

namespace {

/// The process's one EGL display, initialised on first use and kept for the process.
EGLDisplay sharedDisplay() {
  static std::once_flag once;
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string error;
  std::call_once(once, [] {
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay == nullptr) {
      error = "EGL has no eglGetPlatformDisplayEXT";
      return;
    }
    EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d == EGL_NO_DISPLAY) {
      error = "no EGL surfaceless display (is libegl-mesa0 installed?)";
      return;
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(d, &major, &minor) != EGL_TRUE) {
      error = "eglInitialize failed on the surfaceless display";
      return;
    }
    display = d;
  });
  if (display == EGL_NO_DISPLAY) throw std::runtime_error(error);
  return display;
}

}  // namespace

EglContext::EglContext() {
  EGLDisplay d = sharedDisplay();
  // Surfaceless: the framebuffer is MuJoCo's own, so any config that renders OpenGL into a
  // pbuffer will do, or none at all where EGL_KHR_no_config_context is offered.
  const EGLint configAttributes[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_DEPTH_SIZE,
                                     24,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_NONE};
  EGLConfig config = EGL_NO_CONFIG_KHR;
  EGLint count = 0;
  if (eglChooseConfig(d, configAttributes, &config, 1, &count) != EGL_TRUE || count < 1)
    config = EGL_NO_CONFIG_KHR;
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw std::runtime_error("eglBindAPI(OpenGL) failed");
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, nullptr);
  if (c == EGL_NO_CONTEXT) throw std::runtime_error("eglCreateContext failed");
  display_ = d;
  context_ = c;
}

EglContext::~EglContext() {
  if (context_ != nullptr) eglDestroyContext(display_, context_);
}

EglContext::Current::Current(EglContext& c) : c_(c) {
  eglBindAPI(EGL_OPENGL_API);
  if (eglMakeCurrent(c_.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, c_.context_) != EGL_TRUE)
    throw std::runtime_error("eglMakeCurrent failed (the context is current on another thread?)");
}

EglContext::Current::~Current() {
  eglMakeCurrent(c_.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

std::string EglContext::renderer() {
  // Looked up through EGL so that nothing here links libGL itself (MuJoCo loads its own).
  using GetString = const unsigned char* (*)(unsigned);
  auto getString = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  const unsigned kRenderer = 0x1F01;  // GL_RENDERER
  const auto* r = getString ? reinterpret_cast<const char*>(getString(kRenderer)) : nullptr;
  return r ? r : "";
}

}  // namespace rkg::drivers::mujoco::detail
