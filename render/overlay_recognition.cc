// The recognition's strip and plot (render/overlay_recognition.h).
#include "render/overlay_recognition.h"

#include "reasoning/text_format.h"
#include "render/label_placer.h"
#include "render/overlay.h"
#include "render/scene_renderer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace motive {

cv::Scalar RecognitionColor(HypothesisKind kind) {
  return DecisionColor(kind == HypothesisKind::kTask ? "task" : "motion");
}

std::string RecognitionCurveName(const RecognitionCurve& curve) {
  return curve.kind == HypothesisKind::kMotion || curve.atom.empty() ? std::string("clear the way") : curve.atom;
}

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Size TextSize(const std::string& text, double font, int* baseline = nullptr) {
  int ignored = 0;
  return cv::getTextSize(text, kFont, font, 1, baseline != nullptr ? baseline : &ignored);
}

// A recognition the overlay can draw: one with frames and curves.
bool Drawable(const SegmentDecision* d) {
  return d != nullptr && d->recognition && !d->recognition->frames.empty() && !d->recognition->curves.empty();
}

// The posterior of `curve` at index `k` of its recognition's frames, in 0..1; NaN when it has none there.
double PosteriorAt(const RecognitionCurve& curve, size_t k) {
  if (k >= curve.posterior.size() || !std::isfinite(curve.posterior[k])) return std::nan("");
  return std::clamp(curve.posterior[k], 0.0, 1.0);
}

// `text` shortened from its end (with "..") to at most `width` pixels; empty when not even two characters fit.
std::string Shortened(const std::string& text, double font, int width) {
  if (width <= 0) return "";
  if (TextSize(text, font).width <= width) return text;
  for (size_t keep = text.size() - 1; keep >= 2; --keep) {
    const std::string shorter = text.substr(0, keep) + "..";
    if (TextSize(shorter, font).width <= width) return shorter;
  }
  return "";
}

}  // namespace

// ----------------------------------------------------------------- the strip

RecognitionStrip::RecognitionStrip(int width, int height, const OverlayScale& scale,
                                   const std::vector<Segment>& segments,
                                   const std::vector<const SegmentDecision*>& decision_of)
    : width_(width), height_(height), scale_(scale) {
  bool any = false;
  for (size_t i = 0; i < segments.size(); ++i) {
    const SegmentDecision* d = i < decision_of.size() ? decision_of[i] : nullptr;
    object_of_.push_back(segments[i].obj_id);
    recognition_of_.push_back(Drawable(d) ? &*d->recognition : nullptr);
    any = any || recognition_of_.back() != nullptr;
  }
  if (!any) return;
  // Room for one line of text in a bar, under a thin edge in the object's colour.
  int baseline = 0;
  const int text_height = TextSize("Ag", Font(), &baseline).height + baseline;
  strip_height_ = std::min(height, std::max(text_height + 8, static_cast<int>(std::lround(0.075 * height))));
  cv::Mat strip(strip_height_, width, CV_8UC3, cv::Scalar(28, 28, 28));
  cv::line(strip, cv::Point(0, 0), cv::Point(width - 1, 0), cv::Scalar(70, 70, 70), 1);
  background_ = TranslucentStrip(strip);
}

cv::Rect RecognitionStrip::Area() const {
  if (empty()) return cv::Rect();
  return cv::Rect(0, height_ - strip_height_, width_, strip_height_);
}

