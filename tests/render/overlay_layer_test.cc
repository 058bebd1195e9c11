// The overlay layer: premultiplied drawing, its spans, and compositing over
// BGR pictures and straight over Y'CbCr 4:2:0 planes, checked against the
// definitions computed in double and against textbook Y'CbCr values.
#include "render/overlay_layer.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

namespace motive {
namespace {

// A random premultiplied layer: colour never above alpha; about a third of
// the pixels clear, some opaque.
void FillRandom(OverlayLayer& layer, std::mt19937& random) {
  std::uniform_int_distribution<int> level(0, 255), kind(0, 5);
  cv::Mat& p = layer.pixels();
  for (int y = 0; y < p.rows; ++y)
    for (int x = 0; x < p.cols; ++x) {
      const int k = kind(random);
      const int a = k <= 1 ? 0 : (k == 2 ? 255 : level(random));
      cv::Vec4b& q = p.at<cv::Vec4b>(y, x);
      for (int c = 0; c < 3; ++c) q[c] = static_cast<uchar>(a == 0 ? 0 : level(random) * a / 255);
      q[3] = static_cast<uchar>(a);
    }
  layer.Touch(cv::Rect(0, 0, p.cols, p.rows));
}

struct Planes {
  cv::Mat y, u, v;
  Planes(int width, int height, std::mt19937& random)
      : y(height, width, CV_8UC1), u(height / 2, width / 2, CV_8UC1), v(height / 2, width / 2, CV_8UC1) {
    cv::RNG rng(random());
    rng.fill(y, cv::RNG::UNIFORM, 16, 236);
    rng.fill(u, cv::RNG::UNIFORM, 16, 241);
    rng.fill(v, cv::RNG::UNIFORM, 16, 241);
  }
  Yuv420Planes View() {
    Yuv420Planes planes;
    planes.y = y.data;
    planes.u = u.data;
    planes.v = v.data;
    planes.y_stride = static_cast<int>(y.step[0]);
    planes.u_stride = static_cast<int>(u.step[0]);
    planes.v_stride = static_cast<int>(v.step[0]);
    planes.width = y.cols;
    planes.height = y.rows;
    return planes;
  }
};

// The definition, in double: limited-range Y'CbCr of premultiplied colour
// L with alpha a over (Y0, Cb0, Cr0); chroma over the 2×2 block's sums.
double LumaOver(double y0, double b, double g, double r, double a, const YuvMatrix& m) {
  const double kg = 1 - m.kr - m.kb;
  return y0 * (1 - a / 255) + 16 * a / 255 + 219.0 / 255 * (m.kr * r + kg * g + m.kb * b);
}
void ChromaOver(double cb0, double cr0, const double sum[4], const YuvMatrix& m, double& cb, double& cr) {
  const double kg = 1 - m.kr - m.kb;
  const double alpha = sum[3] / 4, b = sum[0] / 4, g = sum[1] / 4, r = sum[2] / 4;
  const double e = m.kr * r + kg * g + m.kb * b;
  cb = cb0 * (1 - alpha / 255) + 128 * alpha / 255 + 224.0 / 255 * (b - e) / (2 * (1 - m.kb));
  cr = cr0 * (1 - alpha / 255) + 128 * alpha / 255 + 224.0 / 255 * (r - e) / (2 * (1 - m.kr));
}

void ExpectYuvCompositeMatchesDefinition(int width, int height, const YuvMatrix& matrix, unsigned seed) {
  std::mt19937 random(seed);
  OverlayLayer layer;
  layer.Reset(width, height);
  FillRandom(layer, random);
  Planes planes(width, height, random);
  const cv::Mat y0 = planes.y.clone(), u0 = planes.u.clone(), v0 = planes.v.clone();
  layer.CompositeOver(planes.View(), matrix);
  const cv::Mat& p = layer.pixels();
  int worst_luma = 0, worst_chroma = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const cv::Vec4b q = p.at<cv::Vec4b>(y, x);
      const double expected = LumaOver(y0.at<uchar>(y, x), q[0], q[1], q[2], q[3], matrix);
      worst_luma = std::max(worst_luma, static_cast<int>(std::lround(std::abs(planes.y.at<uchar>(y, x) - expected))));
    }
  for (int cy = 0; cy < height / 2; ++cy)
    for (int cx = 0; cx < width / 2; ++cx) {
      double sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const cv::Vec4b q = p.at<cv::Vec4b>(2 * cy + dy, 2 * cx + dx);
          for (int c = 0; c < 4; ++c) sum[c] += q[c];
        }
      double cb = 0, cr = 0;
      ChromaOver(u0.at<uchar>(cy, cx), v0.at<uchar>(cy, cx), sum, matrix, cb, cr);
      worst_chroma = std::max(worst_chroma, static_cast<int>(std::lround(std::abs(planes.u.at<uchar>(cy, cx) - cb))));
      worst_chroma = std::max(worst_chroma, static_cast<int>(std::lround(std::abs(planes.v.at<uchar>(cy, cx) - cr))));
    }
  EXPECT_LE(worst_luma, 1) << width << "x" << height;
  EXPECT_LE(worst_chroma, 1) << width << "x" << height;
}

