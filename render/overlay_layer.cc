#include "render/overlay_layer.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace motive {
namespace {

std::string SizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

inline uint8_t Clamp255(int value) { return static_cast<uint8_t>(std::clamp(value, 0, 255)); }

// Two transparent pixels at once: most of a span is empty.
inline bool BothTransparent(const uint8_t* p) {
  uint64_t two;
  std::memcpy(&two, p, sizeof two);
  return (two & 0xff000000ff000000ull) == 0;
}

}  // namespace

void OverlayLayer::Reset(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("overlay layer: size " + SizeText(width, height));
  if (pixels_.cols == width && pixels_.rows == height) {
    Clear();
    return;
  }
  pixels_ = cv::Mat::zeros(height, width, CV_8UC4);
  begin_.assign(static_cast<size_t>(height), width);
  end_.assign(static_cast<size_t>(height), 0);
}

void OverlayLayer::Clear() {
  for (int y = 0; y < pixels_.rows; ++y) {
    int& b = begin_[static_cast<size_t>(y)];
    int& e = end_[static_cast<size_t>(y)];
    if (b < e) std::memset(pixels_.ptr<uint8_t>(y) + 4 * b, 0, static_cast<size_t>(4 * (e - b)));
    b = pixels_.cols;
    e = 0;
  }
}

void OverlayLayer::Touch(const cv::Rect& rect) {
  const cv::Rect r = rect & cv::Rect(0, 0, pixels_.cols, pixels_.rows);
  if (r.area() <= 0) return;
  for (int y = r.y; y < r.y + r.height; ++y) {
    int& b = begin_[static_cast<size_t>(y)];
    int& e = end_[static_cast<size_t>(y)];
    b = std::min(b, r.x);
    e = std::max(e, r.x + r.width);
  }
}

double OverlayLayer::SpanFraction() const {
  if (pixels_.empty()) return 0.0;
  double covered = 0;
  for (int y = 0; y < pixels_.rows; ++y) covered += std::max(0, end_[static_cast<size_t>(y)] - begin_[static_cast<size_t>(y)]);
  return covered / static_cast<double>(pixels_.total());
}

bool OverlayLayer::TransparentOutsideSpans() const {
  for (int y = 0; y < pixels_.rows; ++y) {
    const uint8_t* row = pixels_.ptr<uint8_t>(y);
    const int b = begin_[static_cast<size_t>(y)], e = end_[static_cast<size_t>(y)];
    for (int x = 0; x < pixels_.cols; ++x) {
      if (b <= x && x < e) continue;
      const uint8_t* p = row + 4 * x;
      if (p[0] != 0 || p[1] != 0 || p[2] != 0 || p[3] != 0) return false;
    }
  }
  return true;
}

bool OverlayLayer::IsClear(const cv::Rect& rect) const {
  const cv::Rect r = rect & cv::Rect(0, 0, pixels_.cols, pixels_.rows);
  for (int y = r.y; y < r.y + r.height; ++y)
    if (begin_[static_cast<size_t>(y)] < r.x + r.width && end_[static_cast<size_t>(y)] > r.x) return false;
  return true;
}

OverlaySprite OverlaySprite::From(const OverlayLayer& layer) {
  OverlaySprite sprite;
  sprite.width_ = layer.width();
  sprite.height_ = layer.height();
  constexpr int kGap = 4;  // transparent pixels within a run rather than a new run
  for (int y = 0; y < layer.height(); ++y) {
    const uint8_t* row = layer.pixels().ptr<uint8_t>(y);
    const int end = layer.span_end(y);
    for (int x = layer.span_begin(y); x < end;) {
      if (row[4 * x + 3] == 0) {
        ++x;
        continue;
      }
      int last = x, gap = 0;
      for (int u = x + 1; u < end && gap <= kGap; ++u) {
        if (row[4 * u + 3] != 0) {
          last = u;
          gap = 0;
        } else {
          ++gap;
        }
      }
      const int length = last - x + 1;
      sprite.runs_.push_back({y, x, length, sprite.pixels_.size()});
      sprite.pixels_.insert(sprite.pixels_.end(), row + 4 * x, row + 4 * (x + length));
      x = last + 1;
    }
  }
  return sprite;
}