std::vector<RecognitionStrip::Bar> RecognitionStrip::Bars(int frame, const std::vector<int>& focus,
                                                          bool final_values) const {
  std::vector<Bar> bars;
  if (empty()) return bars;
  std::vector<int> shown;
  for (int i : focus)
    if (i >= 0 && i < static_cast<int>(recognition_of_.size()) && recognition_of_[static_cast<size_t>(i)] != nullptr)
      shown.push_back(i);
  if (shown.empty()) return bars;

  const int margin = std::max(2, static_cast<int>(std::lround(6 * scale_.scale)));
  const int gap = std::max(2, static_cast<int>(std::lround(4 * scale_.scale)));
  const int top = height_ - strip_height_;
  const int edge = std::max(1, static_cast<int>(std::lround(0.06 * strip_height_)));
  const int pad = std::max(1, static_cast<int>(std::lround(0.1 * strip_height_)));
  const int cell_y0 = top + edge + pad + 1, cell_y1 = height_ - pad;  // [y0, y1)
  const int count = static_cast<int>(shown.size());
  const int share = (width_ - 2 * margin - (count - 1) * 3 * gap) / count;
  const double font = Font();
  for (int s = 0; s < count; ++s) {
    const int i = shown[static_cast<size_t>(s)];
    const Recognition& r = *recognition_of_[static_cast<size_t>(i)];
    const size_t k = final_values ? r.frames.size() - 1 : r.FrameIndexAtOrBefore(frame);
    const int n = static_cast<int>(r.curves.size());
    const int x0 = margin + s * (share + 3 * gap);
    const int cell_width = (share - (n - 1) * gap) / n;
    if (cell_width < 2) continue;
    for (int c = 0; c < n; ++c) {
      const RecognitionCurve& curve = r.curves[static_cast<size_t>(c)];
      Bar bar;
      bar.segment = i;
      bar.curve = static_cast<size_t>(c);
      bar.kind = curve.kind;
      const double p = PosteriorAt(curve, k);
      bar.posterior = std::isfinite(p) ? p : 0.0;
      bar.cell = cv::Rect(x0 + c * (cell_width + gap), cell_y0, cell_width, std::max(1, cell_y1 - cell_y0));
      bar.filled = cv::Rect(bar.cell.x, bar.cell.y, static_cast<int>(std::lround(bar.posterior * cell_width)),
                            bar.cell.height);
      // The name, and the value after it where there is room.
      const int room = cell_width - 6;
      const std::string value = std::isfinite(p) ? FormatFixed(p, 2) : std::string("n/a");
      const std::string name = RecognitionCurveName(curve);
      const int space = TextSize(" ", font).width;
      if (TextSize(name, font).width + space + TextSize(value, font).width <= room) {
        bar.label = name;
        bar.value = value;
      } else {
        bar.label = Shortened(name, font, room);
      }
      bars.push_back(std::move(bar));
    }
  }
  return bars;
}

void RecognitionStrip::Draw(int frame, const std::vector<int>& focus, bool final_values, OverlayLayer& layer,
                            TextSprites& text) const {
  if (empty()) return;
  const cv::Rect rect = Area();
  background_.Lay(layer, rect);
  const std::vector<Bar> bars = Bars(frame, focus, final_values);
  if (bars.empty()) return;
  cv::Mat& pixels = layer.pixels();
  // Whose segment, when the strip shows several: its object's colour along the top of its bars.
  const int edge = std::max(1, static_cast<int>(std::lround(0.06 * strip_height_)));
  const bool several = bars.front().segment != bars.back().segment;
  for (size_t b = 0; several && b < bars.size();) {
    size_t e = b;
    while (e < bars.size() && bars[e].segment == bars[b].segment) ++e;
    const int x0 = bars[b].cell.x, x1 = bars[e - 1].cell.br().x - 1;
    cv::rectangle(pixels, cv::Point(x0, rect.y + 1), cv::Point(x1, rect.y + edge),
                  Opaque(ObjectColor(object_of_[static_cast<size_t>(bars[b].segment)])), cv::FILLED);
    b = e;
  }
  const double font = Font();
  int baseline = 0;
  const int text_height = TextSize("Ag", font, &baseline).height;
  LabelPlacer placer(cv::Size(width_, height_));
  for (const Bar& bar : bars) {
    cv::rectangle(pixels, bar.cell, cv::Scalar(62, 62, 62, 255), cv::FILLED);
    if (bar.filled.width > 0) cv::rectangle(pixels, bar.filled, Opaque(RecognitionColor(bar.kind)), cv::FILLED);
    if (bar.label.empty()) continue;
    // Outlined text over the bar, from its left end: readable over either colour.
    const std::string written = bar.value.empty() ? bar.label : bar.label + " " + bar.value;
    const cv::Size size = TextSize(written, font, &baseline);
    const cv::Point baseline_at(bar.cell.x + 3, bar.cell.y + (bar.cell.height + text_height) / 2);
    const auto box = placer.Place(cv::Size(size.width + 2, size.height + baseline + 2),
                                  cv::Point(baseline_at.x - 1, baseline_at.y - size.height - 1));
    // Within its own bar's length (its outline may reach over the bar's top and bottom, within the strip).
    if (!box || box->x < bar.cell.x || box->br().x > bar.cell.br().x || (*box & rect) != *box) continue;
    const cv::Point origin(box->x + 1, box->y + 1 + size.height);
    text.Draw(layer, bar.label, origin, font, cv::Scalar(255, 255, 255), true);
    if (bar.value.empty()) continue;
    // The value changes every frame: one cached character at a time.
    int x = origin.x + TextSize(bar.label + " ", font).width;
    for (char c : bar.value) {
      const std::string one(1, c);
      text.Draw(layer, one, cv::Point(x, origin.y), font, cv::Scalar(235, 235, 235), true);
      x += TextSize(one, font).width;
    }
  }
}

