#include "render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <vector>

namespace motive {
namespace {

std::string EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "EGL error 0x" + [code] {
      char buffer[16];
      std::snprintf(buffer, sizeof buffer, "%x", static_cast<unsigned>(code));
      return std::string(buffer);
    }();
  }
}

bool HasExtension(const char* extensions, std::string_view name) {
  if (extensions == nullptr) return false;
  std::string_view list(extensions);
  std::size_t start = 0;
  while (start < list.size()) {
    std::size_t end = list.find(' ', start);
    if (end == std::string_view::npos) end = list.size();
    if (list.substr(start, end - start) == name) return true;
    start = end + 1;
  }
  return false;
}

// EGL displays are per-process singletons, and eglTerminate would end every
// context on one, including contexts that code outside motive made. So an
// initialized display stays initialized for the life of the process (which
// also keeps Mesa from leaking its driver state on each terminate), and only
// a display that never got a context of ours is terminated.
std::mutex display_mutex;
std::set<EGLDisplay> displays_with_contexts;
// The contexts of ours alive on each display.
std::map<EGLDisplay, int> live_contexts;
// Contexts are made one at a time, so that each sees where the others went.
std::mutex creation_mutex;

void MarkDisplayUsed(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(display_mutex);
  displays_with_contexts.insert(display);
  ++live_contexts[display];
}

void MarkContextGone(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(display_mutex);
  if (--live_contexts[display] <= 0) live_contexts.erase(display);
}

int LiveContexts(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(display_mutex);
  const auto it = live_contexts.find(display);
  return it == live_contexts.end() ? 0 : it->second;
}

void ReleaseUnusedDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(display_mutex);
  if (displays_with_contexts.count(display) == 0) eglTerminate(display);
}

// Which devices DeviceDisplay takes.
enum class Devices { kGpus, kAny, kSoftware };

// A display of the EGL device platform, or EGL_NO_DISPLAY with `why` filled.
// Mesa lists its software rasterizer as a device too; it is taken only when
// asked for by name (kAny), since the surfaceless platform gives the same
// renderer, or as a second software display (kSoftware).
EGLDisplay DeviceDisplay(const char* client_extensions, Devices which, std::string& why) {
  if (!HasExtension(client_extensions, "EGL_EXT_platform_device") ||
      !HasExtension(client_extensions, "EGL_EXT_device_enumeration")) {
    why = "EGL_EXT_platform_device or EGL_EXT_device_enumeration not supported";
    return EGL_NO_DISPLAY;
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query_devices == nullptr) {
    why = "eglQueryDevicesEXT not found";
    return EGL_NO_DISPLAY;
  }
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count <= 0) {
    why = "eglQueryDevicesEXT found no device (" + EglErrorName(eglGetError()) + ")";
    return EGL_NO_DISPLAY;
  }
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  query_devices(count, devices.data(), &count);
  for (EGLint i = 0; i < count; ++i) {
    const char* device_extensions =
        query_device_string != nullptr ? query_device_string(devices[i], EGL_EXTENSIONS) : nullptr;
    const bool software = HasExtension(device_extensions, "EGL_MESA_device_software");
    if ((which == Devices::kGpus && software) || (which == Devices::kSoftware && !software)) continue;
    EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display != EGL_NO_DISPLAY) return display;
  }
  why = which == Devices::kAny    ? "no EGL device gave a display (" + EglErrorName(eglGetError()) + ")"
        : which == Devices::kGpus ? std::to_string(count) + " EGL device(s), none of them a GPU"
                                    : "no software EGL device";
  return EGL_NO_DISPLAY;
}

}  // namespace

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

