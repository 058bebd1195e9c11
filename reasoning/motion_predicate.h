// The motion predicate m_i (paper, "Motion Reasoning"): segment i, moving
// object b from s to q, frees a later segment j when b at s intersects the
// convex hull of j's object swept along j's trajectory and b at q does not.
#pragma once

#include "reasoning/planning.h"
#include "reasoning/types.h"

#include <functional>
#include <vector>

namespace motive {

/// The geometry the bookkeeping needs, injectable so that tests can use
/// exact shapes; defaults to Qhull (SweptHull) and FCL (MeshIntersectsHull).
struct MotionGeometry {
  std::function<ConvexHull3(const TriangleMesh&, const std::vector<Eigen::Isometry3d>&)> swept_hull;
  std::function<bool(const TriangleMesh&, const Eigen::Isometry3d&, const ConvexHull3&)> intersects;

  /// SweptHull with at most `max_poses` poses, and MeshIntersectsHull.
  static MotionGeometry Default(int max_poses = kDefaultSweptHullMaxPoses);
};

/// The pose s of the segment's object at its start frame: the orientation of
/// the nearest known sample, the position averaged over the known samples of
/// the start frame and the 5 frames before it (at rest); throws
/// std::invalid_argument when the object has no known pose.
Eigen::Isometry3d SegmentStartPose(const DemoTracks& tracks, const Segment& segment);
/// The pose q at its end frame, likewise (the end frame and 5 frames after it).
Eigen::Isometry3d SegmentEndPose(const DemoTracks& tracks, const Segment& segment);
/// The known poses of the segment's object over [start_frame, end_frame];
/// with smoothing_half_window > 0 their positions are smoothed (SmoothTrack)
/// so that tracker noise does not inflate swept hulls.
std::vector<Eigen::Isometry3d> SegmentTrajectory(const DemoTracks& tracks, const Segment& segment,
                                                 int smoothing_half_window = 0);

/// The swept hull of each segment's object along its trajectory; empty when
/// the object has no mesh or no known pose, or the hull is degenerate.
std::vector<ConvexHull3> SegmentSweptHulls(const Domain& domain, const DemoTracks& tracks,
                                           const std::vector<Segment>& segments,
                                           const MotionGeometry& geometry,
                                           int smoothing_half_window = 0);

/// Which later segments (of other objects) segment `index` blocks at its
/// start, and of those which it no longer blocks at its end.
struct BlockingRelation {
  std::vector<int> blocked;
  std::vector<int> unblocks;
};

BlockingRelation FindBlocking(const Domain& domain, const DemoTracks& tracks,
                              const std::vector<Segment>& segments,
                              const std::vector<ConvexHull3>& hulls, int index,
                              const MotionGeometry& geometry);

}  // namespace motive
