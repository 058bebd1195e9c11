// MergeShards (store/database.h): the runs, decisions and goals of shard
// project files merged into one project, in one transaction.
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <unordered_map>

namespace motive {
namespace {

using nlohmann::json;
using sqlite::Statement;

/// One row of the decisions table, its segment ids (the row's and those in
/// its evidence) those of the project merged into.
struct DecisionRow {
  int64_t segment_id = 0;
  int64_t segment_revision = 0;
  std::string decision;
  std::optional<double> margin, observed_cost;
  std::string evidence;  ///< JSON as json::dump() writes it
  std::vector<uint8_t> paths;
  int64_t stale = 0;
  std::optional<int64_t> uncertain;
  std::string computed_at;

  /// Equal results: everything but when they were computed.
  bool SameResult(const DecisionRow& o) const {
    return std::tie(segment_id, segment_revision, decision, margin, observed_cost, evidence, paths, stale,
                    uncertain) == std::tie(o.segment_id, o.segment_revision, o.decision, o.margin, o.observed_cost,
                                           o.evidence, o.paths, o.stale, o.uncertain);
  }
};

struct GoalRow {
  std::string atoms;
  int64_t stale = 0;
  bool operator==(const GoalRow& o) const { return atoms == o.atoms && stale == o.stale; }
  bool operator!=(const GoalRow& o) const { return !(*this == o); }
};

/// What one run holds of one demo: its decisions (by segment id) and goal.
struct DemoResults {
  std::map<int64_t, DecisionRow> decisions;
  std::optional<GoalRow> goal;

