// egl_context.h: an OpenGL ES 3 context with no window and no surface
// (EGL_KHR_surfaceless_context), for drawing into framebuffer objects.
//
// Displays, tried in order: Mesa's surfaceless platform (EGL_MESA_platform_surfaceless: the GPU's
// render node when Mesa drives one, llvmpipe otherwise, with no X server or Wayland), then the
// first EGL device (EGL_EXT_platform_device: NVIDIA's driver on a headless GPU server), then the
// default display. The first that offers an ES 3 configuration and surfaceless contexts serves the
// whole process: it is chosen once and never terminated (terminating unloads Mesa's driver while
// some of its allocations are still held); each EglContext makes and destroys only its context.
#pragma once

#include <string>

namespace spheremorph::detail {

class EglContext {
 public:
  /// Makes the context current on this thread.
  /// \throw Error(RenderFailed) naming every display tried and the call that failed on it.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes the context current on this thread again (several contexts may live in one thread:
  /// each is current from its construction until another is made current).
  /// \throw Error(RenderFailed) when eglMakeCurrent fails.
  void make_current() const;

  /// The platform that served: "surfaceless", "device" or "default".
  const std::string& platform() const { return platform_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string platform_;
};

}  // namespace spheremorph::detail
