// The decisions export of FORMATS.md ("motive.decisions/1"), as JSON and as
// CSV (one row per hypothesis of each segment, the segment's fields repeated;
// docs/formats-extra.md), for one run: all demos or one.
#pragma once

#include "store/database.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace motive {

/// One segment of the export: index, frames, object, task predicates,
/// unblocks, observed cost, hypotheses, decision, intended, margin, reason,
/// uncertain (whether the demo's measured tracking noise could flip the
/// decision), uncertainty (the sentence saying why or why not) and
/// unreliable (whether it rests on a planner query that failed).
nlohmann::json SegmentDecisionJson(const SegmentDecision& decision, const Segment& segment, const Domain& domain);

/// The whole export for `run` over those of `demos` the run has a goal or a
/// decision for; each demo entry names the run (`run`, its id).
nlohmann::json DecisionsJson(Database& db, const RunRecord& run, const std::vector<DemoRecord>& demos);

/// The CSV form: a header and one row per hypothesis of each segment, the
/// segment's fields repeated in each (a segment without hypotheses gets one
/// row with the hypothesis fields empty, a demo without segments one row with
/// the goal only). The run and method columns are each demo's run: the entry
/// of the export's `runs` its `run` names, else the export's `run`. Columns:
/// docs/formats-extra.md.
std::string DecisionsCsv(const nlohmann::json& decisions_json);

/// The goals of a run as CSV: demo, task, atoms (';'-separated), true goal.
std::string GoalsCsv(const nlohmann::json& decisions_json);


}  // namespace motive