TEST(OverlayLayer, YuvCompositeFollowsTheDefinition) {
  // 70 columns: 16-column chunks and a scalar tail; BT.601 and BT.709.
  ExpectYuvCompositeMatchesDefinition(70, 6, YuvMatrix{}, 1);
  ExpectYuvCompositeMatchesDefinition(64, 4, YuvMatrix{0.2126, 0.0722}, 2);
  ExpectYuvCompositeMatchesDefinition(6, 2, YuvMatrix{0.2627, 0.0593}, 3);
}

// Opaque primaries over anything give the textbook 8-bit values.
TEST(OverlayLayer, OpaqueColoursGiveTheirTextbookYCbCr) {
  struct Case {
    YuvMatrix matrix;
    cv::Scalar bgr;
    int y, cb, cr;
  };
  const YuvMatrix bt601{}, bt709{0.2126, 0.0722};
  const Case cases[] = {
      {bt601, {0, 0, 255}, 81, 90, 240},    {bt601, {0, 255, 0}, 145, 54, 34},
      {bt601, {255, 0, 0}, 41, 240, 110},   {bt601, {255, 255, 255}, 235, 128, 128},
      {bt601, {0, 0, 0}, 16, 128, 128},     {bt709, {0, 0, 255}, 63, 102, 240},
      {bt709, {0, 255, 0}, 173, 42, 26},    {bt709, {255, 0, 0}, 32, 240, 118},
  };
  for (const Case& c : cases) {
    for (int width : {32, 4}) {  // the 16-column path and the scalar one
      OverlayLayer layer;
      layer.Reset(width, 2);
      layer.pixels().setTo(cv::Scalar(c.bgr[0], c.bgr[1], c.bgr[2], 255));
      layer.Touch(cv::Rect(0, 0, width, 2));
      std::mt19937 random(7);
      Planes planes(width, 2, random);
      layer.CompositeOver(planes.View(), c.matrix);
      for (int x = 0; x < width; ++x) EXPECT_NEAR(planes.y.at<uchar>(0, x), c.y, 1) << c.bgr << " width " << width;
      EXPECT_NEAR(planes.u.at<uchar>(0, 0), c.cb, 1) << c.bgr << " width " << width;
      EXPECT_NEAR(planes.v.at<uchar>(0, 0), c.cr, 1) << c.bgr << " width " << width;
    }
  }
}

