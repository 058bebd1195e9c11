#include "reasoning/symbolic_planner.h"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace motive {
namespace {

using pddl::Join;

using Bits = std::vector<uint64_t>;

struct BitsHash {
  size_t operator()(const Bits& bits) const {
    uint64_t hash = 1469598103934665603ull;
    for (uint64_t word : bits) {
      hash ^= word;
      hash *= 1099511628211ull;
      hash ^= hash >> 29;
    }
    return static_cast<size_t>(hash);
  }
};

bool Test(const Bits& bits, int index) { return (bits[static_cast<size_t>(index) / 64] >> (index % 64)) & 1u; }
void Set(Bits& bits, int index, bool value) {
  const uint64_t mask = uint64_t{1} << (index % 64);
  if (value)
    bits[static_cast<size_t>(index) / 64] |= mask;
  else
    bits[static_cast<size_t>(index) / 64] &= ~mask;
}

class AtomIndex {
 public:
  int Id(const Literal& literal) {
    Literal positive = literal;
    positive.negated = false;
    const auto [it, inserted] = ids_.emplace(std::move(positive), static_cast<int>(ids_.size()));
    return it->second;
  }
  int size() const { return static_cast<int>(ids_.size()); }

 private:
  std::map<Literal, int> ids_;
};

struct CompiledAction {
  std::vector<int> positive_pre, negative_pre, add, del;
};

}  // namespace

std::string ToString(TaskPlanStatus status) {
  switch (status) {
    case TaskPlanStatus::kSolved: return "solved";
    case TaskPlanStatus::kUnreachable: return "unreachable";
    case TaskPlanStatus::kExpansionLimit: return "expansion limit";
  }
  return "unknown";
}