// ------------------------------------------------------------------ the plot

namespace {

double PlotFont(const OverlayScale& scale) { return scale.FontScale(0.36); }

int RowHeight(const OverlayScale& scale) {
  int baseline = 0;
  return TextSize("Ag", PlotFont(scale), &baseline).height + baseline + 4;
}

}  // namespace

cv::Size RecognitionPlot::PreferredSize(int width, int picture_height, const OverlayScale& scale) {
  const int wanted_width = std::max(width, static_cast<int>(std::lround(300 * scale.scale)));
  const int wanted_height = std::max(4 * RowHeight(scale) + 40, static_cast<int>(std::lround(0.42 * picture_height)));
  return cv::Size(std::max(160, wanted_width), wanted_height);
}

RecognitionPlot::RecognitionPlot(const Recognition& recognition, cv::Rect area, const OverlayScale& scale)
    : recognition_(recognition), area_(area), scale_(scale) {
  const double font = PlotFont(scale);
  const int row = RowHeight(scale);
  int baseline = 0;
  const int text_height = TextSize("0", font, &baseline).height;
  // Above the axes the y axis's name (with its subscript) and, under it, half a line for the "1" tick; under
  // them the frames' ticks and "frame"; left the y ticks, right the kinds' names.
  const int top = text_height + text_height / 2 + baseline + 4 + text_height / 2 + 3;
  const int left = TextSize("0.5", font).width + 8;
  const int right = TextSize("motion", font).width + 10;
  axes_ = cv::Rect(area.x + left, area.y + top, std::max(10, area.width - left - right),
                   std::max(10, area.height - top - 2 * row - 6));
}

int RecognitionPlot::X(int frame) const {
  const int span = recognition_.end_frame - recognition_.start_frame;
  if (span <= 0) return axes_.x;
  return axes_.x + static_cast<int>(std::lround(static_cast<double>(axes_.width - 1) *
                                                (frame - recognition_.start_frame) / span));
}

int RecognitionPlot::Y(double posterior) const {
  const double p = std::clamp(std::isfinite(posterior) ? posterior : 0.0, 0.0, 1.0);
  return axes_.y + static_cast<int>(std::lround((axes_.height - 1) * (1.0 - p)));
}

