// Temporal segmentation from object pose tracks (paper, "Temporal
// Segmentation"): an object is being manipulated while it moves; each
// segment is one manipulation of one object.
#pragma once

#include "reasoning/params.h"
#include "reasoning/track_filter.h"
#include "reasoning/tracks.h"
#include "reasoning/types.h"

#include <string_view>
#include <vector>

namespace motive {

/// Thresholds with hysteresis: a segment starts when any "enter" test fires
/// and ends once the object has been still ("leave" tests) and, with
/// require_support, lying on the table for rest_frames known frames.
struct SegmentationParams {
  int smoothing_half_window = kDefaultSmoothingHalfWindow;  ///< frames each side for the local linear fit
  double speed_enter = 0.08;           ///< m/s
  double speed_leave = 0.04;           ///< m/s
  double displacement_enter = 0.03;    ///< m from the rest position
  double rotation_enter = 0.35;        ///< rad from the rest orientation (pouring tilts)
  double angular_speed_enter = 0.8;    ///< rad/s
  double angular_speed_leave = 0.3;    ///< rad/s
  int rest_frames = 8;                 ///< still frames needed to end a segment
  int merge_gap_frames = 5;            ///< segments of one object closer than this merge
  int min_segment_frames = 8;          ///< shorter segments are dropped as noise
  bool require_support = true;         ///< rest only with the lowest point near the table (z = 0)
  double support_tolerance = 0.03;     ///< m above the table that still counts as lying on it
  /// Noise-aware thresholds: each track's noise is measured at rest
  /// (EstimateTrackNoise) and every threshold above becomes at least what
  /// that noise produces there, so that a resting object gets no segment
  /// however noisy its track. The numbers above are then floors.
  bool adapt_to_noise = true;
  double noise_margin = 1.5;           ///< leave thresholds ≥ this × the 99th percentile of the signal at rest
  double noise_speed_target = 0.015;   ///< m/s: the smoothing widens until white noise moves the speed less than this
  int max_smoothing_half_window = 21;  ///< the widest it gets
  double min_displacement = 0.02;      ///< m: a segment moves its object at least this far from its start (or turns it past the rotation threshold)

  /// The parameters by name, with ranges (for `show params` / `set NAME VALUE`).
  ParamSet ToParamSet() const;
  /// Reads every parameter of `params` that this struct declares.
  static SegmentationParams FromParamSet(const ParamSet& params);
  /// Sets one parameter by name, checking its range.
  void Set(std::string_view name, double value);
};

/// Segments every track of `tracks`, sorted by start frame (then obj_id).
/// Missing poses neither start nor end a segment. Without a domain the
/// support test is skipped (no meshes).
std::vector<Segment> SegmentDemo(const Domain& domain, const DemoTracks& tracks,
                                 const SegmentationParams& params);
std::vector<Segment> SegmentDemo(const DemoTracks& tracks, const SegmentationParams& params);

/// The segments of one track; `mesh` (may be null or empty) gives the
/// support test; rotations are compared modulo `symmetries`.
std::vector<Segment> SegmentTrack(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                  const SegmentationParams& params, const ObjectSymmetries& symmetries = {});

/// The thresholds SegmentTrack applies to one track after adapting them to
/// its measured noise (the parameters themselves without adaptation or
/// without enough rest to measure).
struct EffectiveThresholds {
  int smoothing_half_window = 0;
  double speed_enter = 0, speed_leave = 0;
  double angular_speed_enter = 0, angular_speed_leave = 0;
  double displacement_enter = 0, rotation_enter = 0;
  double support_tolerance = 0;
  double min_displacement = 0;
  TrackNoise noise;
};
EffectiveThresholds SegmentationThresholds(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                           const SegmentationParams& params, const ObjectSymmetries& symmetries = {});

}  // namespace motive
