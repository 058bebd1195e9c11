// The JSON form of a decision's hypotheses, one mapping for the two places
// that write it: the decisions.evidence column (docs/store.md) and the
// decisions export (FORMATS.md, exporters/decisions_export). Its users link
// nlohmann_json themselves (store links it privately).
#pragma once

#include "reasoning/types.h"

#include <nlohmann/json.hpp>

namespace motive {

/// `value` as a JSON number, or null when it is not finite.
nlohmann::json JsonNumberOrNull(double value);

/// A hypothesis as JSON: kind ("task" or "motion"), atom (null when empty),
/// cost_from_start, exact_cost_from_start, cost_from_end, log_likelihood,
/// log_prior (each null when not finite), planner_status (in words) and
/// planner_failed_queries (0, 1 or 2: its queries the planner did not
/// solve). Its paths are left out.
nlohmann::json HypothesisJson(const Hypothesis& hypothesis);

}  // namespace motive