void RecognitionPlot::Draw(cv::Mat& image) const {
  label_boxes_.clear();
  const double font = PlotFont(scale_);
  const cv::Scalar axis_color(120, 120, 120), grid_color(62, 62, 62), text_color(215, 215, 215);
  const cv::Rect& a = axes_;
  const int bottom = a.y + a.height - 1, right = a.x + a.width - 1;
  // Every label within the plot's area, off the axes' box and off each other.
  LabelPlacer placer(area_.size());
  placer.Reserve(cv::Rect(a.x - area_.x, a.y - area_.y, a.width, a.height));
  int baseline = 0;
  const auto put = [&](const std::string& text, cv::Point baseline_at, const cv::Scalar& color) -> std::optional<cv::Rect> {
    const cv::Size size = TextSize(text, font, &baseline);
    const auto box = placer.Place(cv::Size(size.width + 2, size.height + baseline + 2),
                                  cv::Point(baseline_at.x - 1 - area_.x, baseline_at.y - size.height - 1 - area_.y));
    if (!box) return std::nullopt;
    const cv::Rect in_picture(box->x + area_.x, box->y + area_.y, box->width, box->height);
    cv::putText(image, text, cv::Point(in_picture.x + 1, in_picture.y + 1 + size.height), kFont, font, color, 1,
                cv::LINE_AA);
    label_boxes_.push_back(in_picture);
    return in_picture;
  };

  // Axes, the 0.5 line, the y ticks.
  cv::line(image, cv::Point(a.x, Y(0.5)), cv::Point(right, Y(0.5)), grid_color, 1);
  cv::rectangle(image, a, axis_color, 1);
  const int text_height = TextSize("0", font).height;
  for (const double p : {1.0, 0.5, 0.0}) {
    const std::string tick = p == 0.5 ? "0.5" : p == 1.0 ? "1" : "0";
    const int w = TextSize(tick, font).width;
    put(tick, cv::Point(a.x - w - 5, Y(p) + text_height / 2), text_color);
  }

  // The y axis's name above it: P(g | xi_{s->t}), the subscript smaller and lower.
  {
    const std::string main = "P(g | xi", sub = "s->t", close = ")";
    const double sub_font = std::max(0.25, 0.75 * font);
    const int main_width = TextSize(main, font).width, sub_width = TextSize(sub, sub_font).width;
    const int close_width = TextSize(close, font).width;
    const cv::Size size(main_width + sub_width + close_width + 2, text_height + text_height / 2 + baseline + 2);
    const auto box = placer.Place(size, cv::Point(0, 1));
    if (box) {
      const cv::Point at(box->x + area_.x + 1, box->y + area_.y + 1 + text_height);
      cv::putText(image, main, at, kFont, font, text_color, 1, cv::LINE_AA);
      cv::putText(image, sub, cv::Point(at.x + main_width, at.y + text_height / 3), kFont, sub_font, text_color, 1,
                  cv::LINE_AA);
      cv::putText(image, close, cv::Point(at.x + main_width + sub_width, at.y), kFont, font, text_color, 1, cv::LINE_AA);
      label_boxes_.emplace_back(box->x + area_.x, box->y + area_.y, box->width, box->height);
    }
  }

  // The frames under the axis: the start, the end, the recognized frame; "frame" under them.
  const int tick_row = bottom + 6 + text_height;
  const auto frame_tick = [&](int frame) {
    const std::string text = std::to_string(frame);
    const int w = TextSize(text, font).width;
    const int x = std::clamp(X(frame) - w / 2, area_.x, area_.x + area_.width - w - 2);
    cv::line(image, cv::Point(X(frame), bottom), cv::Point(X(frame), bottom + 3), axis_color, 1);
    put(text, cv::Point(x, tick_row), text_color);
  };
  frame_tick(recognition_.start_frame);
  if (recognition_.end_frame != recognition_.start_frame) frame_tick(recognition_.end_frame);
  const auto& recognized = recognition_.recognized_frame;
  const bool marked = recognized && *recognized != recognition_.start_frame && *recognized != recognition_.end_frame;
  if (marked) frame_tick(*recognized);
  put("frame", cv::Point(a.x + a.width / 2 - TextSize("frame", font).width / 2, tick_row + RowHeight(scale_)),
      text_color);

  // The recognized frame: a dashed vertical mark, named above the axes.
  const cv::Scalar mark_color(235, 235, 235);
  if (recognized) {
    const int x = X(*recognized);
    for (int y = a.y + 1; y < bottom; y += 5) cv::line(image, cv::Point(x, y), cv::Point(x, std::min(bottom, y + 2)), mark_color, 1);
    const std::string text = "recognized";
    put(text, cv::Point(std::clamp(x - TextSize(text, font).width / 2, a.x, right - TextSize(text, font).width),
                        a.y - 4),
        mark_color);
  } else {
    put("never recognized", cv::Point(right - TextSize("never recognized", font).width, a.y - 4), text_color);
  }

  // The kinds' posteriors over the frames, each named at its end.
  const std::vector<int>& frames = recognition_.frames;
  const int thickness = scale_.Thickness(2.0);
  for (const HypothesisKind kind : {HypothesisKind::kMotion, HypothesisKind::kTask}) {
    bool any = false;
    for (const RecognitionCurve& curve : recognition_.curves) any = any || curve.kind == kind;
    if (!any || frames.empty()) continue;
    const std::vector<double> posterior = recognition_.KindPosterior(kind);
    std::vector<cv::Point> points;
    for (size_t k = 0; k < frames.size() && k < posterior.size(); ++k)
      points.emplace_back(X(frames[k]), Y(posterior[k]));
    const cv::Scalar color = RecognitionColor(kind);
    if (points.size() == 1)
      cv::circle(image, points.front(), thickness + 1, color, cv::FILLED, cv::LINE_AA);
    else
      cv::polylines(image, points, false, color, thickness, cv::LINE_AA);
    const std::string name = kind == HypothesisKind::kTask ? "task" : "motion";
    put(name, cv::Point(right + 5, points.back().y + text_height / 2), color);
  }
}

}  // namespace motive