void OverlayLayer::Draw(const OverlaySprite& sprite) {
  if (sprite.width_ != pixels_.cols || sprite.height_ != pixels_.rows)
    throw std::invalid_argument("overlay layer: a " + SizeText(sprite.width_, sprite.height_) +
                                " sprite over a " + SizeText(pixels_.cols, pixels_.rows) + " layer");
  for (const OverlaySprite::Run& run : sprite.runs_) {
    int& b = begin_[static_cast<size_t>(run.y)];
    int& e = end_[static_cast<size_t>(run.y)];
    b = std::min(b, run.x);
    e = std::max(e, run.x + run.length);
    const uint8_t* s = sprite.pixels_.data() + run.offset;
    uint8_t* p = pixels_.ptr<uint8_t>(run.y) + 4 * run.x;
    for (int x = 0; x < run.length; ++x, p += 4, s += 4) {
      const int a = s[3];
      if (a == 0) continue;
      if (a == 255 || p[3] == 0) {
        std::memcpy(p, s, 4);
        continue;
      }
      for (int ch = 0; ch < 4; ++ch) p[ch] = Clamp255(s[ch] + (p[ch] * (255 - a) + 127) / 255);
    }
  }
}

void OverlayLayer::Shade(cv::Rect rect, double keep) {
  rect &= cv::Rect(0, 0, pixels_.cols, pixels_.rows);
  if (rect.area() <= 0) return;
  Touch(rect);
  const int k = static_cast<int>(std::lround(std::clamp(keep, 0.0, 1.0) * 256));
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    uint8_t* p = pixels_.ptr<uint8_t>(y) + 4 * rect.x;
    for (int x = 0; x < rect.width; ++x, p += 4) {
      p[0] = static_cast<uint8_t>((p[0] * k + 128) >> 8);
      p[1] = static_cast<uint8_t>((p[1] * k + 128) >> 8);
      p[2] = static_cast<uint8_t>((p[2] * k + 128) >> 8);
      p[3] = static_cast<uint8_t>(255 - (((255 - p[3]) * k + 128) >> 8));
    }
  }
}

void OverlayLayer::BlendCoverage(const cv::Mat& coverage, cv::Point top_left, const cv::Scalar& color) {
  const cv::Rect target = cv::Rect(top_left, coverage.size()) & cv::Rect(0, 0, pixels_.cols, pixels_.rows);
  if (target.area() <= 0) return;
  Touch(target);
  const int c[4] = {static_cast<int>(color[0]), static_cast<int>(color[1]), static_cast<int>(color[2]), 255};
  for (int y = target.y; y < target.y + target.height; ++y) {
    const uint8_t* a = coverage.ptr<uint8_t>(y - top_left.y) + (target.x - top_left.x);
    uint8_t* p = pixels_.ptr<uint8_t>(y) + 4 * target.x;
    for (int x = 0; x < target.width; ++x, p += 4) {
      const int w = a[x];
      if (w == 0) continue;
      for (int ch = 0; ch < 4; ++ch) p[ch] = static_cast<uint8_t>(p[ch] + ((c[ch] - p[ch]) * w + 127) / 255);
    }
  }
}

void OverlayLayer::DrawPremultiplied(const cv::Mat& bgra, cv::Point top_left) {
  if (bgra.type() != CV_8UC4) throw std::invalid_argument("overlay layer: a premultiplied picture must be 8-bit BGRA");
  const cv::Rect target = cv::Rect(top_left, bgra.size()) & cv::Rect(0, 0, pixels_.cols, pixels_.rows);
  if (target.area() <= 0) return;
  Touch(target);
  for (int y = target.y; y < target.y + target.height; ++y) {
    const uint8_t* s = bgra.ptr<uint8_t>(y - top_left.y) + 4 * (target.x - top_left.x);
    uint8_t* p = pixels_.ptr<uint8_t>(y) + 4 * target.x;
    for (int x = 0; x < target.width; ++x, p += 4, s += 4) {
      const int a = s[3];
      if (a == 0) continue;
      if (a == 255) {
        std::memcpy(p, s, 4);
        continue;
      }
      for (int ch = 0; ch < 4; ++ch) p[ch] = Clamp255(s[ch] + (p[ch] * (255 - a) + 127) / 255);
    }
  }
}

