// egl_context.cpp: see egl_context.h.
#include "render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"

namespace spheremorph::detail {
namespace {

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(e);
  }
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

struct Candidate {
  std::string platform;
  EGLDisplay display = EGL_NO_DISPLAY;
};

/// The displays to try, in order (see egl_context.h).
std::vector<Candidate> candidates(std::string& notes) {
  std::vector<Candidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr && has_extension(client, "EGL_MESA_platform_surfaceless")) {
    out.push_back({"surfaceless", get_platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                                       EGL_DEFAULT_DISPLAY, nullptr)});
  } else {
    notes += "; no EGL_MESA_platform_surfaceless";
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (get_platform_display != nullptr && query_devices != nullptr &&
      has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT device = nullptr;
    EGLint count = 0;
    if (query_devices(1, &device, &count) == EGL_TRUE && count > 0) {
      out.push_back({"device", get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr)});
    }
  }
  out.push_back({"default", eglGetDisplay(EGL_DEFAULT_DISPLAY)});
  return out;
}

/// The display every context of the process uses: chosen and initialised once, and never
/// terminated. eglTerminate would unload Mesa's driver while some of its allocations are still
/// held, and a display is cheap to keep; a renderer then only makes and destroys its context.
struct Display {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  std::string platform;
  std::string failure;  ///< why there is none, when there is none
};

/// Tries the candidates in order; the first that initialises, offers an ES 3 configuration and
/// surfaceless contexts serves.
Display choose_display() {
  Display chosen;
  std::string notes;
  for (const Candidate& c : candidates(notes)) {
    const std::string where = c.platform + " display: ";
    if (c.display == EGL_NO_DISPLAY) {
      notes += "; " + where + "eglGetPlatformDisplay gave none";
      continue;
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(c.display, &major, &minor) != EGL_TRUE) {
      notes += "; " + where + "eglInitialize: " + egl_error_name(eglGetError());
      continue;
    }
    const char* ext = eglQueryString(c.display, EGL_EXTENSIONS);
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_ES3_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    std::string failure;
    if (!has_extension(ext, "EGL_KHR_surfaceless_context")) {
      failure = "no EGL_KHR_surfaceless_context";
    } else if (eglChooseConfig(c.display, config_attributes, &config, 1, &configs) != EGL_TRUE ||
               configs < 1) {
      failure = "eglChooseConfig: no OpenGL ES 3 configuration";
    }
    if (!failure.empty()) {
      notes += "; " + where + failure;
      continue;  // left initialised: terminating it would unload its driver (see Display)
    }
    chosen.display = c.display;
    chosen.config = config;
    chosen.platform = c.platform;
    return chosen;
  }
  chosen.failure = "no off-screen OpenGL ES 3 context (EGL)" + notes +
                   " (on a server without a GPU, install Mesa: libegl-mesa0 and libgl1-mesa-dri)";
  return chosen;
}

const Display& process_display() {
  static const Display display = choose_display();  // thread-safe initialisation
  return display;
}

}  // namespace

EglContext::EglContext() {
  const Display& d = process_display();
  if (d.display == EGL_NO_DISPLAY) throw Error(ErrorCode::RenderFailed, d.failure);
  const std::string where = d.platform + " display: ";
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE)
    throw Error(ErrorCode::RenderFailed,
                where + "eglBindAPI(EGL_OPENGL_ES_API): " + egl_error_name(eglGetError()));
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
  EGLContext context = eglCreateContext(d.display, d.config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT)
    throw Error(ErrorCode::RenderFailed,
                where + "eglCreateContext(OpenGL ES 3): " + egl_error_name(eglGetError()));
  if (eglMakeCurrent(d.display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    const EGLint e = eglGetError();
    eglDestroyContext(d.display, context);
    throw Error(ErrorCode::RenderFailed, where + "eglMakeCurrent: " + egl_error_name(e));
  }
  display_ = d.display;
  context_ = context;
  platform_ = d.platform;
}

void EglContext::make_current() const {
  if (eglGetCurrentContext() == context_) return;
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE)
    throw Error(ErrorCode::RenderFailed,
                platform_ + " display: eglMakeCurrent: " + egl_error_name(eglGetError()));
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

}  // namespace spheremorph::detail
