#include "exporters/decisions_export.h"

#include "store/decision_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

using nlohmann::json;

std::string ObjectName(const Domain& domain, int obj_id) {
  const ObjectModel* object = domain.FindObjectById(obj_id);
  return object ? object->name : std::to_string(obj_id);
}

std::string DecisionCsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvNumber(const json& value) {
  if (!value.is_number()) return "";
  std::ostringstream s;
  s << std::setprecision(10) << value.get<double>();
  return s.str();
}

std::string Join(const json& list, const char* separator) {
  std::string out;
  for (const auto& item : list) {
    if (!out.empty()) out += separator;
    out += item.is_string() ? item.get<std::string>() : item.dump();
  }
  return out;
}

/// The run object of a demo entry: the one of `runs` its `run` names, else the export's `run`.
const json& RunOfDemo(const json& decisions, const json& demo) {
  if (demo.contains("run") && decisions.contains("runs"))
    for (const auto& run : decisions["runs"])
      if (run["id"] == demo["run"]) return run;
  return decisions["run"];
}

}  // namespace

json SegmentDecisionJson(const SegmentDecision& decision, const Segment& segment, const Domain& domain) {
  json hypotheses = json::array();
  for (const auto& h : decision.hypotheses) hypotheses.push_back(HypothesisJson(h));
  return {{"index", decision.segment_index},
          {"start_frame", segment.start_frame},
          {"end_frame", segment.end_frame},
          {"object", ObjectName(domain, segment.obj_id)},
          {"origin", segment.origin == SegmentOrigin::kEdited ? "edited" : "automatic"},
          {"task_predicates", decision.task_predicates},
          {"blocked", decision.blocked},
          {"unblocks", decision.unblocks},
          {"observed_cost", JsonNumberOrNull(decision.observed_cost)},
          {"hypotheses", hypotheses},
          {"decision", decision.decision},
          {"intended", decision.intended},
          {"margin", JsonNumberOrNull(decision.margin)},
          {"reason", decision.reason},
          {"uncertain", decision.uncertain},
          {"uncertainty", decision.uncertainty},
          {"unreliable", decision.unreliable},
          {"recognition", decision.recognition ? RecognitionJson(*decision.recognition) : json(nullptr)}};
}

json DecisionsJson(Database& db, const RunRecord& run, const std::vector<DemoRecord>& demos) {
  const Domain domain = db.ReadDomain();
  json params = json::object();
  try {
    params = json::parse(run.params_json);
  } catch (const json::exception&) {
  }
  json out = {{"format", "motive.decisions/1"},
              {"run", {{"id", run.id}, {"method", run.method}, {"seed", run.seed}, {"params", params},
                       {"program_version", run.program_version}}},
              {"demos", json::array()}};
  for (const auto& demo : demos) {
    const auto goal = db.ReadGoal(run.id, demo.id);
    const auto decisions = db.ReadDecisions(run.id, demo.id);
    if (!goal && decisions.empty()) continue;
    const auto segments = db.ReadSegments(demo.id);
    json segment_list = json::array();
    for (const auto& stored : decisions) {
      const Segment& segment = segments.at(static_cast<size_t>(stored.decision.segment_index));
      json entry = SegmentDecisionJson(stored.decision, segment, domain);
      entry["stale"] = stored.stale;
      segment_list.push_back(std::move(entry));
    }
    json demo_json = {{"demo", demo.info.id},
                      {"run", run.id},
                      {"task", demo.info.task},
                      {"goal", goal ? json(goal->atoms) : json::array()},
                      {"segments", segment_list}};
    if (goal && goal->stale) demo_json["goal_stale"] = true;
    if (demo.info.has_goal) demo_json["true_goal"] = demo.info.goal;
    out["demos"].push_back(std::move(demo_json));
  }
  return out;
}

