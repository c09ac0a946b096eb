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

}  // namespace

EglContext::EglContext() {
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
    EGLContext context = EGL_NO_CONTEXT;
    std::string failure;
    if (!has_extension(ext, "EGL_KHR_surfaceless_context")) {
      failure = "no EGL_KHR_surfaceless_context";
    } else if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
      failure = "eglBindAPI(EGL_OPENGL_ES_API): " + egl_error_name(eglGetError());
    } else if (eglChooseConfig(c.display, config_attributes, &config, 1, &configs) != EGL_TRUE ||
               configs < 1) {
      failure = "eglChooseConfig: no OpenGL ES 3 configuration";
    } else {
      const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
      context = eglCreateContext(c.display, config, EGL_NO_CONTEXT, context_attributes);
      if (context == EGL_NO_CONTEXT) {
        failure = "eglCreateContext(OpenGL ES 3): " + egl_error_name(eglGetError());
      } else if (eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
        failure = "eglMakeCurrent: " + egl_error_name(eglGetError());
        eglDestroyContext(c.display, context);
      }
    }
    if (!failure.empty()) {
      notes += "; " + where + failure;
      eglTerminate(c.display);
      continue;
    }
    display_ = c.display;
    context_ = context;
    platform_ = c.platform;
    return;
  }
  throw Error(ErrorCode::RenderFailed,
              "no off-screen OpenGL ES 3 context (EGL)" + notes +
                  " (on a server without a GPU, install Mesa: libegl-mesa0 and libgl1-mesa-dri)");
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace spheremorph::detail
