#include "render/label_placer.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace motive {

void LabelPlacer::Reserve(const cv::Rect& area) {
  const cv::Rect inside = area & cv::Rect(0, 0, picture_.width, picture_.height);
  if (inside.area() <= 0) return;
  taken_.push_back(inside);
  reserved_.push_back(inside);
}

cv::Rect LabelPlacer::Clamped(cv::Rect box) const {
  box.x = std::clamp(box.x, 0, std::max(0, picture_.width - box.width));
  box.y = std::clamp(box.y, 0, std::max(0, picture_.height - box.height));
  return box;
}

bool LabelPlacer::Inside(const cv::Rect& box) const {
  return box.x >= 0 && box.y >= 0 && box.x + box.width <= picture_.width && box.y + box.height <= picture_.height;
}

bool LabelPlacer::IsFree(const cv::Rect& box) const {
  const cv::Rect grown(box.x - kGap, box.y - kGap, box.width + 2 * kGap, box.height + 2 * kGap);
  return std::none_of(taken_.begin(), taken_.end(), [&](const cv::Rect& t) { return (t & grown).area() > 0; });
}

std::optional<cv::Rect> LabelPlacer::Place(cv::Size size, cv::Point preferred) {
  if (size.width <= 0 || size.height <= 0 || size.width > picture_.width || size.height > picture_.height)
    return std::nullopt;
  const cv::Rect first = Clamped(cv::Rect(preferred, size));
  auto take = [&](const cv::Rect& box) {
    taken_.push_back(box);
    placed_.push_back(box);
    return std::optional<cv::Rect>(box);
  };
  if (IsFree(first)) return take(first);
  // Near the preferred place: rings of steps of one line vertically and half
  // a label sideways, nearest first.
  const int step_y = size.height + 2 * kGap + 1, step_x = std::max(4, size.width / 2);
  struct Candidate {
    cv::Rect box;
    long long distance;
  };
  std::vector<Candidate> near;
  for (int dy = -4; dy <= 4; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const cv::Rect box(first.x + dx * step_x, first.y + dy * step_y, size.width, size.height);
      if (!Inside(box)) continue;
      const long long ex = box.x - first.x, ey = box.y - first.y;
      near.push_back({box, ex * ex + ey * ey});
    }
  std::stable_sort(near.begin(), near.end(),
                   [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  for (const Candidate& c : near)
    if (IsFree(c.box)) return take(c.box);
  // Crowded: the free place nearest the preferred one on a grid over the picture.
  const int grid = std::max(2, std::min(size.height, 8));
  std::optional<cv::Rect> best;
  long long best_distance = std::numeric_limits<long long>::max();
  for (int y = 0; y + size.height <= picture_.height; y += grid)
    for (int x = 0; x + size.width <= picture_.width; x += grid) {
      const long long ex = x - first.x, ey = y - first.y;
      const long long distance = ex * ex + ey * ey;
      if (distance >= best_distance) continue;
      const cv::Rect box(x, y, size.width, size.height);
      if (IsFree(box)) {
        best = box;
        best_distance = distance;
      }
    }
  if (!best) return std::nullopt;
  return take(*best);
}

}  // namespace motive
