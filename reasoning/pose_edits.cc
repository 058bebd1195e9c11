#include "reasoning/pose_edits.h"

#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace motive {
namespace {

// SegmentStartPose and SegmentEndPose average the start (end) frame and
// this many frames before (after) it (reasoning/motion_predicate.cc).
constexpr int kRestPoseFrames = 5;

/// The rests of `obj_id`: the maximal runs of frames in [0, num_frames) outside its segments.
std::vector<PoseFrames> Rests(const std::vector<Segment>& segments, int obj_id, int num_frames) {
  std::vector<bool> moving(static_cast<size_t>(std::max(0, num_frames)), false);
  for (const Segment& s : segments)
    if (s.obj_id == obj_id)
      for (int f = std::max(0, s.start_frame); f <= std::min(num_frames - 1, s.end_frame); ++f)
        moving[static_cast<size_t>(f)] = true;
  std::vector<PoseFrames> rests;
  for (int f = 0; f < num_frames; ++f) {
    if (moving[static_cast<size_t>(f)]) continue;
    if (!rests.empty() && rests.back().last_frame == f - 1) rests.back().last_frame = f;
    else rests.push_back({obj_id, f, f});
  }
  return rests;
}

/// `range` (clipped to the demo) with every rest of its object that it touches or borders.
PoseFrames WithRests(PoseFrames range, const std::vector<Segment>& segments, int num_frames) {
  range.first_frame = std::max(0, range.first_frame);
  range.last_frame = std::min(num_frames - 1, range.last_frame);
  const PoseFrames original = range;
  for (const PoseFrames& rest : Rests(segments, range.obj_id, num_frames))
    if (rest.first_frame <= original.last_frame + 1 && original.first_frame - 1 <= rest.last_frame) {
      range.first_frame = std::min(range.first_frame, rest.first_frame);
      range.last_frame = std::max(range.last_frame, rest.last_frame);
    }
  return range;
}

/// Frame `frame` of `obj_id`, or, when its sample is not known, the frames up to the nearest known samples
/// either side (to the track's ends where a side has none): what NearestKnownSample may pick.
PoseFrames NearestKnownFrames(const DemoTracks& tracks, int obj_id, int frame) {
  const ObjectTrack* track = tracks.Find(obj_id);
  const int n = tracks.num_frames;
  if (!track || n <= 0) return {obj_id, 0, n - 1};
  const auto known = [&](int f) {
    return f >= 0 && f < static_cast<int>(track->samples.size()) && track->samples[static_cast<size_t>(f)].known();
  };
  if (known(frame)) return {obj_id, frame, frame};
  int first = frame, last = frame;
  while (first > 0 && !known(first)) --first;
  while (last < n - 1 && !known(last)) ++last;
  return {obj_id, first, last};
}

/// Sorted by object and first frame, overlapping or adjacent ranges of one object merged.
std::vector<PoseFrames> Merged(std::vector<PoseFrames> ranges) {
  std::sort(ranges.begin(), ranges.end(), [](const PoseFrames& a, const PoseFrames& b) {
    return std::tie(a.obj_id, a.first_frame, a.last_frame) < std::tie(b.obj_id, b.first_frame, b.last_frame);
  });
  std::vector<PoseFrames> merged;
  for (const PoseFrames& r : ranges) {
    if (r.last_frame < r.first_frame) continue;
    if (!merged.empty() && merged.back().obj_id == r.obj_id && r.first_frame <= merged.back().last_frame + 1)
      merged.back().last_frame = std::max(merged.back().last_frame, r.last_frame);
    else
      merged.push_back(r);
  }
  return merged;
}

bool AnyOverlap(const std::vector<PoseFrames>& a, const std::vector<PoseFrames>& b) {
  for (const PoseFrames& x : a)
    for (const PoseFrames& y : b)
      if (x.Overlaps(y)) return true;
  return false;
}

}  // namespace

