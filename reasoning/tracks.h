// Pose-track utilities: filling short tracking dropouts, measuring what is
// missing, and smoothing positions for speeds and observed path lengths C(ξ)
// (paper Eq. 2).
#pragma once

#include "reasoning/types.h"

#include <vector>

namespace motive {

inline constexpr int kDefaultMaxInterpolationGap = 10;
/// Frames each side of the local fit that smooths positions, by default
/// (ReasoningParams::smoothing_half_window, SegmentationParams's).
inline constexpr int kDefaultSmoothingHalfWindow = 7;

/// The pose a fraction `t` in [0, 1] of the way from `X_WA` to `X_WB`:
/// translation linear, rotation by SLERP.
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& X_WA, const Eigen::Isometry3d& X_WB,
                                  double t);

/// Fills every run of at most `max_gap` missing frames that lies between two
/// known samples (status kInterpolated, score 0). Leading and trailing gaps
/// and longer gaps stay missing. Returns the number of samples filled.
int InterpolateShortGaps(ObjectTrack& track, int max_gap = kDefaultMaxInterpolationGap);
int InterpolateShortGaps(DemoTracks& tracks, int max_gap = kDefaultMaxInterpolationGap);

/// Fraction of frames without a known pose (0 for an empty track).
double MissingFraction(const ObjectTrack& track);
/// Fraction over all samples of all tracks of a demo.
double MissingFraction(const DemoTracks& tracks);

/// Positions and velocities from a local linear least-squares fit over the
/// known samples within ±half_window frames (Savitzky-Golay of order 1 that
/// tolerates dropouts and track ends). Frames without a known sample in the
/// window stay unknown.
struct SmoothedTrack {
  std::vector<bool> known;              ///< position estimated at this frame
  std::vector<Eigen::Vector3d> position;  ///< metres, world frame
  std::vector<bool> velocity_known;     ///< at least two samples in the window
  std::vector<Eigen::Vector3d> velocity;  ///< metres per second

  int size() const { return static_cast<int>(known.size()); }
};

SmoothedTrack SmoothTrack(const ObjectTrack& track, double fps, int half_window);

/// Length of the smoothed path over frames [start_frame, end_frame], joining
/// consecutive known positions; `horizontal` measures the x-y projection only.
double SmoothedPathLength(const SmoothedTrack& smoothed, int start_frame, int end_frame,
                          bool horizontal);

/// The known sample nearest to `frame` (searching earlier frames first on a
/// tie); nullptr when the track has none.
const PoseSample* NearestKnownSample(const ObjectTrack& track, int frame);

}  // namespace motive
