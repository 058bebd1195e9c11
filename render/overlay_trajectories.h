// The observed trajectories an overlay draws, simplified once per track:
// an object at rest costs no geometry, a smooth motion a few dozen points.
#pragma once

#include "reasoning/types.h"

#include <Eigen/Core>

#include <vector>

namespace motive {

/// A point of a simplified trajectory.
struct TrajectoryPoint {
  int frame = 0;
  Eigen::Vector3d p_W;
  bool starts_run = false;  ///< the track was unknown just before it: do not join to the previous point
};

/// The known positions of `track` in frame order, simplified to within a
/// millimetre or two (points closer than 2 mm to the previous dropped, then
/// Douglas-Peucker per run of known frames, whose ends are kept).
std::vector<TrajectoryPoint> SimplifiedTrajectory(const ObjectTrack& track);

/// The known samples of `track` that were corrected by hand (PoseSample::corrected), in frame order, none
/// dropped: the overlay marks each (CorrectedColor).
std::vector<TrajectoryPoint> CorrectedPoints(const ObjectTrack& track);

}  // namespace motive
