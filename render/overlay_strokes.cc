// 2-D drawing on an overlay layer (render/overlay_strokes.h).
#include "render/overlay_strokes.h"

#include "render/scene_renderer.h"

#include <opencv2/imgproc.hpp>

namespace motive {

std::optional<Eigen::Vector2d> DrawablePixel(const CameraFrame& camera, const Eigen::Vector3d& p_W) {
  const auto uv = ProjectToPixel(camera, p_W);
  if (!uv || std::abs(uv->x()) > 1e5 || std::abs(uv->y()) > 1e5) return std::nullopt;
  return uv;
}

cv::Point Subpixel(const Eigen::Vector2d& uv) {
  constexpr double kScale = 1 << kSubpixelBits;
  return cv::Point(static_cast<int>(std::lround(uv.x() * kScale)), static_cast<int>(std::lround(uv.y() * kScale)));
}

void DrawStrokes(OverlayLayer& layer, const std::vector<std::vector<cv::Point>>& strokes, const cv::Scalar& bgr,
                 double alpha, int thickness, OverlayLayer& translucent, bool edged) {
  cv::Rect box;
  for (const auto& run : strokes)
    for (const auto& q : run) {
      const cv::Rect pixel(q.x >> kSubpixelBits, q.y >> kSubpixelBits, 1, 1);
      box = box.area() == 0 ? pixel : (box | pixel);
    }
  const int margin = thickness + 2;
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, layer.width(), layer.height());
  if (strokes.empty() || box.area() <= 0) return;
  layer.Touch(box);
  OverlayLayer* target = &layer;
  if (alpha < 0.99) {
    if (translucent.width() != layer.width() || translucent.height() != layer.height())
      translucent.Reset(layer.width(), layer.height());
    translucent.Touch(box);
    target = &translucent;
  }
  if (edged)
    cv::polylines(target->pixels(), strokes, false, cv::Scalar(25, 25, 25, 255), thickness + 2, cv::LINE_AA,
                  kSubpixelBits);
  cv::polylines(target->pixels(), strokes, false, Opaque(bgr), thickness, cv::LINE_AA, kSubpixelBits);
  if (target != &layer) {
    layer.DrawWithOpacity(translucent, alpha);
    translucent.Clear();
  }
}

void DrawWorldPolyline(OverlayLayer& layer, const CameraFrame& camera, const std::vector<Eigen::Vector3d>& points_W,
                       const cv::Scalar& bgr, double alpha, int thickness, std::vector<cv::Point>& scratch,
                       OverlayLayer& translucent, bool edged) {
  std::vector<std::vector<cv::Point>> runs;
  scratch.clear();
  const auto flush = [&] {
    if (scratch.size() >= 2) runs.push_back(scratch);
    scratch.clear();
  };
  for (const auto& p_W : points_W) {
    const auto uv = DrawablePixel(camera, p_W);
    if (!uv) {
      flush();
      continue;
    }
    scratch.push_back(Subpixel(*uv));
  }
  flush();
  DrawStrokes(layer, runs, bgr, alpha, thickness, translucent, edged);
}

std::vector<std::vector<cv::Point>> CrossStrokes(const Eigen::Vector2d& uv, double half) {
  return {{Subpixel(uv + Eigen::Vector2d(-half, -half)), Subpixel(uv + Eigen::Vector2d(half, half))},
          {Subpixel(uv + Eigen::Vector2d(-half, half)), Subpixel(uv + Eigen::Vector2d(half, -half))}};
}

std::vector<std::vector<cv::Point>> DashStrokes(Eigen::Vector2d a, Eigen::Vector2d b, cv::Size size, double margin,
                                                double dash, double gap) {
  // Liang-Barsky: clip a-b to the widened picture.
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() + margin, size.width - 1 + margin - a.x(), a.y() + margin, size.height - 1 + margin - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return {};
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return {};
  }
  const double length = d.norm();
  std::vector<std::vector<cv::Point>> strokes;
  if (length <= 0.0) return strokes;
  const Eigen::Vector2d step = d / length;
  const double period = dash + gap;
  // Dashes keep their places along a-b however it is clipped.
  for (double s = std::floor(t0 * length / period) * period; s < t1 * length; s += period) {
    const double begin = std::max(s, t0 * length), end = std::min(s + dash, t1 * length);
    if (end > begin) strokes.push_back({Subpixel(a + begin * step), Subpixel(a + end * step)});
  }
  return strokes;
}

}  // namespace motive
