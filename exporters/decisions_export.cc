#include "exporters/decisions_export.h"

#include "store/decision_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

std::string ObjectName(const Domain& domain, int obj_id) {
  const ObjectModel* object = domain.FindObjectById(obj_id);
  return object ? object->name : std::to_string(obj_id);
}

std::string CsvField(const std::string& text) {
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
          {"uncertainty", decision.uncertainty}};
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
  std::ostringstream csv;
  csv << "run,method,demo,task,goal,index,start_frame,end_frame,object,task_predicates,blocked,unblocks,"
         "observed_cost,task_atom,task_cost_from_start,task_cost_from_end,task_log_likelihood,"
         "motion_cost_from_start,motion_cost_from_end,motion_log_likelihood,decision,intended,margin,uncertain\n";
  for (const auto& demo : decisions["demos"]) {
    const json& run = RunOfDemo(decisions, demo);
    const std::string prefix = std::to_string(run["id"].get<int64_t>()) + "," +
                               CsvField(run["method"].get<std::string>()) + "," +
                               CsvField(demo["demo"].get<std::string>()) + "," +
                               CsvField(demo["task"].get<std::string>()) + "," + CsvField(Join(demo["goal"], ";"));
    if (demo["segments"].empty()) {
      csv << prefix << std::string(19, ',') << "\n";
      continue;
    }
    for (const auto& s : demo["segments"]) {
      json task = nullptr, motion = nullptr;
      for (const auto& h : s["hypotheses"]) {
        if (h["kind"] == "task" && task.is_null()) task = h;
        if (h["kind"] == "motion" && motion.is_null()) motion = h;
      }
      auto field = [](const json& h, const char* key) { return h.is_null() ? std::string() : CsvNumber(h[key]); };
      csv << prefix << "," << s["index"].get<int>() << "," << s["start_frame"].get<int>() << ","
          << s["end_frame"].get<int>() << "," << CsvField(s["object"].get<std::string>()) << ","
          << CsvField(Join(s["task_predicates"], ";")) << "," << CsvField(Join(s["blocked"], ";")) << ","
          << CsvField(Join(s["unblocks"], ";")) << "," << CsvNumber(s["observed_cost"]) << ","
          << CsvField(task.is_null() || !task["atom"].is_string() ? std::string() : task["atom"].get<std::string>())
          << "," << field(task, "cost_from_start") << "," << field(task, "cost_from_end") << ","
          << field(task, "log_likelihood") << "," << field(motion, "cost_from_start") << ","
          << field(motion, "cost_from_end") << "," << field(motion, "log_likelihood") << ","
          << s["decision"].get<std::string>() << "," << CsvField(Join(s["intended"], ";")) << ","
          << CsvNumber(s["margin"]) << "," << (s.value("uncertain", false) ? "true" : "false") << "\n";
    }
  }
  return csv.str();
}

std::string GoalsCsv(const json& decisions) {
  std::ostringstream csv;
  csv << "run,method,demo,task,goal,true_goal\n";
  for (const auto& demo : decisions["demos"]) {
    const json& run = RunOfDemo(decisions, demo);
    csv << run["id"].get<int64_t>() << "," << CsvField(run["method"].get<std::string>()) << ","
        << CsvField(demo["demo"].get<std::string>()) << "," << CsvField(demo["task"].get<std::string>()) << ","
        << CsvField(Join(demo["goal"], ";")) << ","
        << CsvField(demo.contains("true_goal") ? Join(demo["true_goal"], ";") : std::string()) << "\n";
  }
  return csv.str();
}

}  // namespace motive