  bool Empty() const { return decisions.empty() && !goal; }
  bool Same(const DemoResults& o) const {
    if (decisions.size() != o.decisions.size() || goal != o.goal) return false;
    for (const auto& [id, row] : decisions) {
      const auto it = o.decisions.find(id);
      if (it == o.decisions.end() || !row.SameResult(it->second)) return false;
    }
    return true;
  }
  /// A fresh goal and a fresh decision for each of `segments` at its revision.
  bool Current(const std::vector<Segment>& segments) const {
    if (!goal || goal->stale != 0 || decisions.size() != segments.size()) return false;
    for (const Segment& s : segments) {
      const auto it = decisions.find(s.id);
      if (it == decisions.end() || it->second.stale != 0 || it->second.segment_revision != s.revision) return false;
    }
    return true;
  }
};

std::optional<double> OptionalDouble(const Statement& s, int column) {
  return s.ColumnIsNull(column) ? std::nullopt : std::optional<double>(s.ColumnDouble(column));
}

/// The results of run `run_id` for demo `demo_id` in `db`, segment ids mapped
/// through `segment_map` (null: kept); ids it lacks are dropped from the
/// evidence, as reading decisions drops references to deleted segments.
DemoResults ReadDemoResults(Database& db, int64_t run_id, int64_t demo_id,
                            const std::unordered_map<int64_t, int64_t>* segment_map) {
  DemoResults results;
  const auto map_id = [&](int64_t id) -> std::optional<int64_t> {
    if (!segment_map) return id;
    const auto it = segment_map->find(id);
    return it == segment_map->end() ? std::nullopt : std::optional<int64_t>(it->second);
  };
  Statement s(db.handle(),
              "SELECT dec.segment_id, dec.segment_revision, dec.decision, dec.margin, dec.observed_cost, dec.evidence, "
              "dec.paths, dec.stale, dec.uncertain, dec.computed_at FROM decisions dec JOIN segments s ON "
              "s.id = dec.segment_id WHERE dec.run_id = ?1 AND s.demo_id = ?2");
  s.Bind(1, run_id).Bind(2, demo_id);
  while (s.Step()) {
    DecisionRow row;
    const std::optional<int64_t> id = map_id(s.ColumnInt(0));
    if (!id) throw MergeError(db.path() + ": a decision of run " + std::to_string(run_id) + " names segment " +
                              std::to_string(s.ColumnInt(0)) + ", which its demo does not have");
    row.segment_id = *id;
    row.segment_revision = s.ColumnInt(1);
    row.decision = s.ColumnText(2);
    row.margin = OptionalDouble(s, 3);
    row.observed_cost = OptionalDouble(s, 4);
    json evidence = json::parse(s.ColumnText(5), nullptr, false);
    if (evidence.is_discarded() || !evidence.is_object())
      throw MergeError(db.path() + ": the evidence of a decision of run " + std::to_string(run_id) +
                       " is not a JSON object");
    for (const char* key : {"blocked", "unblocks"}) {
      const auto it = evidence.find(key);
      if (it == evidence.end() || !it->is_array()) continue;
      json mapped = json::array();
      for (const auto& ref : *it)
        if (ref.is_number_integer())
          if (const auto to = map_id(ref.get<int64_t>())) mapped.push_back(*to);
      *it = std::move(mapped);
    }
    row.evidence = evidence.dump();
    row.paths = s.ColumnBlob(6);
    row.stale = s.ColumnInt(7);
    row.uncertain = s.ColumnIsNull(8) ? std::nullopt : std::optional<int64_t>(s.ColumnInt(8));
    row.computed_at = s.ColumnText(9);
    results.decisions.emplace(row.segment_id, std::move(row));
  }
  Statement g(db.handle(), "SELECT atoms, stale FROM goals WHERE run_id = ?1 AND demo_id = ?2");
  g.Bind(1, run_id).Bind(2, demo_id);
  if (g.Step()) results.goal = GoalRow{g.ColumnText(0), g.ColumnInt(1)};
  return results;
}

/// Replaces what run `run_id` of `db` holds of demo `demo_id` with `results`.
void WriteDemoResults(Database& db, int64_t run_id, int64_t demo_id, const DemoResults& results) {
  db.DeleteDecisions(run_id, demo_id);
  Statement delete_goal(db.handle(), "DELETE FROM goals WHERE run_id = ?1 AND demo_id = ?2");
  delete_goal.Bind(1, run_id).Bind(2, demo_id).Run();
  Statement insert(db.handle(),
                   "INSERT INTO decisions(run_id, segment_id, segment_revision, decision, margin, observed_cost, "
                   "evidence, paths, stale, computed_at, uncertain) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                   "?11)");
  for (const auto& [id, row] : results.decisions) {
    insert.Reset();
    insert.Bind(1, run_id).Bind(2, row.segment_id).Bind(3, row.segment_revision).Bind(4, row.decision);
    if (row.margin) insert.Bind(5, *row.margin); else insert.BindNull(5);
    if (row.observed_cost) insert.Bind(6, *row.observed_cost); else insert.BindNull(6);
    insert.Bind(7, row.evidence).BindBlob(8, row.paths.data(), row.paths.size()).Bind(9, row.stale)
        .Bind(10, row.computed_at);
    if (row.uncertain) insert.Bind(11, *row.uncertain); else insert.BindNull(11);
    insert.Run();
  }
  if (results.goal) {
    Statement goal(db.handle(), "INSERT INTO goals(run_id, demo_id, atoms, stale) VALUES (?1, ?2, ?3, ?4)");
    goal.Bind(1, run_id).Bind(2, demo_id).Bind(3, results.goal->atoms).Bind(4, results.goal->stale).Run();
  }
}

/// The names of the demos that complete runs of `db` have decisions for.
std::set<std::string> DemosWithDecisions(Database& db) {
  Statement s(db.handle(),
              "SELECT DISTINCT d.name FROM decisions dec JOIN segments s ON s.id = dec.segment_id JOIN demos d ON "
              "d.id = s.demo_id JOIN runs r ON r.id = dec.run_id WHERE r.status = 'complete'");
  std::set<std::string> names;
  while (s.Step()) names.insert(s.ColumnText(0));
  return names;
}

std::string RunText(const RunRecord& run) {
  return "run " + std::to_string(run.id) + " (" + run.method + ", seed " + std::to_string(run.seed) + ")";
}

std::string SegmentText(const Segment& s) {
  return "object " + std::to_string(s.obj_id) + ", frames " + std::to_string(s.start_frame) + "–" +
         std::to_string(s.end_frame) + ", revision " + std::to_string(s.revision);
}

bool SameSegment(const Segment& a, const Segment& b) {
  return a.obj_id == b.obj_id && a.start_frame == b.start_frame && a.end_frame == b.end_frame &&
         a.origin == b.origin && a.revision == b.revision;
}

/// Refuses a shard of another dataset than `out`'s.
void CheckSameDataset(Database& out, Database& shard, const std::map<std::string, DemoRecord>& out_demos) {
  const std::string prefix = "merge: " + shard.path() + " holds another dataset than " + out.path() + ": ";
  if (shard.ReadDomainSha256() != out.ReadDomainSha256()) throw MergeError(prefix + "its domain differs (sha256)");
  std::set<std::string> seen;
  for (const DemoRecord& d : shard.ReadAllDemos()) {
    const auto it = out_demos.find(d.info.id);
    if (it == out_demos.end()) throw MergeError(prefix + "demo " + d.info.id + " is not in " + out.path());
    if (it->second.source_sha256 != d.source_sha256)
      throw MergeError(prefix + "demo " + d.info.id + " was imported from other files (source_sha256 differs)");
    seen.insert(d.info.id);
  }
  for (const auto& [name, record] : out_demos)
    if (!seen.count(name)) throw MergeError(prefix + "it lacks demo " + name);
}

std::string RunKey(const RunRecord& run) {
  return run.method + '\n' + std::to_string(run.seed) + '\n' + run.params_json;
}

}  // namespace

MergeReport MergeShards(Database& out, const std::vector<std::string>& shard_paths) {
  namespace fs = std::filesystem;
  MergeReport report;
  std::vector<std::unique_ptr<Database>> shards;
  for (const std::string& path : shard_paths) {
    std::error_code ec;
    if (fs::equivalent(path, out.path(), ec))
      throw MergeError("merge: " + path + " is the project merged into; name the shards' copies");
    shards.push_back(Database::Open(path, Database::Mode::kReadOnly));
  }
  report.shards = static_cast<int>(shards.size());

  Transaction tx(out);
  std::map<std::string, DemoRecord> out_demos;
  for (DemoRecord& d : out.ReadAllDemos()) out_demos.emplace(d.info.id, std::move(d));
  for (auto& shard : shards) CheckSameDataset(out, *shard, out_demos);

  // Segments first, demo by demo in name order (the order in which one process reasoning every demo stores
  // the segments it finds), so that they get the ids that process would give them. A shard's segment id maps
  // to the project's segment at the same index.
  std::vector<std::set<std::string>> with_decisions;
  for (auto& shard : shards) with_decisions.push_back(DemosWithDecisions(*shard));
  std::vector<std::unordered_map<int64_t, int64_t>> segment_maps(shards.size());
  std::vector<std::map<std::string, int64_t>> shard_demo_ids(shards.size());
  for (size_t i = 0; i < shards.size(); ++i)
    for (const DemoRecord& d : shards[i]->ReadAllDemos()) shard_demo_ids[i][d.info.id] = d.id;
  std::map<std::string, std::vector<Segment>> out_segments;
  for (const auto& [name, demo] : out_demos) {
    std::vector<Segment> segments = out.ReadSegments(demo.id);
    for (size_t i = 0; i < shards.size(); ++i) {
      if (!with_decisions[i].count(name)) continue;
      const std::vector<Segment> theirs = shards[i]->ReadSegments(shard_demo_ids[i].at(name));
      if (segments.empty() && !theirs.empty()) {
        for (Segment s : theirs) {
          s.id = 0;
          out.InsertSegment(demo.id, s);
        }
        segments = out.ReadSegments(demo.id);
        report.segments_copied += static_cast<int>(segments.size());
      }
      bool same = segments.size() == theirs.size();
      for (size_t k = 0; same && k < segments.size(); ++k) same = SameSegment(segments[k], theirs[k]);
      if (!same) {
        std::string detail = std::to_string(theirs.size()) + " segments there, " + std::to_string(segments.size()) +
                             " here";
        for (size_t k = 0; k < std::min(segments.size(), theirs.size()); ++k)
          if (!SameSegment(segments[k], theirs[k])) {
            detail = "segment " + std::to_string(k) + ": " + SegmentText(theirs[k]) + " there, " +
                     SegmentText(segments[k]) + " here";
            break;
          }
        throw MergeError("merge: demo " + name + " has other segments in " + shards[i]->path() + " than in " +
                         out.path() + " (" + detail + "); shards must be copies of the project, only reasoned about");
      }
      for (size_t k = 0; k < segments.size(); ++k) segment_maps[i][theirs[k].id] = segments[k].id;
    }
    out_segments[name] = std::move(segments);
  }

  // Runs, then each demo's results.
  std::map<std::string, int64_t> made;  // RunKey -> the run this merge made
  std::set<int64_t> runs;
  for (size_t i = 0; i < shards.size(); ++i) {
    Database& shard = *shards[i];
    for (const RunRecord& theirs : shard.ReadRuns()) {
      if (theirs.status != "complete") continue;
      // The run it becomes.
      std::optional<RunRecord> target;
      if (auto same_id = out.ReadRun(theirs.id))
        if (same_id->status == "complete" && RunKey(*same_id) == RunKey(theirs) &&
            same_id->started_at == theirs.started_at && same_id->program_version == theirs.program_version)
          target = *same_id;
      if (!target)
        if (const auto it = made.find(RunKey(theirs)); it != made.end()) target = out.ReadRun(it->second);
      if (!target)
        for (const RunRecord& r : out.ReadRuns())
          if (r.status == "complete" && RunKey(r) == RunKey(theirs)) target = r;  // the newest
      if (target) {
        report.runs_joined += 1;
        RunRecord updated = *target;
        updated.finished_at = std::max(target->finished_at, theirs.finished_at);
        if (updated.finished_at != target->finished_at) out.UpdateRun(updated);
      } else {
        RunRecord copy = theirs;
        copy.id = 0;
        copy.id = out.WriteRun(copy);
        made[RunKey(copy)] = copy.id;
        target = copy;
        report.runs_created += 1;
      }
      runs.insert(target->id);
      for (const std::string& name : shard.ReadRunDemoNames(theirs.id)) {
        const DemoRecord& demo = out_demos.at(name);
        const DemoResults incoming = ReadDemoResults(shard, theirs.id, shard_demo_ids[i].at(name), &segment_maps[i]);
        const DemoResults held = ReadDemoResults(out, target->id, demo.id, nullptr);
        if (held.Same(incoming)) {
          report.demo_results_same += 1;
          continue;
        }
        const std::vector<Segment>& segments = out_segments.at(name);
        const bool incoming_current = incoming.Current(segments), held_current = held.Current(segments);
        if (!held.Empty() && incoming_current == held_current)
          throw MergeError("merge: demo " + name + ": " + RunText(theirs) + " of " + shard.path() +
                           " has other results for it than " + RunText(*target) + " of " + out.path() +
                           " holds (from it or an earlier shard); nothing was merged");
        if (!held.Empty() && held_current) {
          report.demo_results_kept += 1;
          continue;
        }
        WriteDemoResults(out, target->id, demo.id, incoming);
        report.demo_results_copied += 1;
        report.decisions_copied += static_cast<int>(incoming.decisions.size());
        report.goals_copied += incoming.goal ? 1 : 0;
      }
    }
  }
  report.runs.assign(runs.begin(), runs.end());
  tx.Commit();
  return report;
}

}  // namespace motive
