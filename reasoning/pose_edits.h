// What a correction of poses by hand changes (`motive pose set`, `pose
// reject`, `pose interpolate`; app/editing.cc), as pure functions: which
// frames of which objects a stored decision read, which decisions a change
// of poses therefore makes stale, the poses an interpolation by hand fills
// in, and the rotation of a roll-pitch-yaw triple.
//
// A pose edit never re-segments: segments keep their frames.
#pragma once

#include "reasoning/segment_edits.h"
#include "reasoning/types.h"

#include <optional>
#include <vector>

namespace motive {

/// Frames [first_frame, last_frame] (inclusive) of one object's poses.
struct PoseFrames {
  int obj_id = 0;
  int first_frame = 0;
  int last_frame = 0;

  bool Overlaps(const PoseFrames& o) const {
    return obj_id == o.obj_id && first_frame <= o.last_frame && o.first_frame <= last_frame;
  }
};

/// The frames of the poses the decision of segment `index` reads, given the
/// demo's segments and its tracks (for which samples are known), sorted by
/// object and frame, ranges of one object merged. With w the run's
/// smoothing_half_window and a rest of an object a maximal run of frames
/// outside its segments (RestRobustTracks gives the rest one robust pose,
/// made of all of its frames; an object without segments rests throughout):
///   - the moving object over [start − max(w, 5), end + max(w, 5)]: its
///     smoothed trajectory (C(ξ)), s and q (the start frame and the 5 before
///     it, the end frame and the 5 after it);
///   - every other object at the segment's start frame: its pose as an
///     obstacle of the C* queries and in the blocking tests (the nearest
///     known sample when that frame has none: the frames up to the known
///     samples either side, or to the track's end where there is none);
///   - the object of every later segment of another object over
///     [start − w, end + w]: its swept hull, which s and q are tested against;
/// each widened to the whole of every rest of its object that it touches or
/// borders. Not in it: the tracking noise measured over the whole track,
/// which sets only a decision's `uncertain` flag; and the predicates, which
/// PoseEditStaleSegments recomputes instead.
std::vector<PoseFrames> DecisionPoseDependencies(const DemoTracks& tracks, const std::vector<Segment>& segments,
                                                 int index, int smoothing_half_window);

/// Segments whose stored decisions no longer hold after the poses of
/// `changed` went from `before` to `after` (segments unchanged): those whose
/// DecisionPoseDependencies (for each run's smoothing window, on either
/// tracks) overlap a changed range, and those whose task predicates or
/// blocked/unblocked sets differ when recomputed on `after` (StaleSegments
/// with nothing changed: the predicate timeline reads every frame, e.g. the
/// onset of in(X,C)). Sorted ids.
std::vector<int64_t> PoseEditStaleSegments(const Domain& domain, const DemoTracks& before, const DemoTracks& after,
                                           const std::vector<Segment>& segments, const std::vector<PriorRun>& runs,
                                           const std::vector<PoseFrames>& changed);

/// The rotation of roll R, pitch P, yaw Y in degrees, extrinsic X-Y-Z (about
/// the fixed world axes x, then y, then z): Rz(Y)·Ry(P)·Rx(R).
Eigen::Matrix3d RotationFromRpyDegrees(double roll, double pitch, double yaw);
/// Its inverse: roll, pitch, yaw in degrees (pitch in [−90, 90]).
Eigen::Vector3d RpyDegreesFromRotation(const Eigen::Matrix3d& R);

/// The frames an interpolation by hand of frames [first, last] starts and
/// ends from: the nearest frame before `first` and the nearest after `last`
/// whose pose is observed (by the tracker or set by hand); interpolated
/// poses are not anchors. nullopt on a side without one.
struct InterpolationAnchors {
  std::optional<int> before;
  std::optional<int> after;
};
InterpolationAnchors FindInterpolationAnchors(const ObjectTrack& track, int first, int last);

/// The poses of frames [first, last] interpolated between the samples at
/// frames `before` < first and `after` > last (InterpolatePose of
/// reasoning/tracks.h: translation linear, rotation by SLERP): status
/// interpolated, score 0, corrected. Index k is frame first + k.
std::vector<PoseSample> InterpolateFrames(const ObjectTrack& track, int first, int last, int before, int after);

/// A segment of `segments` that `changed` overlaps and whose object now
/// stands still (StillObjectWarning on `after`) where it did not on
/// `before`: one warning per such segment.
std::vector<std::string> StillObjectWarnings(const Domain& domain, const DemoTracks& before, const DemoTracks& after,
                                             const std::vector<Segment>& segments,
                                             const std::vector<PoseFrames>& changed);

}  // namespace motive