TaskPlanResult SolveTaskPlan(const StripsDomain& domain, const StripsProblem& problem, const TaskPlannerOptions& options) {
  TaskPlanResult result;
  const std::vector<GroundAction> actions = GroundActions(domain, problem);
  result.ground_actions = static_cast<int64_t>(actions.size());

  AtomIndex index;
  std::vector<int> init_ids;
  for (const auto& l : problem.init) init_ids.push_back(index.Id(l));
  std::vector<int> goal_positive, goal_negative;
  for (const auto& l : problem.goal) (l.negated ? goal_negative : goal_positive).push_back(index.Id(l));
  std::vector<CompiledAction> compiled(actions.size());
  for (size_t a = 0; a < actions.size(); ++a) {
    for (const auto& l : actions[a].preconditions) (l.negated ? compiled[a].negative_pre : compiled[a].positive_pre).push_back(index.Id(l));
    for (const auto& l : actions[a].add_effects) compiled[a].add.push_back(index.Id(l));
    for (const auto& l : actions[a].delete_effects) compiled[a].del.push_back(index.Id(l));
  }
  const size_t words = static_cast<size_t>(index.size()) / 64 + 1;
  Bits start(words, 0);
  for (int id : init_ids) Set(start, id, true);

  const auto unsatisfied = [&](const Bits& state) {
    int count = 0;
    for (int id : goal_positive) count += Test(state, id) ? 0 : 1;
    for (int id : goal_negative) count += Test(state, id) ? 1 : 0;
    return count;
  };

  // A goal atom that is false now and that no action can change is a reason
  // worth naming, rather than a search that exhausts the state space.
  std::set<int> added, deleted;
  for (const auto& c : compiled) {
    added.insert(c.add.begin(), c.add.end());
    deleted.insert(c.del.begin(), c.del.end());
  }
  std::vector<std::string> impossible;
  for (const auto& l : problem.goal) {
    const int id = index.Id(l);
    if (!l.negated && !Test(start, id) && !added.count(id)) impossible.push_back(FormatLiteral(l));
    if (l.negated && Test(start, id) && !deleted.count(id)) impossible.push_back(FormatLiteral(l));
  }
  if (!impossible.empty()) {
    result.status = TaskPlanStatus::kUnreachable;
    result.reason = "no action can achieve " + Join(impossible, ", ") + " and " +
                    (impossible.size() == 1 ? "it does" : "they do") + " not hold initially";
    return result;
  }

  // The most goal literals a single action can achieve: dividing by it keeps
  // the count of unsatisfied goal literals admissible and consistent.
  int most_per_action = 1;
  {
    const std::set<int> positive(goal_positive.begin(), goal_positive.end());
    const std::set<int> negative(goal_negative.begin(), goal_negative.end());
    for (const auto& c : compiled) {
      int achieved = 0;
      for (int id : c.add) achieved += positive.count(id) ? 1 : 0;
      for (int id : c.del) achieved += negative.count(id) ? 1 : 0;
      most_per_action = std::max(most_per_action, achieved);
    }
  }
  const auto heuristic = [&](const Bits& state) { return (unsatisfied(state) + most_per_action - 1) / most_per_action; };

  struct Node {
    Bits state;
    int64_t parent = -1;
    int action = -1;
    int g = 0;
  };
  std::vector<Node> nodes;
  std::unordered_map<Bits, int64_t, BitsHash> best;  // state → node with the lowest g so far
  std::unordered_set<Bits, BitsHash> closed;
  using Entry = std::tuple<int, int, int64_t>;  // f, −g (deeper first), node index (generated first)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  nodes.push_back({start, -1, -1, 0});
  best.emplace(start, 0);
  open.emplace(heuristic(start), 0, 0);
  result.generated = 1;

  while (!open.empty()) {
    const auto [f, negative_g, node_index] = open.top();
    open.pop();
    (void)f;
    (void)negative_g;
    const Bits state = nodes[static_cast<size_t>(node_index)].state;
    if (closed.count(state)) continue;
    if (best.at(state) != node_index) continue;  // a shorter way here was found later
    closed.insert(state);
    const int g = nodes[static_cast<size_t>(node_index)].g;
    if (unsatisfied(state) == 0) {
      for (int64_t at = node_index; nodes[static_cast<size_t>(at)].parent >= 0; at = nodes[static_cast<size_t>(at)].parent)
        result.plan.push_back(actions[static_cast<size_t>(nodes[static_cast<size_t>(at)].action)]);
      std::reverse(result.plan.begin(), result.plan.end());
      result.status = TaskPlanStatus::kSolved;
      return result;
    }
    if (result.expansions >= options.max_expansions) {
      result.status = TaskPlanStatus::kExpansionLimit;
      result.reason = "stopped after " + std::to_string(result.expansions) +
                      " expansions without reaching the goal (raise --max-expansions)";
      return result;
    }
    ++result.expansions;
    for (size_t a = 0; a < compiled.size(); ++a) {
      const CompiledAction& c = compiled[a];
      bool applicable = true;
      for (int id : c.positive_pre) applicable = applicable && Test(state, id);
      for (int id : c.negative_pre) applicable = applicable && !Test(state, id);
      if (!applicable) continue;
      Bits next = state;
      for (int id : c.del) Set(next, id, false);
      for (int id : c.add) Set(next, id, true);
      if (next == state || closed.count(next)) continue;
      const auto it = best.find(next);
      if (it != best.end() && nodes[static_cast<size_t>(it->second)].g <= g + 1) continue;
      nodes.push_back({next, node_index, static_cast<int>(a), g + 1});
      const int64_t next_index = static_cast<int64_t>(nodes.size()) - 1;
      best[next] = next_index;
      open.emplace(g + 1 + heuristic(next), -(g + 1), next_index);
      ++result.generated;
    }
  }
  result.status = TaskPlanStatus::kUnreachable;
  result.reason = "all " + std::to_string(closed.size()) + " reachable states were searched; none satisfies the goal";
  return result;
}

std::vector<Literal> SimulatePlan(const StripsProblem& problem, const std::vector<GroundAction>& plan) {
  std::set<Literal> state(problem.init.begin(), problem.init.end());
  for (size_t step = 0; step < plan.size(); ++step) {
    const GroundAction& action = plan[step];
    for (const auto& l : action.preconditions) {
      Literal positive = l;
      positive.negated = false;
      if (state.count(positive) == (l.negated ? 1u : 0u))
        throw PddlError("step " + std::to_string(step + 1) + " " + action.ToString() + ": precondition " +
                        FormatLiteral(l) + " does not hold");
    }
    for (const auto& l : action.delete_effects) state.erase(l);
    for (const auto& l : action.add_effects) state.insert(l);
  }
  return {state.begin(), state.end()};
}

bool GoalHolds(const StripsProblem& problem, const std::vector<Literal>& state) {
  for (const auto& l : problem.goal) {
    Literal positive = l;
    positive.negated = false;
    if (std::binary_search(state.begin(), state.end(), positive) == l.negated) return false;
  }
  return true;
}

}  // namespace motive
