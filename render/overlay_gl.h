// The GL side of an overlay: its Renderer, started early on a thread of its
// own (PendingRenderer) or on first use (LazyRenderer), and the translucent
// 3-D layer (hulls, ghosts at s and q) rendered once per change of what it
// shows and copied into every frame (GlLayerCache).
#pragma once

#include "render/overlay_layer.h"
#include "render/scene_renderer.h"

#include <opencv2/core.hpp>

#include <functional>
#include <future>
#include <memory>
#include <vector>

namespace motive {

/// A Renderer being made on a thread of its own: loading the GL driver and
/// compiling shaders is the dearest step before an overlay's first frame,
/// and a caller can start it before reading and opening everything else.
class PendingRenderer {
 public:
  /// Starts the thread (the renderer is warmed up and its context released).
  explicit PendingRenderer(const RendererOptions& options);
  /// Waits for the renderer; rethrows its RenderError. Once only.
  std::unique_ptr<Renderer> Take();
  const RendererOptions& options() const { return options_; }

 private:
  RendererOptions options_;
  std::future<std::unique_ptr<Renderer>> future_;
};

/// A painter's Renderer: the one `pending` makes, waited for on first use,
/// else one made on first use. A failed start is not tried again.
class LazyRenderer {
 public:
  LazyRenderer() = default;
  LazyRenderer(const RendererOptions& options, std::shared_ptr<PendingRenderer> pending);
  /// The renderer; throws RenderError when GL could not start (on every call after too).
  Renderer& Get();

 private:
  RendererOptions options_;
  std::shared_ptr<PendingRenderer> pending_;
  std::unique_ptr<Renderer> renderer_;
  bool failed_ = false;
};

/// The translucent 3-D layer of the segments in focus, premultiplied, kept
/// with the box where it is not transparent: rendered again only when the
/// focus changes, or the frame under a moving camera.
class GlLayerCache {
 public:
  /// Puts the layer of `focus` at `frame` on `layer`, which must still be
  /// transparent there (it is the first thing drawn over the picture);
  /// `render` renders it (premultiplied CV_8UC4, over a transparent
  /// background) when the cached one does not show the same. Throws
  /// std::invalid_argument when `layer` is not the picture's size.
  void Put(int frame, const std::vector<int>& focus, bool moving_camera, const std::function<void(cv::Mat&)>& render,
           OverlayLayer& layer);

 private:
  bool valid_ = false;
  std::vector<int> focus_;
  int frame_ = -1;
  cv::Mat picture_;  ///< CV_8UC4 premultiplied
  cv::Rect box_;
};

}  // namespace motive