std::vector<PoseFrames> DecisionPoseDependencies(const DemoTracks& tracks, const std::vector<Segment>& segments,
                                                 int index, int smoothing_half_window) {
  if (index < 0 || index >= static_cast<int>(segments.size())) return {};
  const int n = tracks.num_frames;
  const int w = std::max(0, smoothing_half_window);
  const Segment& segment = segments[static_cast<size_t>(index)];
  std::vector<PoseFrames> ranges;
  // The moving object: its trajectory, s and q (with the nearest known sample's orientation where the start
  // or end frame has none).
  const int margin = std::max(w, kRestPoseFrames);
  ranges.push_back(
      WithRests({segment.obj_id, segment.start_frame - margin, segment.end_frame + margin}, segments, n));
  for (int frame : {segment.start_frame, segment.end_frame})
    ranges.push_back(WithRests(NearestKnownFrames(tracks, segment.obj_id, frame), segments, n));
  // The other objects at the start frame: the obstacles.
  std::set<int> others;
  for (const ObjectTrack& track : tracks.tracks)
    if (track.obj_id != segment.obj_id) others.insert(track.obj_id);
  for (int obj_id : others)
    ranges.push_back(WithRests(NearestKnownFrames(tracks, obj_id, segment.start_frame), segments, n));
  // The swept hulls of the later segments of other objects (FindBlocking's).
  for (size_t j = static_cast<size_t>(index) + 1; j < segments.size(); ++j) {
    const Segment& later = segments[j];
    if (later.obj_id == segment.obj_id) continue;
    ranges.push_back(WithRests({later.obj_id, later.start_frame - w, later.end_frame + w}, segments, n));
  }
  return Merged(std::move(ranges));
}

std::vector<int64_t> PoseEditStaleSegments(const Domain& domain, const DemoTracks& before, const DemoTracks& after,
                                           const std::vector<Segment>& segments, const std::vector<PriorRun>& runs,
                                           const std::vector<PoseFrames>& changed) {
  std::set<int64_t> stale;
  for (const PriorRun& run : runs) {
    for (const PriorDecision& decision : run.decisions) {
      const int index = IndexOfSegment(segments, decision.segment_id);
      if (index < 0) continue;
      const int w = run.params.smoothing_half_window;
      if (AnyOverlap(DecisionPoseDependencies(before, segments, index, w), changed) ||
          AnyOverlap(DecisionPoseDependencies(after, segments, index, w), changed))
        stale.insert(decision.segment_id);
    }
  }
  for (int64_t id : StaleSegments(domain, after, segments, runs, {})) stale.insert(id);
  return {stale.begin(), stale.end()};
}

Eigen::Matrix3d RotationFromRpyDegrees(double roll, double pitch, double yaw) {
  const double k = M_PI / 180.0;
  return (Eigen::AngleAxisd(yaw * k, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch * k, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyDegreesFromRotation(const Eigen::Matrix3d& R) {
  const double k = 180.0 / M_PI;
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll = 0.0, yaw = 0.0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only roll − yaw (or roll + yaw) is determined; yaw is taken as 0.
    roll = std::atan2(-R(1, 2), R(1, 1));
  }
  return {roll * k, pitch * k, yaw * k};
}

InterpolationAnchors FindInterpolationAnchors(const ObjectTrack& track, int first, int last) {
  InterpolationAnchors anchors;
  const int n = static_cast<int>(track.samples.size());
  const auto observed = [&](int f) { return track.samples[static_cast<size_t>(f)].status == PoseStatus::kObserved; };
  for (int f = std::min(first, n) - 1; f >= 0 && !anchors.before; --f)
    if (observed(f)) anchors.before = f;
  for (int f = std::max(last + 1, 0); f < n && !anchors.after; ++f)
    if (observed(f)) anchors.after = f;
  return anchors;
}

std::vector<PoseSample> InterpolateFrames(const ObjectTrack& track, int first, int last, int before, int after) {
  std::vector<PoseSample> samples;
  const Eigen::Isometry3d& A = track.samples.at(static_cast<size_t>(before)).X_WO;
  const Eigen::Isometry3d& B = track.samples.at(static_cast<size_t>(after)).X_WO;
  for (int f = first; f <= last; ++f) {
    PoseSample sample;
    sample.X_WO = InterpolatePose(A, B, static_cast<double>(f - before) / static_cast<double>(after - before));
    sample.score = 0.0;
    sample.status = PoseStatus::kInterpolated;
    sample.corrected = true;
    samples.push_back(sample);
  }
  return samples;
}

std::vector<std::string> StillObjectWarnings(const Domain& domain, const DemoTracks& before, const DemoTracks& after,
                                             const std::vector<Segment>& segments,
                                             const std::vector<PoseFrames>& changed) {
  std::vector<std::string> warnings;
  for (const Segment& s : segments) {
    if (!AnyOverlap({{s.obj_id, s.start_frame, s.end_frame}}, changed)) continue;
    const auto now = StillObjectWarning(domain, after, s);
    if (now && !StillObjectWarning(domain, before, s)) warnings.push_back(*now);
  }
  return warnings;
}

}  // namespace motive
