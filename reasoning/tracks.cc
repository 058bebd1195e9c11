#include "reasoning/tracks.h"

#include <algorithm>
#include <stdexcept>

namespace motive {

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WB,
                                  double t) {
  const Eigen::Quaterniond q_A(X_WA.rotation());
  const Eigen::Quaterniond q_B(X_WB.rotation());
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() = q_A.slerp(t, q_B).normalized().toRotationMatrix();
  X_WT.translation() = (1.0 - t) * X_WA.translation() + t * X_WB.translation();
  return X_WT;
}

int InterpolateShortGaps(ObjectTrack& track, int max_gap) {
  if (max_gap < 0) throw std::invalid_argument("InterpolateShortGaps: max_gap must be >= 0");
  auto& samples = track.samples;
  const int n = static_cast<int>(samples.size());
  int filled = 0;
  int previous_known = -1;
  for (int frame = 0; frame < n; ++frame) {
    if (!samples[static_cast<size_t>(frame)].known()) continue;
    const int gap = frame - previous_known - 1;
    if (previous_known >= 0 && gap > 0 && gap <= max_gap) {
      const Eigen::Isometry3d X_WA = samples[static_cast<size_t>(previous_known)].X_WO;
      const Eigen::Isometry3d X_WB = samples[static_cast<size_t>(frame)].X_WO;
      for (int missing = previous_known + 1; missing < frame; ++missing) {
        const double t = static_cast<double>(missing - previous_known) / (gap + 1);
        PoseSample& sample = samples[static_cast<size_t>(missing)];
        sample.X_WO = InterpolatePose(X_WA, X_WB, t);
        sample.score = 0.0;
        sample.status = PoseStatus::kInterpolated;
        ++filled;
      }
    }
    previous_known = frame;
  }
  return filled;
}

int InterpolateShortGaps(DemoTracks& tracks, int max_gap) {
  int filled = 0;
  for (auto& track : tracks.tracks) filled += InterpolateShortGaps(track, max_gap);
  return filled;
}

double MissingFraction(const ObjectTrack& track) {
  if (track.samples.empty()) return 0.0;
  const auto missing = std::count_if(track.samples.begin(), track.samples.end(),
                                     [](const PoseSample& s) { return !s.known(); });
  return static_cast<double>(missing) / static_cast<double>(track.samples.size());
}

double MissingFraction(const DemoTracks& tracks) {
  size_t total = 0;
  size_t missing = 0;
  for (const auto& track : tracks.tracks) {
    total += track.samples.size();
    for (const auto& s : track.samples) missing += s.known() ? 0 : 1;
  }
  return total == 0 ? 0.0 : static_cast<double>(missing) / static_cast<double>(total);
}

SmoothedTrack SmoothTrack(const ObjectTrack& track, double fps, int half_window) {
  if (half_window < 0) throw std::invalid_argument("SmoothTrack: half_window must be >= 0");
  if (!(fps > 0.0)) throw std::invalid_argument("SmoothTrack: fps must be positive");
  const int n = static_cast<int>(track.samples.size());
  SmoothedTrack out;
  out.known.assign(static_cast<size_t>(n), false);
  out.position.assign(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  out.velocity_known.assign(static_cast<size_t>(n), false);
  out.velocity.assign(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  for (int frame = 0; frame < n; ++frame) {
    // Fit p(τ) = a + b·(τ − frame) over the known samples in the window.
    double count = 0, sum_dt = 0, sum_dt2 = 0;
    Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum_p_dt = Eigen::Vector3d::Zero();
    const int first = std::max(0, frame - half_window);
    const int last = std::min(n - 1, frame + half_window);
    for (int tau = first; tau <= last; ++tau) {
      const PoseSample& s = track.samples[static_cast<size_t>(tau)];
      if (!s.known()) continue;
      const double dt = tau - frame;
      const Eigen::Vector3d p = s.X_WO.translation();
      count += 1;
      sum_dt += dt;
      sum_dt2 += dt * dt;
      sum_p += p;
      sum_p_dt += dt * p;
    }
    if (count == 0) continue;
    const double determinant = count * sum_dt2 - sum_dt * sum_dt;
    const size_t f = static_cast<size_t>(frame);
    out.known[f] = true;
    if (count >= 2 && determinant > 1e-12) {
      const Eigen::Vector3d slope = (count * sum_p_dt - sum_dt * sum_p) / determinant;
      out.position[f] = (sum_p - slope * sum_dt) / count;
      out.velocity[f] = slope * fps;
      out.velocity_known[f] = true;
    } else {
      out.position[f] = sum_p / count;
    }
  }
  return out;
}

double SmoothedPathLength(const SmoothedTrack& smoothed, int start_frame, int end_frame,
                          bool horizontal) {
  const int first = std::max(0, start_frame);
  const int last = std::min(smoothed.size() - 1, end_frame);
  double length = 0.0;
  int previous = -1;
  for (int frame = first; frame <= last; ++frame) {
    if (!smoothed.known[static_cast<size_t>(frame)]) continue;
    if (previous >= 0) {
      Eigen::Vector3d step =
          smoothed.position[static_cast<size_t>(frame)] - smoothed.position[static_cast<size_t>(previous)];
      if (horizontal) step.z() = 0.0;
      length += step.norm();
    }
    previous = frame;
  }
  return length;
}

const PoseSample* NearestKnownSample(const ObjectTrack& track, int frame) {
  const int n = static_cast<int>(track.samples.size());
  if (n == 0) return nullptr;
  frame = std::clamp(frame, 0, n - 1);
  for (int distance = 0; distance < n; ++distance) {
    const int before = frame - distance;
    const int after = frame + distance;
    if (before >= 0 && track.samples[static_cast<size_t>(before)].known())
      return &track.samples[static_cast<size_t>(before)];
    if (after < n && track.samples[static_cast<size_t>(after)].known())
      return &track.samples[static_cast<size_t>(after)];
    if (before < 0 && after >= n) break;
  }
  return nullptr;
}

}  // namespace motive