// A BGR picture converted is the composite of it as an opaque layer: the
// definition within a level, textbook values for the primaries.
TEST(OverlayLayer, BgrToYuv420FollowsTheDefinition) {
  for (const YuvMatrix& matrix : {YuvMatrix{}, YuvMatrix{0.2126, 0.0722}}) {
    std::mt19937 random(11);
    cv::Mat bgr(6, 70, CV_8UC3);
    cv::RNG(random()).fill(bgr, cv::RNG::UNIFORM, 0, 256);
    Planes planes(70, 6, random);
    BgrToYuv420(bgr, planes.View(), matrix);
    int worst = 0;
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 70; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        const double expected = LumaOver(0, p[0], p[1], p[2], 255, matrix);
        EXPECT_NEAR(planes.y.at<uchar>(y, x), expected, 1.0) << "luma at " << x << "," << y;
        worst = std::max(worst, static_cast<int>(std::lround(std::abs(planes.y.at<uchar>(y, x) - expected))));
      }
    for (int cy = 0; cy < 3; ++cy)
      for (int cx = 0; cx < 35; ++cx) {
        double sum[4] = {0, 0, 0, 4 * 255.0};
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx)
            for (int c = 0; c < 3; ++c) sum[c] += bgr.at<cv::Vec3b>(2 * cy + dy, 2 * cx + dx)[c];
        double cb = 0, cr = 0;
        ChromaOver(0, 0, sum, matrix, cb, cr);
        worst = std::max(worst, static_cast<int>(std::lround(std::abs(planes.u.at<uchar>(cy, cx) - cb))));
        worst = std::max(worst, static_cast<int>(std::lround(std::abs(planes.v.at<uchar>(cy, cx) - cr))));
      }
    EXPECT_LE(worst, 1) << "kr " << matrix.kr;
  }
  std::mt19937 random(12);
  Planes planes(32, 2, random);
  BgrToYuv420(cv::Mat(2, 32, CV_8UC3, cv::Scalar(0, 0, 255)), planes.View(), YuvMatrix{});
  EXPECT_NEAR(planes.y.at<uchar>(0, 3), 81, 1);
  EXPECT_NEAR(planes.u.at<uchar>(0, 3), 90, 1);
  EXPECT_NEAR(planes.v.at<uchar>(0, 3), 240, 1);
  BgrToYuv420(cv::Mat(2, 32, CV_8UC3, cv::Scalar(128, 128, 128)), planes.View(), YuvMatrix{});
  EXPECT_EQ(planes.y.at<uchar>(1, 30), 126);  // 16 + 219/255 * 128 = 125.9
  EXPECT_EQ(planes.u.at<uchar>(0, 15), 128);
  EXPECT_THROW(BgrToYuv420(cv::Mat(2, 30, CV_8UC3), planes.View(), YuvMatrix{}), std::invalid_argument);
}

