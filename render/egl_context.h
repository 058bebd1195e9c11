// An off-screen OpenGL ES 3.0 context through EGL, with no window and no
// pbuffer: rendering goes into framebuffer objects (EGL_KHR_surfaceless_context).
//
// The platform is chosen automatically: the EGL device platform on a real GPU
// (EGL_EXT_platform_device), else Mesa's surfaceless platform (llvmpipe on a
// machine without a GPU), else eglGetDisplay(EGL_DEFAULT_DISPLAY). The
// environment variable MOTIVE_EGL_PLATFORM=device|surfaceless|default forces
// one.
//
// llvmpipe rasterizes the contexts of one display one frame at a time (one
// rasterizer per screen, LP_NUM_THREADS threads). So a context made while
// another is alive on the surfaceless display goes to the display of Mesa's
// software device where that has fewer contexts: two threads then draw at
// the same time (the pixels are the same on either display).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace motive {

/// Any failure to create a context or to draw. The message says what was
/// tried and what EGL or GL reported.
struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One EGL display + OpenGL ES 3 context. Use it from one thread at a time
/// (make one per thread); MakeCurrent() binds it to the calling thread.
class EglContext {
 public:
  /// Creates the display and context; throws RenderError listing the
  /// platforms tried and EGL's error for each.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (cheap when it is).
  void MakeCurrent();
  /// Unbinds this context from the calling thread, if it is current there,
  /// so that another thread can make it current.
  void Release();

  /// "device", "surfaceless" or "default": the platform that worked.
  const std::string& platform() const { return platform_; }
  /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa".
  const std::string& description() const { return description_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string platform_;
  std::string description_;
};

}  // namespace motive
