// Simplified trajectories for the overlay (render/overlay_trajectories.h).
#include "render/overlay_trajectories.h"

#include <algorithm>

namespace motive {
namespace {

// Douglas-Peucker on points[first..last]: keeps the points farther than
// `tolerance` from the chord.
void KeepFarPoints(const std::vector<TrajectoryPoint>& points, size_t first, size_t last, double tolerance,
                   std::vector<bool>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector3d a = points[first].p_W, b = points[last].p_W;
  const Eigen::Vector3d chord = b - a;
  const double length2 = chord.squaredNorm();
  double farthest = -1.0;
  size_t index = first;
  for (size_t i = first + 1; i < last; ++i) {
    const Eigen::Vector3d v = points[i].p_W - a;
    const double t = length2 > 0 ? std::clamp(v.dot(chord) / length2, 0.0, 1.0) : 0.0;
    const double distance = (v - t * chord).norm();
    if (distance > farthest) {
      farthest = distance;
      index = i;
    }
  }
  if (farthest <= tolerance) return;
  keep[index] = true;
  KeepFarPoints(points, first, index, tolerance, keep);
  KeepFarPoints(points, index, last, tolerance, keep);
}

}  // namespace

std::vector<TrajectoryPoint> SimplifiedTrajectory(const ObjectTrack& track) {
  constexpr double kMinStep = 0.002;
  constexpr double kTolerance = 0.0015;
  std::vector<TrajectoryPoint> points;
  bool previous_known = false;
  for (int f = 0; f < static_cast<int>(track.samples.size()); ++f) {
    const PoseSample& sample = track.samples[static_cast<size_t>(f)];
    if (!sample.known()) {
      previous_known = false;
      continue;
    }
    const Eigen::Vector3d p = sample.X_WO.translation();
    const bool starts_run = !previous_known;
    previous_known = true;
    if (!starts_run && !points.empty() && (p - points.back().p_W).norm() < kMinStep) continue;
    points.push_back({f, p, starts_run});
  }
  std::vector<bool> keep(points.size(), false);
  for (size_t first = 0; first < points.size();) {
    size_t last = first;
    while (last + 1 < points.size() && !points[last + 1].starts_run) ++last;
    keep[first] = keep[last] = true;
    KeepFarPoints(points, first, last, kTolerance, keep);
    first = last + 1;
  }
  std::vector<TrajectoryPoint> kept;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) kept.push_back(points[i]);
  return kept;
}

std::vector<TrajectoryPoint> CorrectedPoints(const ObjectTrack& track) {
  std::vector<TrajectoryPoint> points;
  for (int f = 0; f < static_cast<int>(track.samples.size()); ++f) {
    const PoseSample& sample = track.samples[static_cast<size_t>(f)];
    if (sample.known() && sample.corrected) points.push_back({f, sample.X_WO.translation(), false});
  }
  return points;
}

}  // namespace motive
