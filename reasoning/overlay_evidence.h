// The evidence an overlay draws that a run's stored decisions do not keep:
// the demo's predicate timeline, each segment's poses s and q, and the swept
// hulls of the segments a decision blocked, computed from the demo's tracks
// as the run computed them (EvaluatePredicates; SegmentStartPose and
// SegmentEndPose; SegmentSweptHulls with the run's smoothing and pose limit).
// The painter (render/overlay) draws them and computes nothing.
#pragma once

#include "reasoning/planning.h"
#include "reasoning/predicates.h"
#include "reasoning/tracks.h"
#include "reasoning/types.h"

#include <optional>
#include <vector>

namespace motive {

/// The run's parameters of the swept hulls (ReasoningParams' defaults
/// where a run does not say).
struct OverlayEvidenceParams {
  int smoothing_half_window = kDefaultSmoothingHalfWindow;
  int swept_hull_max_poses = kDefaultSweptHullMaxPoses;
};

struct OverlayEvidence {
  /// Atoms on every frame (EvaluatePredicates).
  PredicateTimeline timeline;
  /// Per segment, the swept hull of its object along its trajectory
  /// (SegmentSweptHulls); empty when no decision blocked a segment, since
  /// only the hulls of blocked segments are drawn.
  std::vector<ConvexHull3> swept_hulls;
  /// Per segment, its object's pose s at its start and q at its end
  /// (SegmentStartPose, SegmentEndPose); nullopt for an object never seen.
  std::vector<std::optional<Eigen::Isometry3d>> start_poses, end_poses;
};

/// The evidence of a demo with `decisions` (any order, matched by
/// segment_index; may be empty).
OverlayEvidence ComputeOverlayEvidence(const Domain& domain, const DemoTracks& tracks,
                                       const std::vector<Segment>& segments,
                                       const std::vector<SegmentDecision>& decisions,
                                       const OverlayEvidenceParams& params = {});

}  // namespace motive
