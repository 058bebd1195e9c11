// The 2-D drawing of an overlay on an OverlayLayer with OpenCV: world
// polylines projected through the camera, strokes in 1/16 pixel over a dark
// edge (crosses, dashes), antialiased and, when translucent, laid over at
// their opacity; and the sizes of lines and fonts at the picture's height.
#pragma once

#include "reasoning/types.h"
#include "render/overlay_layer.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace motive {

/// Strokes are drawn with cv::polylines in 1/16 pixel.
inline constexpr int kSubpixelBits = 4;

/// Line widths and font scales as drawn at 480 pixels high, at the picture's height.
struct OverlayScale {
  double scale = 1.0;  ///< image height / 480
  int Thickness(double at_480) const { return std::max(1, static_cast<int>(std::lround(at_480 * scale))); }
  double FontScale(double at_480) const { return std::max(0.25, at_480 * scale); }
};

/// `bgr` opaque, for drawing on a layer.
inline cv::Scalar Opaque(const cv::Scalar& bgr) { return cv::Scalar(bgr[0], bgr[1], bgr[2], 255); }

/// `color` darkened to `factor` of its brightness.
inline cv::Scalar Darker(const cv::Scalar& color, double factor) {
  return cv::Scalar(color[0] * factor, color[1] * factor, color[2] * factor);
}

/// The pixel of a world point in front of the camera, near enough to the
/// picture to draw at; nullopt otherwise.
std::optional<Eigen::Vector2d> DrawablePixel(const CameraFrame& camera, const Eigen::Vector3d& p_W);

/// A pixel position in 1/16 pixel.
cv::Point Subpixel(const Eigen::Vector2d& uv);

/// Strokes in pixels (runs of points in 1/16 pixel), antialiased, over a
/// dark edge when `edged`; a translucent one is drawn opaque on
/// `translucent` (a clear layer, left clear again) and laid over at its opacity.
void DrawStrokes(OverlayLayer& layer, const std::vector<std::vector<cv::Point>>& strokes, const cv::Scalar& bgr,
                 double alpha, int thickness, OverlayLayer& translucent, bool edged = true);

/// A world polyline through the camera, drawn as DrawStrokes draws; split
/// where a point is behind the camera. `scratch` is reused between calls.
void DrawWorldPolyline(OverlayLayer& layer, const CameraFrame& camera, const std::vector<Eigen::Vector3d>& points_W,
                       const cv::Scalar& bgr, double alpha, int thickness, std::vector<cv::Point>& scratch,
                       OverlayLayer& translucent, bool edged = true);

/// An × of half-width `half` pixels centred on `uv`.
std::vector<std::vector<cv::Point>> CrossStrokes(const Eigen::Vector2d& uv, double half);

/// The dashes of the segment a-b within the picture (`size`, widened by
/// `margin`), from a: `dash` pixels drawn, `gap` left out.
std::vector<std::vector<cv::Point>> DashStrokes(Eigen::Vector2d a, Eigen::Vector2d b, cv::Size size, double margin,
                                                double dash, double gap);

}  // namespace motive