void OverlayLayer::CompositeOver(cv::Mat& bgr) const {
  if (bgr.type() != CV_8UC3 || bgr.cols != pixels_.cols || bgr.rows != pixels_.rows)
    throw std::invalid_argument("overlay layer: cannot composite a " + SizeText(pixels_.cols, pixels_.rows) +
                                " layer over a " + SizeText(bgr.cols, bgr.rows) + " picture with " +
                                std::to_string(bgr.channels()) + " channels");
  for (int y = 0; y < pixels_.rows; ++y) {
    const int b = begin_[static_cast<size_t>(y)], e = end_[static_cast<size_t>(y)];
    const uint8_t* l = pixels_.ptr<uint8_t>(y);
    uint8_t* p = bgr.ptr<uint8_t>(y);
    for (int x = b; x < e; ++x) {
      if (x + 1 < e && BothTransparent(l + 4 * x)) {
        ++x;
        continue;
      }
      const uint8_t* q = l + 4 * x;
      const int keep = 255 - q[3];
      if (q[3] == 0) continue;
      uint8_t* o = p + 3 * x;
      for (int ch = 0; ch < 3; ++ch) o[ch] = Clamp255((o[ch] * keep + 127) / 255 + q[ch]);
    }
  }
}

namespace {

// The composite's coefficients, for premultiplied colour L and alpha a over
// what is there (Y0, C0). Limited range: with E = kr R + kg G + kb B,
// Y' = 16 + 219/255 E, Cb = 128 + 224/255 (B - E) / (2 (1 - kb)),
// Cr = 128 + 224/255 (R - E) / (2 (1 - kr)). Then
//   Y = Y0 (1 - a/255) + 16 a/255 + 219/255 (kr Lr + kg Lg + kb Lb),
// and each chroma sample is the same over its 2×2 block with the sums of
// alpha (A, up to 1020) and colour: C = C0 (1 - A/1020) + 128 A/1020 +
// 224/1020 (c · colour sums).
struct YuvBlend {
  explicit YuvBlend(const YuvMatrix& m) {
    const float kr = static_cast<float>(m.kr), kb = static_cast<float>(m.kb), kg = 1.0f - kr - kb;
    y_r = 219.0f / 255 * kr;
    y_g = 219.0f / 255 * kg;
    y_b = 219.0f / 255 * kb;
    u_r = 224.0f / 1020 * (-kr / (2 * (1 - kb)));
    u_g = 224.0f / 1020 * (-kg / (2 * (1 - kb)));
    u_b = 224.0f / 1020 * 0.5f;
    v_r = 224.0f / 1020 * 0.5f;
    v_g = 224.0f / 1020 * (-kg / (2 * (1 - kr)));
    v_b = 224.0f / 1020 * (-kb / (2 * (1 - kr)));
  }
  float y_r, y_g, y_b, u_r, u_g, u_b, v_r, v_g, v_b;

  uint8_t Luma(int y0, int b, int g, int r, int a) const {
    const float value = y0 - y0 * a * (1.0f / 255) + a * (16.0f / 255) + y_r * r + y_g * g + y_b * b;
    return Clamp255(static_cast<int>(std::lround(value)));
  }
  static uint8_t Chroma(int c0, int alpha, float colour) {
    const float value = c0 - c0 * alpha * (1.0f / 1020) + alpha * (128.0f / 1020) + colour;
    return Clamp255(static_cast<int>(std::lround(value)));
  }