TEST(OverlayLayer, AClearLayerLeavesThePictureAsItWas) {
  std::mt19937 random(3);
  OverlayLayer layer;
  layer.Reset(80, 10);
  layer.Touch(cv::Rect(0, 0, 80, 10));  // spans, but nothing drawn in them
  Planes planes(80, 10, random);
  const cv::Mat y = planes.y.clone(), u = planes.u.clone(), v = planes.v.clone();
  layer.CompositeOver(planes.View(), YuvMatrix{});
  EXPECT_EQ(cv::norm(y, planes.y, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(u, planes.u, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(v, planes.v, cv::NORM_INF), 0.0);
  cv::Mat bgr(10, 80, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const cv::Mat original = bgr.clone();
  layer.CompositeOver(bgr);
  EXPECT_EQ(cv::norm(original, bgr, cv::NORM_INF), 0.0);
}

TEST(OverlayLayer, BgrCompositeIsOver) {
  std::mt19937 random(5);
  OverlayLayer layer;
  layer.Reset(37, 9);
  FillRandom(layer, random);
  cv::Mat bgr(9, 37, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const cv::Mat before = bgr.clone();
  layer.CompositeOver(bgr);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 37; ++x) {
      const cv::Vec4b q = layer.pixels().at<cv::Vec4b>(y, x);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(bgr.at<cv::Vec3b>(y, x)[c], before.at<cv::Vec3b>(y, x)[c] * (1 - q[3] / 255.0) + q[c], 1.0)
            << x << "," << y;
    }
}

TEST(OverlayLayer, SpansHoldWhatWasDrawnAndClearEmptiesThem) {
  OverlayLayer layer;
  layer.Reset(50, 20);
  EXPECT_EQ(layer.SpanFraction(), 0.0);
  EXPECT_TRUE(layer.IsClear(cv::Rect(0, 0, 50, 20)));
  cv::rectangle(layer.pixels(), cv::Rect(10, 5, 8, 4), cv::Scalar(1, 2, 3, 255), cv::FILLED);
  layer.Touch(cv::Rect(10, 5, 8, 4));
  layer.Touch(cv::Rect(40, 6, 30, 1));  // clipped to the layer
  EXPECT_EQ(layer.span_begin(5), 10);
  EXPECT_EQ(layer.span_end(5), 18);
  EXPECT_EQ(layer.span_begin(6), 10);
  EXPECT_EQ(layer.span_end(6), 50);
  EXPECT_GE(layer.span_begin(0), layer.span_end(0));
  EXPECT_TRUE(layer.TransparentOutsideSpans());
  EXPECT_FALSE(layer.IsClear(cv::Rect(0, 0, 12, 6)));
  EXPECT_TRUE(layer.IsClear(cv::Rect(0, 10, 50, 10)));
  EXPECT_TRUE(layer.IsClear(cv::Rect(20, 0, 20, 6)));  // right of row 5's span, above row 6's
  layer.pixels().at<cv::Vec4b>(15, 3) = cv::Vec4b(0, 0, 0, 9);  // drawn without Touch
  EXPECT_FALSE(layer.TransparentOutsideSpans());
  layer.pixels().at<cv::Vec4b>(15, 3) = cv::Vec4b(0, 0, 0, 0);
  layer.Clear();
  EXPECT_EQ(layer.SpanFraction(), 0.0);
  EXPECT_EQ(cv::countNonZero(layer.pixels().reshape(1)), 0);
}

TEST(OverlayLayer, ShadingDarkensWhatIsUnder) {
  OverlayLayer layer;
  layer.Reset(20, 4);
  layer.pixels()(cv::Rect(0, 0, 10, 4)).setTo(cv::Scalar(0, 0, 200, 255));  // opaque red on the left
  layer.Touch(cv::Rect(0, 0, 10, 4));
  layer.Shade(cv::Rect(0, 0, 20, 4), 0.5);
  cv::Mat bgr(4, 20, CV_8UC3, cv::Scalar(100, 160, 60));
  layer.CompositeOver(bgr);
  const cv::Vec3b left = bgr.at<cv::Vec3b>(1, 2), right = bgr.at<cv::Vec3b>(1, 15);
  EXPECT_NEAR(left[2], 100, 1);
  EXPECT_NEAR(left[0], 0, 1);
  EXPECT_NEAR(right[0], 50, 1);
  EXPECT_NEAR(right[1], 80, 1);
  EXPECT_NEAR(right[2], 30, 1);
}

TEST(OverlayLayer, CoverageSpritesAndPicturesDrawOver) {
  // Text-like coverage in colour, kept as a picture and as a sprite, drawn
  // over a half-transparent layer: each way gives the same pixels.
  cv::Mat coverage = cv::Mat::zeros(12, 30, CV_8UC1);
  cv::putText(coverage, "ab", cv::Point(2, 10), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255), 1, cv::LINE_AA);
  OverlayLayer text;
  text.Reset(30, 12);
  text.BlendCoverage(coverage, cv::Point(0, 0), cv::Scalar(10, 200, 30));
  ASSERT_GT(cv::countNonZero(coverage), 0);

  OverlayLayer direct, by_picture, by_sprite;
  for (OverlayLayer* l : {&direct, &by_picture, &by_sprite}) {
    l->Reset(30, 12);
    l->pixels().setTo(cv::Scalar(40, 0, 40, 80));
    l->Touch(cv::Rect(0, 0, 30, 12));
  }
  direct.BlendCoverage(coverage, cv::Point(0, 0), cv::Scalar(10, 200, 30));
  by_picture.DrawPremultiplied(text.pixels(), cv::Point(0, 0));
  by_sprite.Draw(OverlaySprite::From(text));
  // Within the two roundings of a colour made first and laid over after.
  EXPECT_LE(cv::norm(direct.pixels(), by_picture.pixels(), cv::NORM_INF), 2.0);
  EXPECT_LE(cv::norm(direct.pixels(), by_sprite.pixels(), cv::NORM_INF), 2.0);

  // On a clear layer the sprite puts back exactly the pixels it was made of.
  OverlayLayer copy;
  copy.Reset(30, 12);
  copy.Draw(OverlaySprite::From(text));
  EXPECT_EQ(cv::norm(copy.pixels(), text.pixels(), cv::NORM_INF), 0.0);
  EXPECT_TRUE(copy.TransparentOutsideSpans());
  EXPECT_LT(copy.SpanFraction(), 1.0);
}

TEST(OverlayLayer, SizeMismatchesAreRefused) {
  OverlayLayer layer;
  EXPECT_THROW(layer.Reset(0, 10), std::invalid_argument);
  layer.Reset(8, 4);
  cv::Mat small(2, 8, CV_8UC3);
  EXPECT_THROW(layer.CompositeOver(small), std::invalid_argument);
  cv::Mat grey(4, 8, CV_8UC1);
  EXPECT_THROW(layer.CompositeOver(grey), std::invalid_argument);
  std::mt19937 random(1);
  Planes odd(8, 4, random);
  Yuv420Planes view = odd.View();
  view.width = 7;
  EXPECT_THROW(layer.CompositeOver(view, YuvMatrix{}), std::invalid_argument);
  OverlayLayer other;
  other.Reset(9, 4);
  EXPECT_THROW(layer.Draw(OverlaySprite::From(other)), std::invalid_argument);
  EXPECT_THROW(layer.DrawPremultiplied(grey, cv::Point(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace motive
