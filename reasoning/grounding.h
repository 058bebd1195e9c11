// Grounding for the task planner (symbolic_planner.h): every ground action
// of a STRIPS problem whose static preconditions hold, in a deterministic
// order.
#pragma once

#include "reasoning/strips.h"

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

/// A ground action: the operator and its arguments, with the ground atoms
/// it needs, adds and deletes.
struct GroundAction {
  std::string name;
  std::vector<std::string> arguments;
  std::vector<Literal> preconditions;
  std::vector<Literal> add_effects;
  std::vector<Literal> delete_effects;

  /// "(move_to_on_stove_region bowl counter hob_1)".
  std::string ToString() const;
};

/// Every ground action of `problem` whose static preconditions (atoms no
/// operator changes) hold initially, in a deterministic order (operators in
/// domain order, arguments in object order). Throws PddlError past
/// `max_ground_actions`.
std::vector<GroundAction> GroundActions(const StripsDomain& domain, const StripsProblem& problem,
                                        int64_t max_ground_actions = 2'000'000);

}  // namespace motive
