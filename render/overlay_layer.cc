#include "render/overlay_layer.h"

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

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

#if CV_SIMD128
// 16 pixels of one channel: round(under (255 - a) / 255) + top, with
// `keep` = 255 - a widened to 16 bits; saturating.
inline cv::v_uint8x16 Over16(const cv::v_uint8x16& under, const cv::v_uint16x8 keep[2], const cv::v_uint8x16& top) {
  cv::v_uint16x8 q[2], o[2];
  cv::v_expand(under, q[0], q[1]);
  for (int h = 0; h < 2; ++h) {
    const cv::v_uint16x8 t = cv::v_mul_wrap(q[h], keep[h]) + cv::v_setall_u16(128);
    o[h] = (t + (t >> 8)) >> 8;
  }
  return cv::v_pack(o[0], o[1]) + top;
}
#endif

// dst = s + dst (255 - s alpha) / 255 over n premultiplied BGRA pixels,
// with s = src scaled by opacity / 256 (256: as it is).
void OverRow(uint8_t* dst, const uint8_t* src, int n, int opacity = 256) {
  int x = 0;
#if CV_SIMD128
  const auto scaled = [opacity](const cv::v_uint8x16& v) {
    if (opacity >= 256) return v;
    cv::v_uint16x8 low, high;
    cv::v_expand(v, low, high);
    const cv::v_uint16x8 k = cv::v_setall_u16(static_cast<ushort>(opacity)), half = cv::v_setall_u16(128);
    return cv::v_pack((cv::v_mul_wrap(low, k) + half) >> 8, (cv::v_mul_wrap(high, k) + half) >> 8);
  };
  for (; x + 16 <= n; x += 16) {
    using namespace cv;
    v_uint8x16 sb, sg, sr, sa;
    v_load_deinterleave(src + 4 * x, sb, sg, sr, sa);
    if (!v_check_any(sa != v_setzero_u8())) continue;
    sb = scaled(sb);
    sg = scaled(sg);
    sr = scaled(sr);
    sa = scaled(sa);
    v_uint8x16 db, dg, dr, da;
    v_load_deinterleave(dst + 4 * x, db, dg, dr, da);
    v_uint16x8 keep[2];
    v_expand(v_setall_u8(255) - sa, keep[0], keep[1]);
    v_store_interleave(dst + 4 * x, Over16(db, keep, sb), Over16(dg, keep, sg), Over16(dr, keep, sr),
                       Over16(da, keep, sa));
  }
#endif
  for (; x < n; ++x) {
    uint8_t scaled_pixel[4];
    const uint8_t* s = src + 4 * x;
    if (opacity < 256) {
      for (int ch = 0; ch < 4; ++ch) scaled_pixel[ch] = static_cast<uint8_t>((s[ch] * opacity + 128) >> 8);
      s = scaled_pixel;
    }
    uint8_t* p = dst + 4 * x;
    const int a = s[3];
    if (a == 0) continue;
    if (a == 255 || p[3] == 0) {
      std::memcpy(p, s, 4);
      continue;
    }
    for (int ch = 0; ch < 4; ++ch) p[ch] = Clamp255(s[ch] + (p[ch] * (255 - a) + 127) / 255);
  }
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
    OverRow(pixels_.ptr<uint8_t>(run.y) + 4 * run.x, s, run.length);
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
  for (int y = target.y; y < target.y + target.height; ++y)
    OverRow(pixels_.ptr<uint8_t>(y) + 4 * target.x, bgra.ptr<uint8_t>(y - top_left.y) + 4 * (target.x - top_left.x),
            target.width);
}

