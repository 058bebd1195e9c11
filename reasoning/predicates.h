// The atoms of FORMATS.md evaluated on every frame of a demo, and each
// segment's task predicates ḡ_i: the atoms that become true over it and
// involve its object (paper, "Temporal Segmentation").
#pragma once

#include "reasoning/polygon2.h"
#include "reasoning/types.h"

#include <string>
#include <vector>

namespace motive {

/// Whether a point lies inside a region's polygon (even-odd rule; reasoning/polygon2.h).
using planar::PointInPolygon;

/// The first frame a latched atom (in, cooked) held, and for cooked(X) the
/// container it was cooked in.
struct LatchedOnset {
  std::string atom;
  int frame = 0;
  int container_obj_id = 0;  ///< cooked(X): the container C; in(X,C): C
  int ingredient_obj_id = 0;
};

/// Per-frame sorted atom sets of a demo.
struct PredicateTimeline {
  std::vector<std::vector<std::string>> atoms;  ///< index = frame
  std::vector<LatchedOnset> onsets;             ///< in order of frame

  int num_frames() const { return static_cast<int>(atoms.size()); }
  /// The atoms at `frame`, clamped to the demo (empty for an empty demo).
  const std::vector<std::string>& At(int frame) const;
};

/// Whether `X_WO` puts X over container C at `X_WC` in the pouring sense:
/// horizontal distance of the origins below C's radius (half its larger
/// x-y size), X's origin above C's, and X's upright axis (UprightAxis: its
/// symmetry axis where it has a continuous symmetry, else its z axis) tilted
/// more than 90° from world z.
bool IsPouringPose(const ObjectModel& container, const Eigen::Isometry3d& X_WC,
                   const Eigen::Isometry3d& X_WX, const ObjectSymmetries& ingredient_symmetries = {});

/// in(X,C) needs this many consecutive known frames in a pouring pose.
inline constexpr int kMinPouringFrames = 3;

/// Evaluates every atom on every frame, on the tracks with robust rest poses
/// (RestRobustTracks). R(X) holds when X is outside all of
/// its segments and its origin's x-y lies in one of R's polygons; in(X,C)
/// (from the first of kMinPouringFrames consecutive pouring frames)
/// and cooked(X) are latched; cooked(X) needs C to rest in an `on_stove`
/// region, with in(X,C), for cook_seconds (never, if the domain has no
/// on_stove predicate).
PredicateTimeline EvaluatePredicates(const Domain& domain, const DemoTracks& tracks,
                                     const std::vector<Segment>& segments);

/// The state just before the segment starts and just after it ends.
const std::vector<std::string>& StateBefore(const PredicateTimeline& timeline, const Segment& segment);
const std::vector<std::string>& StateAfter(const PredicateTimeline& timeline, const Segment& segment);

/// The task predicates of segment `index`, sorted: region atoms of its object
/// true after but not before it; in(X,C) for the pouring segment of X (the
/// one during which, else the last one before which, it first held);
/// cooked(X) for the last segment of the container ending before it first
/// held (the one that put the container on the stove; the pouring segment
/// when the container never moved before).
std::vector<std::string> SegmentTaskPredicates(const Domain& domain,
                                               const std::vector<Segment>& segments,
                                               const PredicateTimeline& timeline, int index);
/// The same for every segment.
std::vector<std::vector<std::string>> AllTaskPredicates(const Domain& domain,
                                                        const std::vector<Segment>& segments,
                                                        const PredicateTimeline& timeline);

}  // namespace motive
