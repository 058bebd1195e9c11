#include "reasoning/motion_predicate.h"

#include "reasoning/collision.h"
#include "reasoning/hull.h"
#include "reasoning/tracks.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace motive {

MotionGeometry MotionGeometry::Default(int max_poses) {
  MotionGeometry geometry;
  geometry.swept_hull = [max_poses](const TriangleMesh& mesh,
                                    const std::vector<Eigen::Isometry3d>& X_WO_along) {
    return SweptHull(mesh, X_WO_along, max_poses);
  };
  geometry.intersects = [](const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO,
                           const ConvexHull3& hull) { return MeshIntersectsHull(mesh, X_WO, hull); };
  return geometry;
}

namespace {

const PoseSample& KnownSampleNear(const DemoTracks& tracks, const Segment& segment, int frame) {
  const ObjectTrack* track = tracks.Find(segment.obj_id);
  const PoseSample* sample = track ? NearestKnownSample(*track, frame) : nullptr;
  if (!sample) {
    throw std::invalid_argument("object " + std::to_string(segment.obj_id) +
                                " has no known pose near frame " + std::to_string(frame));
  }
  return *sample;
}

constexpr int kRestAveragingFrames = 5;

// Tracker noise (millimetres per frame) would move s and q, and with them
// C*(s→g) and C*(q→g); the object rests on the outer side of each boundary,
// so averaging a few resting frames there removes most of it.
Eigen::Isometry3d RestingPoseNear(const DemoTracks& tracks, const Segment& segment, int frame,
                                  int direction) {
  Eigen::Isometry3d X_WO = KnownSampleNear(tracks, segment, frame).X_WO;
  const ObjectTrack* track = tracks.Find(segment.obj_id);
  const int n = static_cast<int>(track->samples.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (int k = 0; k <= kRestAveragingFrames; ++k) {
    const int f = frame + direction * k;
    if (f < 0 || f >= n) break;
    const PoseSample& sample = track->samples[static_cast<size_t>(f)];
    if (!sample.known()) continue;
    sum += sample.X_WO.translation();
    ++count;
  }
  if (count > 0) X_WO.translation() = sum / count;
  return X_WO;
}

}  // namespace

Eigen::Isometry3d SegmentStartPose(const DemoTracks& tracks, const Segment& segment) {
  return RestingPoseNear(tracks, segment, segment.start_frame, -1);
}

Eigen::Isometry3d SegmentEndPose(const DemoTracks& tracks, const Segment& segment) {
  return RestingPoseNear(tracks, segment, segment.end_frame, +1);
}

std::vector<Eigen::Isometry3d> SegmentTrajectory(const DemoTracks& tracks, const Segment& segment,
                                                 int smoothing_half_window) {
  std::vector<Eigen::Isometry3d> poses;
  const ObjectTrack* track = tracks.Find(segment.obj_id);
  if (!track) return poses;
  SmoothedTrack smoothed;
  if (smoothing_half_window > 0) smoothed = SmoothTrack(*track, tracks.fps, smoothing_half_window);
  const int last = std::min(segment.end_frame, static_cast<int>(track->samples.size()) - 1);
  for (int frame = std::max(0, segment.start_frame); frame <= last; ++frame) {
    const PoseSample& sample = track->samples[static_cast<size_t>(frame)];
    if (!sample.known()) continue;
    Eigen::Isometry3d X_WO = sample.X_WO;
    if (smoothing_half_window > 0) X_WO.translation() = smoothed.position[static_cast<size_t>(frame)];
    poses.push_back(X_WO);
  }
  return poses;
}

std::vector<ConvexHull3> SegmentSweptHulls(const Domain& domain, const DemoTracks& tracks,
                                           const std::vector<Segment>& segments,
                                           const MotionGeometry& geometry,
                                           int smoothing_half_window) {
  std::vector<ConvexHull3> hulls(segments.size());
  for (size_t j = 0; j < segments.size(); ++j) {
    const ObjectModel* model = domain.FindObjectById(segments[j].obj_id);
    if (!model || model->mesh.empty()) continue;
    const std::vector<Eigen::Isometry3d> poses = SegmentTrajectory(tracks, segments[j], smoothing_half_window);
    if (poses.empty()) continue;
    try {
      hulls[j] = geometry.swept_hull(model->mesh, poses);
    } catch (const std::invalid_argument&) {
      // A flat mesh swept along a line spans no volume: it blocks nothing.
    }
  }
  return hulls;
}

BlockingRelation FindBlocking(const Domain& domain, const DemoTracks& tracks,
                              const std::vector<Segment>& segments,
                              const std::vector<ConvexHull3>& hulls, int index,
                              const MotionGeometry& geometry) {
  if (index < 0 || index >= static_cast<int>(segments.size()))
    throw std::out_of_range("FindBlocking: no segment " + std::to_string(index));
  if (hulls.size() != segments.size())
    throw std::invalid_argument("FindBlocking: one hull per segment expected");
  BlockingRelation relation;
  const Segment& segment = segments[static_cast<size_t>(index)];
  const ObjectModel* model = domain.FindObjectById(segment.obj_id);
  if (!model || model->mesh.empty()) return relation;
  const Eigen::Isometry3d X_WO_start = SegmentStartPose(tracks, segment);
  const Eigen::Isometry3d X_WO_end = SegmentEndPose(tracks, segment);
  for (size_t j = static_cast<size_t>(index) + 1; j < segments.size(); ++j) {
    if (segments[j].obj_id == segment.obj_id || hulls[j].empty()) continue;
    if (!geometry.intersects(model->mesh, X_WO_start, hulls[j])) continue;
    relation.blocked.push_back(static_cast<int>(j));
    if (!geometry.intersects(model->mesh, X_WO_end, hulls[j]))
      relation.unblocks.push_back(static_cast<int>(j));
  }
  return relation;
}

}  // namespace motive
