// The task planner of the symbolic side (symbolic.h): A* over ground STRIPS
// states, deterministic and optimal in plan length, with the plan checks
// (simulating a plan, testing a goal) the exporters and tests use.
#pragma once

#include "reasoning/grounding.h"
#include "reasoning/strips.h"

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

enum class TaskPlanStatus { kSolved, kUnreachable, kExpansionLimit };
std::string ToString(TaskPlanStatus status);

struct TaskPlannerOptions {
  int64_t max_expansions = 200'000;  ///< states taken off the open list before giving up
};

struct TaskPlanResult {
  TaskPlanStatus status = TaskPlanStatus::kUnreachable;
  std::vector<GroundAction> plan;  ///< shortest plan when solved
  int64_t expansions = 0;
  int64_t generated = 0;
  int64_t ground_actions = 0;
  std::string reason;  ///< one sentence: why there is no plan (empty when solved)
};

/// A* over ground STRIPS states with unit action costs and the admissible,
/// consistent heuristic ⌈unsatisfied goal atoms / most goal atoms one action
/// adds⌉, so the plan is a shortest one. Ties go to the deeper state, then
/// to the state generated first: the same problem gives the same plan.
TaskPlanResult SolveTaskPlan(const StripsDomain& domain, const StripsProblem& problem, const TaskPlannerOptions& options = {});

/// The ground atoms (sorted) after applying `plan` to `problem`'s initial
/// state; throws PddlError naming the first step whose preconditions fail.
std::vector<Literal> SimulatePlan(const StripsProblem& problem, const std::vector<GroundAction>& plan);
/// Whether every goal literal holds in `state` (sorted ground atoms).
bool GoalHolds(const StripsProblem& problem, const std::vector<Literal>& state);

}  // namespace motive
