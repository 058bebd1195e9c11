#include "reasoning/pooling.h"

#include "reasoning/atoms.h"

#include <stdexcept>

namespace motive {

namespace {

// The container each ingredient was cooked in, as obj ids (0: none).
int CookingContainer(const PredicateTimeline& timeline, const std::string& cooked_atom) {
  for (const LatchedOnset& onset : timeline.onsets)
    if (onset.atom == cooked_atom) return onset.container_obj_id;
  return 0;
}

}  // namespace

std::vector<std::string> PoolGoal(const Domain& domain, const std::vector<Segment>& segments,
                                  const std::vector<std::vector<std::string>>& intended_per_segment,
                                  const PredicateTimeline& timeline) {
  if (intended_per_segment.size() != segments.size())
    throw std::invalid_argument("PoolGoal: one list of intended atoms per segment expected");
  std::vector<std::string> goal;
  for (size_t i = 0; i < segments.size(); ++i) {
    for (const std::string& atom : intended_per_segment[i]) {
      const Atom parsed = ParseAtom(atom);
      if (parsed.name == kOnStovePredicate && parsed.args.size() == 1) {
        bool precondition = false;
        for (size_t j = i; j < segments.size() && !precondition; ++j) {
          for (const std::string& later : intended_per_segment[j]) {
            if (ParseAtom(later).name != kCookedPredicate) continue;
            const ObjectModel* container = domain.FindObjectById(CookingContainer(timeline, later));
            if (container && container->name == parsed.args[0]) precondition = true;
          }
        }
        if (precondition) continue;
      }
      if (IsRegionAtom(domain, atom)) {
        const ObjectModel* object = domain.FindObject(parsed.args[0]);
        int last = -1;
        for (size_t j = i; j < segments.size(); ++j)
          if (object && segments[j].obj_id == object->obj_id) last = static_cast<int>(j);
        if (last > static_cast<int>(i) &&
            !SetContains(StateAfter(timeline, segments[static_cast<size_t>(last)]), atom))
          continue;  // undone later
      }
      goal.push_back(atom);
    }
  }
  return SortedUnique(std::move(goal));
}

}  // namespace motive