// Initializes `display` and makes an ES 3.0 context on it; false with `why`
// filled when EGL refuses.
bool CreateOnDisplay(EGLDisplay display, EGLContext& context, std::string& why) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    why = "eglInitialize failed (" + EglErrorName(eglGetError()) + ")";
    return false;
  }
  const char* display_extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!HasExtension(display_extensions, "EGL_KHR_surfaceless_context")) {
    why = "EGL " + std::to_string(major) + "." + std::to_string(minor) +
          " display lacks EGL_KHR_surfaceless_context";
    ReleaseUnusedDisplay(display);
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API)) {
    why = "eglBindAPI(EGL_OPENGL_ES_API) failed (" + EglErrorName(eglGetError()) + ")";
    ReleaseUnusedDisplay(display);
    return false;
  }
  // A surface-type mask of 0 matches every config, pbuffer-capable or not.
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, 0,
                                      EGL_RED_SIZE,        8,                  EGL_GREEN_SIZE,   8,
                                      EGL_BLUE_SIZE,       8,                  EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &num_configs) || num_configs == 0) {
    if (!HasExtension(display_extensions, "EGL_KHR_no_config_context")) {
      why = "no EGL config with EGL_OPENGL_ES3_BIT (" + EglErrorName(eglGetError()) + ")";
      ReleaseUnusedDisplay(display);
      return false;
    }
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                                       EGL_NONE};
  context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    why = "eglCreateContext(OpenGL ES 3.0) failed (" + EglErrorName(eglGetError()) + ")";
    ReleaseUnusedDisplay(display);
    return false;
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    why = "eglMakeCurrent without a surface failed (" + EglErrorName(eglGetError()) + ")";
    eglDestroyContext(display, context);
    context = EGL_NO_CONTEXT;
    ReleaseUnusedDisplay(display);
    return false;
  }
  return true;
}

}  // namespace

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
  std::lock_guard<std::mutex> creating(creation_mutex);
  const char* requested = std::getenv("MOTIVE_EGL_PLATFORM");
  const std::string forced = requested != nullptr ? requested : "";
  if (!forced.empty() && forced != "device" && forced != "surfaceless" && forced != "default")
    throw RenderError("MOTIVE_EGL_PLATFORM='" + forced +
                      "' is not one of device, surfaceless, default");

  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::vector<std::string> platforms;
  if (forced.empty())
    platforms = {"device", "surfaceless", "default"};
  else
    platforms = {forced};

  std::string attempts;
  for (const std::string& platform : platforms) {
    std::string why;
    EGLDisplay display = EGL_NO_DISPLAY;
    if (platform == "device") {
      display = DeviceDisplay(client_extensions, forced.empty() ? Devices::kGpus : Devices::kAny, why);
    } else if (platform == "surfaceless") {
      if (HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
        display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA,
                                        reinterpret_cast<void*>(EGL_DEFAULT_DISPLAY), nullptr);
        if (display == EGL_NO_DISPLAY)
          why = "eglGetPlatformDisplay failed (" + EglErrorName(eglGetError()) + ")";
        // llvmpipe draws the contexts of one display one frame at a time (one
        // rasterizer per screen). While another context of ours is alive on
        // the surfaceless display, one made on another thread goes to the
        // software device's display where that has fewer, so that two
        // threads draw at once. The pixels are the same on either.
        if (display != EGL_NO_DISPLAY && forced.empty() && LiveContexts(display) > 0) {
          std::string ignored;
          const EGLDisplay second = DeviceDisplay(client_extensions, Devices::kSoftware, ignored);
          EGLContext context = EGL_NO_CONTEXT;
          if (second != EGL_NO_DISPLAY && second != display && LiveContexts(second) < LiveContexts(display) &&
              CreateOnDisplay(second, context, ignored)) {
            MarkDisplayUsed(second);
            impl_->display = second;
            impl_->context = context;
            platform_ = "device";
            break;
          }
        }
      } else {
        why = "EGL_MESA_platform_surfaceless not supported";
      }
    } else {
      display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
      if (display == EGL_NO_DISPLAY)
        why = "eglGetDisplay(EGL_DEFAULT_DISPLAY) failed (" + EglErrorName(eglGetError()) + ")";
    }
    EGLContext context = EGL_NO_CONTEXT;
    if (display != EGL_NO_DISPLAY && CreateOnDisplay(display, context, why)) {
      MarkDisplayUsed(display);
      impl_->display = display;
      impl_->context = context;
      platform_ = platform;
      break;
    }
    attempts += (attempts.empty() ? "" : "; ") + platform + ": " + why;
  }
  if (impl_->context == EGL_NO_CONTEXT)
    throw RenderError("cannot create an OpenGL ES 3 context with EGL (" +
                      (client_extensions == nullptr ? std::string("no EGL client extensions; ")
                                                    : std::string()) +
                      "tried " + attempts + ")");

  const auto gl_string = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  description_ = gl_string(GL_RENDERER) + ", " + gl_string(GL_VERSION);
}

EglContext::~EglContext() {
  if (impl_->context == EGL_NO_CONTEXT) return;
  if (eglGetCurrentContext() == impl_->context)
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(impl_->display, impl_->context);
  MarkContextGone(impl_->display);
}

void EglContext::Release() {
  if (eglGetCurrentContext() == impl_->context)
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

void EglContext::MakeCurrent() {
  if (eglGetCurrentContext() == impl_->context) return;
  eglBindAPI(EGL_OPENGL_ES_API);
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw RenderError("eglMakeCurrent failed (" + EglErrorName(eglGetError()) +
                      "); is the context current on another thread?");
}

}  // namespace motive
