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

/// A recognition as JSON (FORMATS.md `recognition`): `frames`, `posterior`
/// ({"task": [...], "motion": [...]}, each kind summed over its hypotheses),
/// `recognized_frame` and `recognized_fraction` (null when never
/// recognized); and, for readers that want more, `cost_source`,
/// `observed_cost` per frame, `hypotheses` (per compared hypothesis: its
/// index in the decision's hypotheses, kind, atom, cost_from_start,
/// cost_to_go, log_likelihood and posterior per frame; infinite costs as
/// null) and `queries` (answered, in_goal, failed, exact_searches).
nlohmann::json RecognitionJson(const Recognition& recognition);

/// The recognition RecognitionJson wrote. Throws nlohmann::json::exception
/// (or std::invalid_argument for series of unequal lengths) on other JSON.
Recognition RecognitionFromJson(const nlohmann::json& json, int start_frame, int end_frame);

}  // namespace motive
