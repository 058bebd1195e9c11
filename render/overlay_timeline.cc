// The timeline strip of an overlay (render/overlay_timeline.h).
#include "render/overlay_timeline.h"

#include "render/overlay.h"
#include "render/scene_renderer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace motive {

OverlayTimeline::OverlayTimeline(int width, int height, const OverlayScale& scale, int num_frames,
                                 const std::vector<Segment>& segments,
                                 const std::vector<const SegmentDecision*>& decision_of,
                                 const std::vector<int>& rejected_frames, const PredicateTimeline& atoms, int below)
    : width_(width), height_(height), num_frames_(num_frames), scale_(scale) {
  for (int f = 1; f < static_cast<int>(atoms.atoms.size()); ++f) {
    const auto& before = atoms.atoms[static_cast<size_t>(f - 1)];
    for (const std::string& atom : atoms.atoms[static_cast<size_t>(f)])
      if (!std::binary_search(before.begin(), before.end(), atom)) onsets_.push_back({f, atom});
  }

  strip_height_ = std::max(16, static_cast<int>(std::lround(0.13 * height)));
  top_ = height - std::max(0, below) - strip_height_;
  cv::Mat strip(strip_height_, width, CV_8UC3, cv::Scalar(35, 35, 35));
  const int margin = std::max(2, static_cast<int>(std::lround(6 * scale.scale)));
  x0_ = margin;
  x1_ = width - 1 - margin;
  const int bar_top = std::max(1, static_cast<int>(std::lround(0.12 * strip_height_)));
  const int bar_bottom = static_cast<int>(std::lround(0.62 * strip_height_));
  tick_y0_ = bar_bottom + std::max(1, static_cast<int>(std::lround(0.06 * strip_height_)));

  // Segments that overlap in time go to separate lanes.
  std::vector<int> lane_end;
  std::vector<int> lane(segments.size(), 0);
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    size_t l = 0;
    while (l < lane_end.size() && lane_end[l] >= s.start_frame) ++l;
    if (l == lane_end.size()) lane_end.push_back(-1);
    lane_end[l] = s.end_frame;
    lane[i] = static_cast<int>(l);
  }
  const int lanes = std::max<int>(1, static_cast<int>(lane_end.size()));
  const double lane_height = static_cast<double>(bar_bottom - bar_top) / lanes;
  cv::line(strip, cv::Point(x0_, (bar_top + bar_bottom) / 2), cv::Point(x1_, (bar_top + bar_bottom) / 2),
           cv::Scalar(80, 80, 80), 1);
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    const SegmentDecision* d = decision_of[i];
    const int y0 = bar_top + static_cast<int>(std::lround(lane[i] * lane_height));
    const int y1 = bar_top + static_cast<int>(std::lround((lane[i] + 1) * lane_height)) - 1;
    const int x0 = X(s.start_frame);
    const int x1 = std::max(x0 + 1, X(s.end_frame));
    cv::rectangle(strip, cv::Point(x0, y0), cv::Point(x1, y1), DecisionColor(d ? d->decision : ""), cv::FILLED);
    // The object's colour along the top edge says whose segment it is.
    const int edge = std::max(1, static_cast<int>(std::lround(0.2 * (y1 - y0 + 1))));
    cv::rectangle(strip, cv::Point(x0, y0), cv::Point(x1, y0 + edge - 1), ObjectColor(s.obj_id), cv::FILLED);
    const std::string index = std::to_string(i);
    const double font = scale.FontScale(0.38);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(index, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    if (size.width + 2 < x1 - x0 && size.height + 2 < y1 - y0 - edge)
      cv::putText(strip, index, cv::Point((x0 + x1 - size.width) / 2, y1 - (y1 - y0 - edge - size.height) / 2),
                  cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  // Rejected observations: short red ticks at the bottom, under the atoms' taller white ones.
  for (int frame : rejected_frames) {
    const int x = X(frame);
    cv::line(strip, cv::Point(x, (tick_y0_ + strip_height_) / 2), cv::Point(x, strip_height_ - 2), RejectedColor(),
             scale.Thickness(1.5));
  }
  background_ = TranslucentStrip(strip);
}

int OverlayTimeline::X(int frame) const {
  const int last = std::max(1, num_frames_ - 1);
  return x0_ + static_cast<int>(std::lround(static_cast<double>(x1_ - x0_) * frame / last));
}

std::vector<const OverlayTimeline::Onset*> OverlayTimeline::Recent(int frame) const {
  std::vector<const Onset*> recent;
  for (const Onset& onset : onsets_) {
    if (onset.frame > frame) break;
    recent.push_back(&onset);
  }
  std::reverse(recent.begin(), recent.end());
  if (recent.size() > 3) recent.resize(3);
  return recent;
}

std::string OverlayTimeline::OnsetText(const Onset& onset) {
  return "+" + onset.atom + " @" + std::to_string(onset.frame);
}

double OverlayTimeline::AtomFont() const { return scale_.FontScale(0.4); }

int OverlayTimeline::AtomLine() const {
  int baseline = 0;
  return cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, AtomFont(), 1, &baseline).height + baseline + 2;
}

std::vector<cv::Rect> OverlayTimeline::Areas(int frame) const {
  std::vector<cv::Rect> areas = {cv::Rect(0, top_, width_, strip_height_)};
  int y = top_ - 4;
  for (const Onset* onset : Recent(frame)) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(OnsetText(*onset), cv::FONT_HERSHEY_SIMPLEX, AtomFont(), 1, &baseline);
    areas.emplace_back(4 - 2, y - size.height - 2, size.width + 4, size.height + baseline + 4);
    y -= AtomLine();
  }
  return areas;
}

void OverlayTimeline::Draw(int frame, OverlayLayer& layer, TextSprites& text) const {
  const cv::Rect rect(0, top_, width_, strip_height_);
  background_.Lay(layer, rect);
  cv::Mat roi = layer.pixels()(rect);
  // Atoms appear on the strip as they become true.
  for (const Onset& onset : onsets_) {
    if (onset.frame > frame) break;
    const int x = X(onset.frame);
    cv::line(roi, cv::Point(x, tick_y0_), cv::Point(x, strip_height_ - 2), cv::Scalar(255, 255, 255, 255), 1);
  }
  const int x = X(frame);
  cv::line(roi, cv::Point(x, 0), cv::Point(x, strip_height_ - 1), cv::Scalar(255, 255, 255, 255),
           std::max(1, static_cast<int>(std::lround(2 * scale_.scale))));
  // The newest atoms that became true, just above the strip.
  const double font = AtomFont();
  int y = top_ - 4;
  const std::vector<const Onset*> shown = Recent(frame);
  for (size_t k = 0; k < shown.size(); ++k, y -= AtomLine())
    text.Draw(layer, OnsetText(*shown[k]), cv::Point(4, y), font,
              k == 0 ? cv::Scalar(255, 255, 255) : cv::Scalar(190, 190, 190), true);
}

}  // namespace motive
