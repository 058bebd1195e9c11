// The evidence an overlay draws (reasoning/overlay_evidence.h).
#include "reasoning/overlay_evidence.h"

#include "reasoning/motion_predicate.h"

#include <stdexcept>

namespace motive {

OverlayEvidence ComputeOverlayEvidence(const Domain& domain, const DemoTracks& tracks,
                                       const std::vector<Segment>& segments,
                                       const std::vector<SegmentDecision>& decisions,
                                       const OverlayEvidenceParams& params) {
  OverlayEvidence evidence;
  evidence.timeline = EvaluatePredicates(domain, tracks, segments);
  const int num_segments = static_cast<int>(segments.size());
  bool any_blocked = false;
  for (const SegmentDecision& d : decisions)
    any_blocked = any_blocked || (d.segment_index >= 0 && d.segment_index < num_segments && !d.blocked.empty());
  if (any_blocked)
    evidence.swept_hulls = SegmentSweptHulls(domain, tracks, segments,
                                             MotionGeometry::Default(params.swept_hull_max_poses),
                                             params.smoothing_half_window);
  for (const Segment& s : segments) {
    std::optional<Eigen::Isometry3d> start, end;
    try {
      start = SegmentStartPose(tracks, s);
      end = SegmentEndPose(tracks, s);
    } catch (const std::invalid_argument&) {
      // An object never seen has no pose to draw.
    }
    evidence.start_poses.push_back(start);
    evidence.end_poses.push_back(end);
  }
  return evidence;
}

}  // namespace motive