void OverlayLayer::DrawWithOpacity(const OverlayLayer& top, double opacity) {
  if (top.width() != width() || top.height() != height())
    throw std::invalid_argument("overlay layer: a " + SizeText(top.width(), top.height()) + " layer over a " +
                                SizeText(width(), height()) + " one");
  const int k = static_cast<int>(std::lround(std::clamp(opacity, 0.0, 1.0) * 256));
  if (k == 0) return;
  for (int y = 0; y < pixels_.rows; ++y) {
    const int b = top.span_begin(y), e = top.span_end(y);
    if (b >= e) continue;
    Touch(cv::Rect(b, y, e - b, 1));
    OverRow(pixels_.ptr<uint8_t>(y) + 4 * b, top.pixels().ptr<uint8_t>(y) + 4 * b, e - b, k);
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
    int x = b;
#if CV_SIMD128
    // 16 pixels at a time: out = round(picture (255 - a) / 255) + layer, in 16 bits.
    for (; x < e && x + 16 <= pixels_.cols; x += 16) {
      using namespace cv;
      v_uint8x16 lb, lg, lr, la;
      v_load_deinterleave(l + 4 * x, lb, lg, lr, la);
      if (!v_check_any(la != v_setzero_u8())) continue;
      v_uint8x16 pb, pg, pr;
      v_load_deinterleave(p + 3 * x, pb, pg, pr);
      v_uint16x8 keep[2];
      v_expand(v_setall_u8(255) - la, keep[0], keep[1]);
      v_store_interleave(p + 3 * x, Over16(pb, keep, lb), Over16(pg, keep, lg), Over16(pr, keep, lr));
    }
#endif
    for (; x < e; ++x) {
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
#if CV_SIMD128
    const auto fixed = [](double value) { return static_cast<int>(std::lround(value * 256)); };
    cy_r = static_cast<ushort>(fixed(219.0 / 255 * kr));
    cy_g = static_cast<ushort>(fixed(219.0 / 255 * kg));
    cy_b = static_cast<ushort>(fixed(219.0 / 255 * kb));
    cy_16 = static_cast<ushort>(fixed(16.0 / 255));
    // Per unit of a block sum (1020 at most), in 1/65536: 224/1020 of the chroma weights, 128/1020 for alpha.
    const auto weight = [](double value) { return static_cast<short>(std::lround(value * 65536 / 1020)); };
    const short u_r16 = weight(224.0 * (-kr / (2 * (1 - kb)))), u_g16 = weight(224.0 * (-kg / (2 * (1 - kb))));
    const short u_b16 = weight(224.0 * 0.5), v_r16 = weight(224.0 * 0.5);
    const short v_g16 = weight(224.0 * (-kg / (2 * (1 - kr)))), v_b16 = weight(224.0 * (-kb / (2 * (1 - kr))));
    const short alpha16 = weight(128.0);
    cu_rg = cv::v_int16x8(u_r16, u_g16, u_r16, u_g16, u_r16, u_g16, u_r16, u_g16);
    cu_ba = cv::v_int16x8(u_b16, alpha16, u_b16, alpha16, u_b16, alpha16, u_b16, alpha16);
    cv_rg = cv::v_int16x8(v_r16, v_g16, v_r16, v_g16, v_r16, v_g16, v_r16, v_g16);
    cv_ba = cv::v_int16x8(v_b16, alpha16, v_b16, alpha16, v_b16, alpha16, v_b16, alpha16);
#endif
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
  // Columns [x, x + 16) of a row pair, 8 chroma samples, in 16-bit fixed
  // point (within a level of the scalar arithmetic above).
  void Chunk(const uint8_t* l0, const uint8_t* l1, uint8_t* luma0, uint8_t* luma1, uint8_t* cb, uint8_t* cr,
             int x) const {
    using namespace cv;
    v_uint8x16 b0, g0, r0, a0, b1, g1, r1, a1;
    v_load_deinterleave(l0 + 4 * x, b0, g0, r0, a0);
    v_load_deinterleave(l1 + 4 * x, b1, g1, r1, a1);
    if (!v_check_any((a0 | a1) != v_setzero_u8())) return;
    BlendLuma(luma0 + x, b0, g0, r0, a0);
    BlendLuma(luma1 + x, b1, g1, r1, a1);
    // Sums over 2×2 blocks: the two bytes of each 16-bit lane, both rows.
    const auto sums = [](const v_uint8x16& top, const v_uint8x16& bottom) {
      const v_uint16x8 t = v_reinterpret_as_u16(top), u = v_reinterpret_as_u16(bottom);
      const v_uint16x8 low = v_setall_u16(0xff);
      return v_reinterpret_as_s16((t & low) + (t >> 8) + (u & low) + (u >> 8));
    };
    const v_int16x8 sa = sums(a0, a1), sb = sums(b0, b1), sg = sums(g0, g1), sr = sums(r0, r1);
    v_int16x8 rg[2], ba[2];
    v_zip(sr, sg, rg[0], rg[1]);
    v_zip(sb, sa, ba[0], ba[1]);
    const v_int16x8 clear = v_setall_s16(1020) - sa;
    BlendChroma(cb + x / 2, rg, ba, clear, cu_rg, cu_ba);
    BlendChroma(cr + x / 2, rg, ba, clear, cv_rg, cv_ba);
  }

  // 65536 C = C0 (1020 - A) 65536/1020 + (kr, kg) · (sums of R, G) + (kb, k128) · (sum of B, A),
  // exact in 32 bits; `rg` and `ba` hold the sums interleaved, samples 0-3 then 4-7.
  static void BlendChroma(uint8_t* chroma, const cv::v_int16x8 rg[2], const cv::v_int16x8 ba[2],
                          const cv::v_int16x8& clear, const cv::v_int16x8& k_rg, const cv::v_int16x8& k_ba) {
    using namespace cv;
    const v_int16x8 c0 = v_reinterpret_as_s16(v_load_expand(chroma));
    v_int16x8 c0_pairs[2], clear_pairs[2];
    v_zip(c0, v_setzero_s16(), c0_pairs[0], c0_pairs[1]);
    v_zip(clear, v_setzero_s16(), clear_pairs[0], clear_pairs[1]);
    v_int32x4 value[2];
    for (int h = 0; h < 2; ++h) {
      const v_int32x4 kept = v_dotprod(c0_pairs[h], clear_pairs[h]);  // C0 (1020 - A)
      value[h] = ((kept << 6) + (kept >> 2) + v_dotprod(rg[h], k_rg) + v_dotprod(ba[h], k_ba) +
                  v_setall_s32(32768)) >> 16;
    }
    v_pack_u_store(chroma, v_pack(value[0], value[1]));
  }

  // Y = Y0 - round(Y0 a / 255) + (c · (L, a) + 128) / 256.
  void BlendLuma(uint8_t* luma, const cv::v_uint8x16& b, const cv::v_uint8x16& g, const cv::v_uint8x16& r,
                 const cv::v_uint8x16& a) const {
    using namespace cv;
    v_uint16x8 y[2], bw[2], gw[2], rw[2], aw[2];
    v_expand(v_load(luma), y[0], y[1]);
    v_expand(b, bw[0], bw[1]);
    v_expand(g, gw[0], gw[1]);
    v_expand(r, rw[0], rw[1]);
    v_expand(a, aw[0], aw[1]);
    v_uint16x8 out[2];
    for (int h = 0; h < 2; ++h) {
      const v_uint16x8 t = v_mul_wrap(y[h], aw[h]) + v_setall_u16(128);
      const v_uint16x8 covered = (t + (t >> 8)) >> 8;
      const v_uint16x8 colour = (v_mul_wrap(rw[h], v_setall_u16(cy_r)) + v_mul_wrap(gw[h], v_setall_u16(cy_g)) +
                                 v_mul_wrap(bw[h], v_setall_u16(cy_b)) + v_mul_wrap(aw[h], v_setall_u16(cy_16)) +
                                 v_setall_u16(128)) >> 8;
      out[h] = y[h] - covered + colour;
    }
    v_store(luma, v_pack(out[0], out[1]));
  }

  // Columns [x, x + 16) of a row pair of an opaque BGR picture, converted.
  void ConvertChunk(const uint8_t* bgr0, const uint8_t* bgr1, uint8_t* luma0, uint8_t* luma1, uint8_t* cb,
                    uint8_t* cr, int x) const {
    using namespace cv;
    v_uint8x16 b0, g0, r0, b1, g1, r1;
    v_load_deinterleave(bgr0 + 3 * x, b0, g0, r0);
    v_load_deinterleave(bgr1 + 3 * x, b1, g1, r1);
    const auto luma = [&](const v_uint8x16& b, const v_uint8x16& g, const v_uint8x16& r) {
      v_uint16x8 bw[2], gw[2], rw[2], out[2];
      v_expand(b, bw[0], bw[1]);
      v_expand(g, gw[0], gw[1]);
      v_expand(r, rw[0], rw[1]);
      for (int h = 0; h < 2; ++h)
        out[h] = (v_mul_wrap(rw[h], v_setall_u16(cy_r)) + v_mul_wrap(gw[h], v_setall_u16(cy_g)) +
                  v_mul_wrap(bw[h], v_setall_u16(cy_b)) + v_setall_u16(16 * 256 + 128)) >> 8;
      return v_pack(out[0], out[1]);
    };
    v_store(luma0 + x, luma(b0, g0, r0));
    v_store(luma1 + x, luma(b1, g1, r1));
    const auto sums = [](const v_uint8x16& top, const v_uint8x16& bottom) {
      const v_uint16x8 t = v_reinterpret_as_u16(top), u = v_reinterpret_as_u16(bottom);
      const v_uint16x8 low = v_setall_u16(0xff);
      return v_reinterpret_as_s16((t & low) + (t >> 8) + (u & low) + (u >> 8));
    };
    const v_int16x8 sb = sums(b0, b1), sg = sums(g0, g1), sr = sums(r0, r1), sa = v_setall_s16(1020);
    v_int16x8 rg[2], ba[2];
    v_zip(sr, sg, rg[0], rg[1]);
    v_zip(sb, sa, ba[0], ba[1]);
    const auto chroma = [&](uint8_t* out, const v_int16x8& k_rg, const v_int16x8& k_ba) {
      v_int32x4 value[2];
      for (int h = 0; h < 2; ++h)
        value[h] = (v_dotprod(rg[h], k_rg) + v_dotprod(ba[h], k_ba) + v_setall_s32(32768)) >> 16;
      v_pack_u_store(out, v_pack(value[0], value[1]));
    };
    chroma(cb + x / 2, cu_rg, cu_ba);
    chroma(cr + x / 2, cv_rg, cv_ba);
  }

  ushort cy_r, cy_g, cy_b, cy_16;
  cv::v_int16x8 cu_rg, cu_ba, cv_rg, cv_ba;  ///< per 65536/1020, interleaved as the sums are
#endif
};

}  // namespace

void BgrToYuv420(const cv::Mat& bgr, const Yuv420Planes& out, const YuvMatrix& matrix) {
  if (bgr.type() != CV_8UC3 || bgr.cols != out.width || bgr.rows != out.height || out.width % 2 != 0 ||
      out.height % 2 != 0)
    throw std::invalid_argument("BgrToYuv420: a " + SizeText(bgr.cols, bgr.rows) + " picture with " +
                                std::to_string(bgr.channels()) + " channels into " +
                                SizeText(out.width, out.height) + " 4:2:0 planes");
  const YuvBlend blend(matrix);
  for (int cy = 0; cy < out.height / 2; ++cy) {
    const uint8_t* bgr0 = bgr.ptr<uint8_t>(2 * cy);
    const uint8_t* bgr1 = bgr.ptr<uint8_t>(2 * cy + 1);
    uint8_t* luma0 = out.y + static_cast<ptrdiff_t>(2 * cy) * out.y_stride;
    uint8_t* luma1 = luma0 + out.y_stride;
    uint8_t* cb = out.u + static_cast<ptrdiff_t>(cy) * out.u_stride;
    uint8_t* cr = out.v + static_cast<ptrdiff_t>(cy) * out.v_stride;
    int x = 0;
#if CV_SIMD128
    for (; x + 16 <= out.width; x += 16) blend.ConvertChunk(bgr0, bgr1, luma0, luma1, cb, cr, x);
#endif
    for (; x < out.width; x += 2) {
      int sum[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        // (Not `(k < 2 ? luma0 : luma1)[...] = ...`: GCC 12 with
        // -fsanitize=undefined drops one of those stores.)
        const uint8_t* p = (k < 2 ? bgr0 : bgr1) + 3 * (x + k % 2);
        uint8_t* row = k < 2 ? luma0 : luma1;
        row[x + k % 2] = blend.Luma(0, p[0], p[1], p[2], 255);
        for (int c = 0; c < 3; ++c) sum[c] += p[c];
      }
      cb[x / 2] = YuvBlend::Chroma(0, 1020, blend.u_r * sum[2] + blend.u_g * sum[1] + blend.u_b * sum[0]);
      cr[x / 2] = YuvBlend::Chroma(0, 1020, blend.v_r * sum[2] + blend.v_g * sum[1] + blend.v_b * sum[0]);
    }
  }
}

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

TranslucentStrip::TranslucentStrip(const cv::Mat& bgr) {
  cv::cvtColor(bgr, opaque_, cv::COLOR_BGR2BGRA);
  cv::addWeighted(cv::Mat::zeros(opaque_.size(), CV_8UC4), 0.2, opaque_, 0.8, 0.0, over_clear_);
}

void TranslucentStrip::Lay(OverlayLayer& layer, const cv::Rect& rect) const {
  cv::Mat roi = layer.pixels()(rect);
  if (layer.IsClear(rect))
    over_clear_.copyTo(roi);
  else
    cv::addWeighted(roi, 0.2, opaque_, 0.8, 0.0, roi);
  layer.Touch(rect);
}

}  // namespace motive