std::string DecisionsCsv(const json& decisions) {
  // The segment's fields, then one hypothesis's: one row per hypothesis.
  static const std::vector<std::string> kSegmentColumns = {
      "run",         "method",   "demo",   "task",            "goal",    "index",    "start_frame",
      "end_frame",   "object",   "origin", "task_predicates", "blocked", "unblocks", "observed_cost",
      "decision",    "intended", "margin", "uncertain",       "unreliable"};
  static const std::vector<std::string> kHypothesisColumns = {
      "hypothesis",    "hypothesis_kind", "hypothesis_atom", "cost_from_start", "exact_cost_from_start",
      "cost_from_end", "log_likelihood",  "log_prior",       "planner_status",  "planner_failed_queries"};
  // The segment's, added since: after every earlier column, so that none moves.
  static const std::vector<std::string> kLaterSegmentColumns = {"recognized_frame", "recognized_fraction"};
  std::ostringstream csv;
  std::string header;
  for (const auto* columns : {&kSegmentColumns, &kHypothesisColumns, &kLaterSegmentColumns})
    for (const auto& c : *columns) header += (header.empty() ? "" : ",") + c;
  csv << header << "\n";
  const std::string no_hypothesis(kHypothesisColumns.size(), ',');  // a comma before each empty field
  const auto flag = [](const json& s, const char* key) { return s.value(key, false) ? "true" : "false"; };
  for (const auto& demo : decisions["demos"]) {
    const json& run = RunOfDemo(decisions, demo);
    const std::string prefix = std::to_string(run["id"].get<int64_t>()) + "," +
                               DecisionCsvField(run["method"].get<std::string>()) + "," +
                               DecisionCsvField(demo["demo"].get<std::string>()) + "," +
                               DecisionCsvField(demo["task"].get<std::string>()) + "," + DecisionCsvField(Join(demo["goal"], ";"));
    if (demo["segments"].empty()) {
      csv << prefix << std::string(kSegmentColumns.size() - 5, ',') << no_hypothesis
          << std::string(kLaterSegmentColumns.size(), ',') << "\n";
      continue;
    }
    for (const auto& s : demo["segments"]) {
      std::ostringstream segment;
      segment << prefix << "," << s["index"].get<int>() << "," << s["start_frame"].get<int>() << ","
              << s["end_frame"].get<int>() << "," << DecisionCsvField(s["object"].get<std::string>()) << ","
              << DecisionCsvField(s.value("origin", "")) << "," << DecisionCsvField(Join(s["task_predicates"], ";")) << ","
              << DecisionCsvField(Join(s["blocked"], ";")) << "," << DecisionCsvField(Join(s["unblocks"], ";")) << ","
              << CsvNumber(s["observed_cost"]) << "," << s["decision"].get<std::string>() << ","
              << DecisionCsvField(Join(s["intended"], ";")) << "," << CsvNumber(s["margin"]) << "," << flag(s, "uncertain")
              << "," << flag(s, "unreliable");
      const json recognition = s.value("recognition", json(nullptr));
      const json none(nullptr);
      const std::string later =
          "," + CsvNumber(recognition.is_object() ? recognition.value("recognized_frame", none) : none) + "," +
          CsvNumber(recognition.is_object() ? recognition.value("recognized_fraction", none) : none);
      if (s["hypotheses"].empty()) {
        csv << segment.str() << no_hypothesis << later << "\n";
        continue;
      }
      int k = 0;
      for (const auto& h : s["hypotheses"]) {
        csv << segment.str() << "," << k++ << "," << h["kind"].get<std::string>() << ","
            << DecisionCsvField(h["atom"].is_string() ? h["atom"].get<std::string>() : std::string()) << ","
            << CsvNumber(h["cost_from_start"]) << "," << CsvNumber(h.value("exact_cost_from_start", json(nullptr)))
            << "," << CsvNumber(h["cost_from_end"]) << "," << CsvNumber(h["log_likelihood"]) << ","
            << CsvNumber(h.value("log_prior", json(nullptr))) << "," << DecisionCsvField(h.value("planner_status", ""))
            << "," << h.value("planner_failed_queries", 0) << later << "\n";
      }
    }
  }
  return csv.str();
}

std::string GoalsCsv(const json& decisions) {
  std::ostringstream csv;
  csv << "run,method,demo,task,goal,true_goal\n";
  for (const auto& demo : decisions["demos"]) {
    const json& run = RunOfDemo(decisions, demo);
    csv << run["id"].get<int64_t>() << "," << DecisionCsvField(run["method"].get<std::string>()) << ","
        << DecisionCsvField(demo["demo"].get<std::string>()) << "," << DecisionCsvField(demo["task"].get<std::string>()) << ","
        << DecisionCsvField(Join(demo["goal"], ";")) << ","
        << DecisionCsvField(demo.contains("true_goal") ? Join(demo["true_goal"], ";") : std::string()) << "\n";
  }
  return csv.str();
}

}  // namespace motive
