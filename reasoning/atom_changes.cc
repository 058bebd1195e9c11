// The atoms of a demo as changes (reasoning/atom_changes.h).
#include "reasoning/atom_changes.h"

#include "reasoning/atoms.h"
#include "reasoning/rest_poses.h"

#include <algorithm>
#include <cstddef>
#include <set>
#include <utility>

namespace motive {

PredicateTimeline DemoAtomTimeline(const Domain& domain, const DemoTracks& tracks,
                                   const std::vector<Segment>& segments) {
  // As PrepareDemo (reasoning/inverse_planning.cc) computes the evidence's timeline.
  const DemoTracks rest_tracks = RestRobustTracks(domain, tracks, segments);
  return EvaluatePredicates(domain, rest_tracks, segments);
}

std::vector<AtomChange> AtomChanges(const PredicateTimeline& timeline) {
  std::vector<AtomChange> changes;
  std::vector<std::string> before;
  for (int frame = 0; frame < timeline.num_frames(); ++frame) {
    std::vector<std::string> now = SortedUnique(timeline.atoms[static_cast<size_t>(frame)]);
    const size_t first = changes.size();
    for (std::string& atom : SetDifference(before, now)) changes.push_back({frame, std::move(atom), false});
    for (std::string& atom : SetDifference(now, before)) changes.push_back({frame, std::move(atom), true});
    std::sort(changes.begin() + static_cast<std::ptrdiff_t>(first), changes.end(),
              [](const AtomChange& a, const AtomChange& b) { return a.atom < b.atom; });
    before = std::move(now);
  }
  return changes;
}

std::vector<std::string> AtomsAfterChanges(const std::vector<AtomChange>& changes, int frame) {
  std::set<std::string> atoms;
  for (const AtomChange& change : changes) {
    if (change.frame > frame) break;
    if (change.value)
      atoms.insert(change.atom);
    else
      atoms.erase(change.atom);
  }
  return {atoms.begin(), atoms.end()};
}

}  // namespace motive
