// The atoms of a demo frame by frame, as changes: each atom's truth is listed
// where it changes (FORMATS.md "Machine-readable command output", `motive
// atoms`). Computed on the same timeline the decisions read (PrepareDemo:
// EvaluatePredicates on the robust rest poses), so that what `atoms` says
// agrees with the task predicates the decisions report.
#pragma once

#include "reasoning/predicates.h"
#include "reasoning/types.h"

#include <string>
#include <vector>

namespace motive {

/// One change of an atom's truth: from `frame` on, `atom` is `value`.
struct AtomChange {
  int frame = 0;
  std::string atom;
  bool value = false;

  bool operator==(const AtomChange& other) const {
    return frame == other.frame && atom == other.atom && value == other.value;
  }
};

/// The predicate timeline of a demo as the decisions read it (PrepareDemo):
/// EvaluatePredicates on the tracks with robust rest poses (RestRobustTracks).
PredicateTimeline DemoAtomTimeline(const Domain& domain, const DemoTracks& tracks,
                                   const std::vector<Segment>& segments);

/// Every change of an atom's truth over `timeline`, in frame order and,
/// within a frame, in atom order: the atoms true at frame 0 become true
/// there; an atom that stops holding at frame F becomes false at F. Empty for
/// an empty timeline.
std::vector<AtomChange> AtomChanges(const PredicateTimeline& timeline);

/// The atoms true at `frame`, sorted, replaying `changes` (in frame order)
/// up to and including it.
std::vector<std::string> AtomsAfterChanges(const std::vector<AtomChange>& changes, int frame);

}  // namespace motive
