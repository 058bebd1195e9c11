// What an edit of a demo's segments changes, as pure functions of what the
// edit read (app/editing.cc reads a DemoSnapshot, calls these, and writes
// once): which stored decisions no longer hold, where a segment now stands
// among the demo's segments, and whether its object moves at all.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/types.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// One stored decision as the staleness test needs it: its segment and the
/// evidence it was made on, with segments named by id (not index), so that
/// it can be compared across an edit that re-indexes the segments.
struct PriorDecision {
  int64_t segment_id = 0;
  std::vector<std::string> task_predicates;
  std::vector<int64_t> blocked_ids;   ///< sorted
  std::vector<int64_t> unblocks_ids;  ///< sorted
};

/// The decisions of one run of a demo, with the parameters they were made with.
struct PriorRun {
  ReasoningParams params;
  std::vector<PriorDecision> decisions;
};

/// The ids of `segments` at `indices` (indices outside are skipped), sorted.
std::vector<int64_t> SortedSegmentIds(const std::vector<int>& indices, const std::vector<Segment>& segments);

/// Segments whose stored decisions no longer hold after the segments with
/// ids `changed` changed (moved, resized, added or deleted), given the
/// demo's segments now: the changed ones, those whose stored blocked set
/// refers to a changed one (its swept hull is the goal of their motion
/// hypothesis), and those whose task predicates or blocked/unblocked sets
/// differ when recomputed on `segments` (cheap: predicates, hulls and hull
/// tests, no planning). Decisions of deleted segments are skipped; a
/// decision whose evidence cannot be recomputed counts as stale. Sorted ids.
std::vector<int64_t> StaleSegments(const Domain& domain, const DemoTracks& tracks,
                                   const std::vector<Segment>& segments, const std::vector<PriorRun>& before,
                                   const std::vector<int64_t>& changed);

/// The position of segment `segment_id` in `segments`; −1 when it is not there.
int IndexOfSegment(const std::vector<Segment>& segments, int64_t segment_id);

/// A warning when the object stands still over the segment's frames (less
/// than 1 cm on the smoothed positions and less than 5° of rotation): a
/// boundary that was probably put on the wrong object or the wrong range.
/// Also when the object has no pose there. Empty when it moves.
std::optional<std::string> StillObjectWarning(const Domain& domain, const DemoTracks& tracks, const Segment& segment);

}  // namespace motive