  // Columns [x, x + 2) of a row pair (scalar: the spans' ends).
  void Block(const uint8_t* l0, const uint8_t* l1, uint8_t* luma0, uint8_t* luma1, uint8_t* cb, uint8_t* cr,
             int x) const {
    const uint8_t* q[4] = {l0 + 4 * x, l0 + 4 * x + 4, l1 + 4 * x, l1 + 4 * x + 4};
    uint8_t* luma[4] = {luma0 + x, luma0 + x + 1, luma1 + x, luma1 + x + 1};
    int alpha = 0, red = 0, green = 0, blue = 0;
    for (int k = 0; k < 4; ++k) {
      const int a = q[k][3];
      if (a == 0) continue;
      alpha += a;
      blue += q[k][0];
      green += q[k][1];
      red += q[k][2];
      *luma[k] = Luma(*luma[k], q[k][0], q[k][1], q[k][2], a);
    }
    if (alpha == 0) return;
    const int c = x / 2;
    cb[c] = Chroma(cb[c], alpha, u_r * red + u_g * green + u_b * blue);
    cr[c] = Chroma(cr[c], alpha, v_r * red + v_g * green + v_b * blue);
  }

#if CV_SIMD128
  // Columns [x, x + 16) of a row pair, 8 chroma samples.
  void Chunk(const uint8_t* l0, const uint8_t* l1, uint8_t* luma0, uint8_t* luma1, uint8_t* cb, uint8_t* cr,
             int x) const {
    using namespace cv;
    v_uint8x16 b0, g0, r0, a0, b1, g1, r1, a1;
    v_load_deinterleave(l0 + 4 * x, b0, g0, r0, a0);
    v_load_deinterleave(l1 + 4 * x, b1, g1, r1, a1);
    const v_uint8x16 zero = v_setzero_u8();
    if (!v_check_any((a0 | a1) != zero)) return;
    BlendLuma(luma0 + x, b0, g0, r0, a0);
    BlendLuma(luma1 + x, b1, g1, r1, a1);
    // Sums over 2×2 blocks: the two bytes of each 16-bit lane, both rows.
    const auto pairs = [](const v_uint8x16& top, const v_uint8x16& bottom) {
      const v_uint16x8 t = v_reinterpret_as_u16(top), u = v_reinterpret_as_u16(bottom);
      const v_uint16x8 low = v_setall_u16(0xff);
      return (t & low) + (t >> 8) + (u & low) + (u >> 8);
    };
    const v_uint16x8 sa = pairs(a0, a1), sb = pairs(b0, b1), sg = pairs(g0, g1), sr = pairs(r0, r1);
    BlendChroma(cb + x / 2, sa, sb, sg, sr, u_r, u_g, u_b);
    BlendChroma(cr + x / 2, sa, sb, sg, sr, v_r, v_g, v_b);
  }

  static void Floats(const cv::v_uint16x8& v, cv::v_float32x4& low, cv::v_float32x4& high) {
    cv::v_uint32x4 l, h;
    cv::v_expand(v, l, h);
    low = cv::v_cvt_f32(cv::v_reinterpret_as_s32(l));
    high = cv::v_cvt_f32(cv::v_reinterpret_as_s32(h));
  }

  void BlendLuma(uint8_t* luma, const cv::v_uint8x16& b, const cv::v_uint8x16& g, const cv::v_uint8x16& r,
                 const cv::v_uint8x16& a) const {
    using namespace cv;
    v_uint16x8 y16[2], b16[2], g16[2], r16[2], a16[2];
    v_expand(v_load(luma), y16[0], y16[1]);
    v_expand(b, b16[0], b16[1]);
    v_expand(g, g16[0], g16[1]);
    v_expand(r, r16[0], r16[1]);
    v_expand(a, a16[0], a16[1]);
    v_int16x8 out[2];
    for (int h = 0; h < 2; ++h) {
      v_float32x4 y[2], bf[2], gf[2], rf[2], af[2];
      Floats(y16[h], y[0], y[1]);
      Floats(b16[h], bf[0], bf[1]);
      Floats(g16[h], gf[0], gf[1]);
      Floats(r16[h], rf[0], rf[1]);
      Floats(a16[h], af[0], af[1]);
      v_int32x4 rounded[2];
      for (int k = 0; k < 2; ++k) {
        v_float32x4 value = y[k] - y[k] * af[k] * v_setall_f32(1.0f / 255);
        value = v_muladd(af[k], v_setall_f32(16.0f / 255), value);
        value = v_muladd(rf[k], v_setall_f32(y_r), value);
        value = v_muladd(gf[k], v_setall_f32(y_g), value);
        value = v_muladd(bf[k], v_setall_f32(y_b), value);
        rounded[k] = v_round(value);
      }
      out[h] = v_pack(rounded[0], rounded[1]);
    }
    v_store(luma, v_pack_u(out[0], out[1]));
  }

