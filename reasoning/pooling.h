// Task predicate pooling (paper, "Task Predicate Pooling"): the goal of a
// demo from the intended task predicates of its segments.
#pragma once

#include "reasoning/predicates.h"
#include "reasoning/types.h"

#include <string>
#include <vector>

namespace motive {

/// The goal, sorted: every atom in `intended_per_segment` (one list per
/// segment), minus on_stove(C) where the same or a later segment intends
/// cooked(X) cooked in C (a precondition of cook(X, C), FORMATS.md
/// "Operators"; in(X,C) is also one but stays true, so it stays), and minus
/// region atoms R(X) that X's last segment leaves false (undone later).
std::vector<std::string> PoolGoal(const Domain& domain, const std::vector<Segment>& segments,
                                  const std::vector<std::vector<std::string>>& intended_per_segment,
                                  const PredicateTimeline& timeline);

}  // namespace motive
