// Temporal segmentation from object pose tracks (paper, "Temporal
// Segmentation"): an object is being manipulated while it moves; each
// segment is one manipulation of one object.
#pragma once

#include "reasoning/params.h"
#include "reasoning/types.h"

#include <string_view>
#include <vector>

namespace motive {

/// Thresholds with hysteresis: a segment starts when any "enter" test fires
/// and ends once the object has been still ("leave" tests) and, with
/// require_support, lying on the table for rest_frames known frames.
struct SegmentationParams {
  int smoothing_half_window = 7;       ///< frames each side for the local linear fit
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

/// The segments of one track; `mesh` (may be null or empty) gives the support test.
std::vector<Segment> SegmentTrack(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                  const SegmentationParams& params);

}  // namespace motive
