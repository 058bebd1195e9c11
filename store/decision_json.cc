#include "store/decision_json.h"

#include <cmath>

namespace motive {

using nlohmann::json;

json JsonNumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json HypothesisJson(const Hypothesis& h) {
  return {{"kind", h.kind == HypothesisKind::kTask ? "task" : "motion"},
          {"atom", h.atom.empty() ? json(nullptr) : json(h.atom)},
          {"cost_from_start", JsonNumberOrNull(h.cost_from_start)},
          {"exact_cost_from_start", JsonNumberOrNull(h.exact_cost_from_start)},
          {"cost_from_end", JsonNumberOrNull(h.cost_from_end)},
          {"log_likelihood", JsonNumberOrNull(h.log_likelihood)},
          {"log_prior", JsonNumberOrNull(h.log_prior)},
          {"planner_status", h.planner_status},
          {"planner_failed_queries", h.failed_queries}};
}

}  // namespace motive
