// The GL side of an overlay (render/overlay_gl.h).
#include "render/overlay_gl.h"

#include <pthread.h>

#include <algorithm>
#include <stdexcept>

namespace motive {

PendingRenderer::PendingRenderer(const RendererOptions& options)
    : options_(options), future_(std::async(std::launch::async, [options] {
        pthread_setname_np(pthread_self(), "motive-gl-start");  // for top and perf
        auto renderer = std::make_unique<Renderer>(options);
        renderer->WarmUp();
        renderer->ReleaseContext();  // the painter's thread binds it
        return renderer;
      })) {}

std::unique_ptr<Renderer> PendingRenderer::Take() {
  if (!future_.valid()) throw RenderError("overlay: the pending renderer was taken already");
  return future_.get();
}

LazyRenderer::LazyRenderer(const RendererOptions& options, std::shared_ptr<PendingRenderer> pending)
    : options_(options), pending_(std::move(pending)) {}

Renderer& LazyRenderer::Get() {
  if (renderer_) return *renderer_;
  if (failed_) throw RenderError("overlay: GL did not start (the first attempt said why)");
  try {
    // get() rethrows the RenderError of a failed start.
    renderer_ = pending_ ? pending_->Take() : std::make_unique<Renderer>(options_);
    pending_.reset();
  } catch (...) {
    failed_ = true;
    throw;
  }
  return *renderer_;
}

void GlLayerCache::Put(int frame, const std::vector<int>& focus, bool moving_camera,
                       const std::function<void(cv::Mat&)>& render, OverlayLayer& layer) {
  if (!valid_ || focus_ != focus || (moving_camera && frame_ != frame)) {
    // One render over a transparent background gives the premultiplied
    // colour and the coverage that GL's blending accumulated.
    render(picture_);
    int x0 = picture_.cols, x1 = -1, y0 = picture_.rows, y1 = -1;
    for (int y = 0; y < picture_.rows; ++y) {
      const uchar* p = picture_.ptr<uchar>(y);
      for (int x = 0; x < picture_.cols; ++x, p += 4) {
        if ((p[0] | p[1] | p[2] | p[3]) != 0) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
      }
    }
    box_ = x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    valid_ = true;
    focus_ = focus;
    frame_ = frame;
  }
  if (box_.area() <= 0) return;
  if (layer.width() != picture_.cols || layer.height() != picture_.rows)
    throw std::invalid_argument("overlay: the layer is not the picture's size");
  picture_(box_).copyTo(layer.pixels()(box_));
  layer.Touch(box_);
}

}  // namespace motive
