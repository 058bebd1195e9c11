// An overlay drawn on its own, to be composited over a picture afterwards:
// over a BGR image (pictures, videos that are decoded to BGR) or straight
// over a decoded Y'CbCr 4:2:0 video frame, so that an overlay video needs no
// colour conversion of the frames at all (what ffmpeg's overlay filter does).
//
// The layer keeps, per row, the span of columns that drawing marked
// (Touch); everything outside the spans is transparent. Compositing and
// clearing visit only the spans: an overlay covering a fifth of the picture
// costs about a fifth of a full pass.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace motive {

/// A video's Y'CbCr matrix by the luma weights of red and blue, in limited
/// ("TV") range: luma 16-235, chroma 16-240 around 128.
struct YuvMatrix {
  double kr = 0.299;   ///< BT.601; BT.709: 0.2126; BT.2020: 0.2627
  double kb = 0.114;   ///< BT.601; BT.709: 0.0722; BT.2020: 0.0593
};

/// The planes of an 8-bit Y'CbCr 4:2:0 picture (not owned): luma
/// width×height, each chroma plane (width/2)×(height/2); width and height even.
struct Yuv420Planes {
  uint8_t* y = nullptr;
  uint8_t* u = nullptr;  ///< Cb
  uint8_t* v = nullptr;  ///< Cr
  int y_stride = 0, u_stride = 0, v_stride = 0;
  int width = 0, height = 0;
};

class OverlaySprite;

/// 8-bit BGR (CV_8UC3) into limited-range Y'CbCr 4:2:0 planes of its size
/// through `matrix`, each chroma sample from the mean of its 2×2 block: the
/// composite of an opaque layer, rounded to the nearest level (swscale's
/// conversion truncates, a level low). Throws std::invalid_argument for
/// other sizes or types.
void BgrToYuv420(const cv::Mat& bgr, const Yuv420Planes& out, const YuvMatrix& matrix);

/// Premultiplied blue, green, red and alpha (CV_8UC4) the size of the picture.
class OverlayLayer {
 public:
  /// Makes the layer width×height and wholly transparent (allocates only
  /// when the size changes; else clears what was drawn).
  void Reset(int width, int height);
  /// Makes the layer transparent again, clearing only the spans drawn on.
  void Clear();

  int width() const { return pixels_.cols; }
  int height() const { return pixels_.rows; }
  /// The pixels, to draw on with OpenCV (colours with alpha 255: its
  /// antialiased drawing then blends all four channels, which is the
  /// premultiplied "over"). Touch what you draw on.
  cv::Mat& pixels() { return pixels_; }
  const cv::Mat& pixels() const { return pixels_; }
  /// Marks `rect` (clipped to the layer) as drawn on.
  void Touch(const cv::Rect& rect);
  /// The drawn columns of row y, [begin, end); empty when begin >= end.
  int span_begin(int y) const { return begin_[static_cast<size_t>(y)]; }
  int span_end(int y) const { return end_[static_cast<size_t>(y)]; }
  /// The fraction of the picture inside the spans.
  double SpanFraction() const;
  /// True when every pixel outside the spans is transparent: what Touch
  /// must guarantee (for tests).
  bool TransparentOutsideSpans() const;
  /// True when nothing has been drawn within `rect` (by the spans).
  bool IsClear(const cv::Rect& rect) const;

  /// Darkens what is under `rect` (the picture and the layer so far) to
  /// `keep` of its brightness.
  void Shade(cv::Rect rect, double keep);
  /// Draws `color` through an 8-bit coverage mask (255: opaque) whose
  /// top-left corner goes to `top_left`.
  void BlendCoverage(const cv::Mat& coverage, cv::Point top_left, const cv::Scalar& color);
  /// Draws a premultiplied BGRA picture (CV_8UC4; e.g. a sprite made with
  /// BlendCoverage on a layer of its own) over the layer, its top-left
  /// corner at `top_left`.
  void DrawPremultiplied(const cv::Mat& bgra, cv::Point top_left);
  /// Draws a sprite (made from a layer of this size) over the layer.
  void Draw(const OverlaySprite& sprite);
  /// Draws another layer of this size over this one at `opacity` (0-1),
  /// visiting the other's spans only.
  void DrawWithOpacity(const OverlayLayer& top, double opacity);

  /// picture = picture·(1 − alpha) + layer, in place (CV_8UC3 of the layer's size).
  void CompositeOver(cv::Mat& bgr) const;
  /// The same over a 4:2:0 picture of the layer's size: the layer's colours
  /// through `matrix`, each chroma sample from the mean of its 2×2 block.
  void CompositeOver(const Yuv420Planes& picture, const YuvMatrix& matrix) const;

 private:
  cv::Mat pixels_;
  std::vector<int> begin_, end_;
};

/// A premultiplied picture kept as the runs of its pixels that are not
/// transparent: drawn over a layer at a cost in proportion to what it
/// covers, not to its box. For what does not change from frame to frame
/// (region outlines under a fixed camera).
class OverlaySprite {
 public:
  /// The drawn pixels of `layer`.
  static OverlaySprite From(const OverlayLayer& layer);
  bool empty() const { return runs_.empty(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  friend class OverlayLayer;
  struct Run {
    int y, x, length;
    size_t offset;  ///< into pixels_, in bytes
  };
  std::vector<Run> runs_;
  std::vector<uint8_t> pixels_;
  int width_ = 0, height_ = 0;
};

/// A strip laid at 80 % over what the layer holds (the timeline's, the
/// recognition strip's), prepared once from its BGR picture.
class TranslucentStrip {
 public:
  TranslucentStrip() = default;
  explicit TranslucentStrip(const cv::Mat& bgr);
  /// Lays the strip at `rect` (of its size) and touches it: copied where the
  /// layer is clear there, else blended over what is drawn.
  void Lay(OverlayLayer& layer, const cv::Rect& rect) const;

 private:
  cv::Mat opaque_;      ///< with alpha
  cv::Mat over_clear_;  ///< as drawn over a clear layer (premultiplied, 80 %)
};

}  // namespace motive
