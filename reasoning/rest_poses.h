// Robust rest poses (DESIGN.md "The method", steps 3-5): a resting object's
// pose is estimated once over its whole rest, not read off one noisy frame,
// so that its atoms, its start and end poses s and q, and its place as an
// obstacle do not flicker with the tracker's noise.
#pragma once

#include "reasoning/types.h"

#include <vector>

namespace motive {

/// A robust pose of `track` over frames [first, last]: the per-axis median
/// of the observed positions (of the known ones when none was observed) and
/// a trimmed mean of the rotations modulo the symmetries. `spread` (when not
/// null) receives the robust per-axis standard deviation of the positions.
/// Returns false when the range holds no known sample.
bool RobustRestPose(const ObjectTrack& track, int first, int last, const ObjectSymmetries& symmetries,
                    Eigen::Isometry3d* X_WO, double* spread = nullptr);

/// `tracks` with each rest of each object (a maximal run of frames outside
/// its segments) replaced by one robust pose (RobustRestPose) in every known
/// sample, statuses kept. A segment's first and last frames, where the
/// motion starts from and comes back to rest, take the adjacent rest's pose
/// when they lie within its noise (4 spreads, at least 2 cm and 0.2 rad) of
/// it. Objects without segments rest throughout.
DemoTracks RestRobustTracks(const Domain& domain, const DemoTracks& tracks, const std::vector<Segment>& segments);

}  // namespace motive