  static void BlendChroma(uint8_t* chroma, const cv::v_uint16x8& sa, const cv::v_uint16x8& sb,
                          const cv::v_uint16x8& sg, const cv::v_uint16x8& sr, float cr_, float cg_, float cb_) {
    using namespace cv;
    v_float32x4 c[2], a[2], b[2], g[2], r[2];
    Floats(v_load_expand(chroma), c[0], c[1]);
    Floats(sa, a[0], a[1]);
    Floats(sb, b[0], b[1]);
    Floats(sg, g[0], g[1]);
    Floats(sr, r[0], r[1]);
    v_int32x4 rounded[2];
    for (int k = 0; k < 2; ++k) {
      v_float32x4 value = c[k] - c[k] * a[k] * v_setall_f32(1.0f / 1020);
      value = v_muladd(a[k], v_setall_f32(128.0f / 1020), value);
      value = v_muladd(r[k], v_setall_f32(cr_), value);
      value = v_muladd(g[k], v_setall_f32(cg_), value);
      value = v_muladd(b[k], v_setall_f32(cb_), value);
      rounded[k] = v_round(value);
    }
    const v_int16x8 packed = v_pack(rounded[0], rounded[1]);
    v_pack_u_store(chroma, packed);
  }
#endif
};

}  // namespace

void OverlayLayer::CompositeOver(const Yuv420Planes& picture, const YuvMatrix& matrix) const {
  if (picture.width != pixels_.cols || picture.height != pixels_.rows || picture.width % 2 != 0 ||
      picture.height % 2 != 0)
    throw std::invalid_argument("overlay layer: cannot composite a " + SizeText(pixels_.cols, pixels_.rows) +
                                " layer over a " + SizeText(picture.width, picture.height) + " 4:2:0 picture");
  const YuvBlend blend(matrix);
  const int width = pixels_.cols;
  for (int cy = 0; cy < pixels_.rows / 2; ++cy) {
    const int y0 = 2 * cy, y1 = y0 + 1;
    int x = std::min(begin_[static_cast<size_t>(y0)], begin_[static_cast<size_t>(y1)]) & ~1;
    const int e = std::max(end_[static_cast<size_t>(y0)], end_[static_cast<size_t>(y1)]);
    if (x >= e) continue;
    const uint8_t* l0 = pixels_.ptr<uint8_t>(y0);
    const uint8_t* l1 = pixels_.ptr<uint8_t>(y1);
    uint8_t* luma0 = picture.y + static_cast<ptrdiff_t>(y0) * picture.y_stride;
    uint8_t* luma1 = luma0 + picture.y_stride;
    uint8_t* cb = picture.u + static_cast<ptrdiff_t>(cy) * picture.u_stride;
    uint8_t* cr = picture.v + static_cast<ptrdiff_t>(cy) * picture.v_stride;
#if CV_SIMD128
    // 16 columns at a time; past a span's end the layer is transparent, so
    // a chunk may run over it (the picture there is left as it is).
    for (; x < e && x + 16 <= width; x += 16) blend.Chunk(l0, l1, luma0, luma1, cb, cr, x);
#endif
    for (; x < e; x += 2) blend.Block(l0, l1, luma0, luma1, cb, cr, x);
  }
}

}  // namespace motive
