#include "reasoning/grounding.h"

#include <algorithm>
#include <functional>
#include <map>
#include <set>

namespace motive {

std::string GroundAction::ToString() const {
  std::string out = "(" + name;
  for (const auto& a : arguments) out += " " + a;
  return out + ")";
}

std::vector<GroundAction> GroundActions(const StripsDomain& domain, const StripsProblem& problem,
                                        int64_t max_ground_actions) {
  std::set<std::string> changed;
  for (const auto& action : domain.actions) {
    for (const auto& l : action.add_effects) changed.insert(l.predicate);
    for (const auto& l : action.delete_effects) changed.insert(l.predicate);
  }
  const std::set<Literal> init(problem.init.begin(), problem.init.end());
  std::vector<GroundAction> out;
  for (const auto& action : domain.actions) {
    const size_t n = action.parameters.size();
    std::vector<std::vector<std::string>> candidates(n);
    for (size_t i = 0; i < n; ++i)
      for (const auto& object : problem.objects)
        if (domain.IsSubtype(object.type, action.parameters[i].type)) candidates[i].push_back(object.name);
    // Static preconditions are checked as soon as their last variable is bound.
    std::vector<std::vector<const Literal*>> static_checks(n + 1);
    std::map<std::string, size_t> position;
    for (size_t i = 0; i < n; ++i) position[action.parameters[i].name] = i;
    for (const auto& l : action.preconditions) {
      if (changed.count(l.predicate)) continue;
      size_t last = 0;
      for (const auto& term : l.terms) last = std::max(last, position.at(term) + 1);
      static_checks[last].push_back(&l);
    }
    std::vector<std::string> binding(n);
    const auto substitute = [&](const Literal& l) {
      Literal ground = l;
      for (auto& term : ground.terms) term = binding[position.at(term)];
      return ground;
    };
    const auto statics_hold = [&](size_t level) {
      for (const Literal* l : static_checks[level]) {
        Literal ground = substitute(*l);
        const bool negated = ground.negated;
        ground.negated = false;
        if (init.count(ground) == (negated ? 1u : 0u)) return false;
      }
      return true;
    };
    std::function<void(size_t)> bind = [&](size_t i) {
      if (i == n) {
        GroundAction ground;
        ground.name = action.name;
        ground.arguments = binding;
        for (const auto& l : action.preconditions) ground.preconditions.push_back(substitute(l));
        for (const auto& l : action.add_effects) ground.add_effects.push_back(substitute(l));
        for (const auto& l : action.delete_effects) ground.delete_effects.push_back(substitute(l));
        out.push_back(std::move(ground));
        if (static_cast<int64_t>(out.size()) > max_ground_actions)
          throw PddlError("the problem has more than " + std::to_string(max_ground_actions) +
                          " ground actions; it is too large for this planner");
        return;
      }
      for (const auto& object : candidates[i]) {
        binding[i] = object;
        if (statics_hold(i + 1)) bind(i + 1);
      }
    };
    if (statics_hold(0)) bind(0);
  }
  return out;
}

}  // namespace motive
