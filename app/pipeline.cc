#include "app/pipeline.h"

#include "app/cli.h"
#include "app/table.h"
#include "app/rnn_module.h"
#include "motive/version.h"
#include "reasoning/parallel.h"
#include "reasoning/reason_demo.h"
#include "store/demo_snapshot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <optional>

namespace motive {
namespace {

using nlohmann::json;

/// One word of a command line a message suggests, quoted for the shell (and the motive shell) where it needs it.
std::string CommandWord(const std::string& word) {
  bool plain = !word.empty();
  for (char c : word)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_-./=,:+@%", c) != nullptr);
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

bool Overlaps(const Segment& a, const Segment& b) {
  return a.obj_id == b.obj_id && a.start_frame <= b.end_frame && b.start_frame <= a.end_frame;
}

/// How often reason reads, computes and tries to write before it gives up
/// because other commands keep changing what it read.
constexpr int kMaxReasonAttempts = 4;

/// One demo's inputs as one read snapshot showed them, and what a run
/// computes of it.
struct DemoJob {
  DemoSnapshot input;  ///< record, segments, fingerprint; poses when a computation needs them
  /// No stored segments: `input.segments` are the automatic ones computed
  /// here (ids 0 until StoreComputedSegments).
  bool segment_here = false;
  bool selected = true;              ///< false: read only to train on
  std::vector<StoredDecision> kept;  ///< by segment index; segment_id 0 when missing
  std::vector<int> to_compute;       ///< segment indices
  bool goal_needed = false;
  bool read = false;  ///< `input` is as the current snapshot shows it
  bool done = false;  ///< computed from `input`
  // Results.
  std::vector<SegmentDecision> computed;
  std::vector<std::string> goal;
  int planner_queries = 0;
  std::string error;
};

/// Reads a demo by name into `job` in the caller's snapshot: its record,
/// fingerprint (with `run_id`'s decisions when > 0), segments, and which of
/// the run's decisions are missing, stale or for an older revision (all of
/// them for a new run, `run_id` 0); its poses when the goal must be
/// computed (they are also what segments a demo that has none).
void ReadJob(Database& db, DemoJob& job, int64_t run_id, const std::string& command) {
  const std::string name = job.input.demo.info.id;
  DemoSnapshotOptions options;
  options.fingerprint = true;
  options.run_id = run_id;
  auto snapshot = DemoSnapshot::Read(db, name, options);
  if (!snapshot)
    throw CommandError(command + ": demo " + name + " is no longer in " + db.path() +
                       " (another command removed it); nothing was written");
  job.input = std::move(*snapshot);
  job.segment_here = job.input.segments.empty();
  const std::vector<Segment>& segments = job.input.segments;
  job.kept.assign(segments.size(), StoredDecision());
  for (auto& s : job.input.decisions) job.kept[static_cast<size_t>(s.decision.segment_index)] = std::move(s);
  job.input.decisions.clear();
  job.to_compute.clear();
  for (size_t i = 0; i < segments.size(); ++i) {
    const StoredDecision& k = job.kept[i];
    const bool valid = k.segment_id == segments[i].id && k.segment_revision == segments[i].revision && !k.stale;
    if (!valid) job.to_compute.push_back(static_cast<int>(i));
  }
  job.goal_needed = !job.to_compute.empty() || !job.input.goal || job.input.goal->stale;
  if (job.goal_needed || job.segment_here) job.input.tracks = db.ReadTracks(job.input.demo.id);
  job.computed.clear();
  job.goal.clear();
  job.planner_queries = 0;
  job.error.clear();
  job.read = true;
  job.done = false;
}

/// Segments a demo that has none, as if segmented first: its new segments
/// have no decisions yet.
void SegmentHere(const Domain& domain, DemoJob& job, const SegmentationParams& segmentation) {
  job.input.segments = SegmentDemo(domain, *job.input.tracks, segmentation);
  job.kept.assign(job.input.segments.size(), StoredDecision());
  job.to_compute.clear();
  for (size_t s = 0; s < job.input.segments.size(); ++s) job.to_compute.push_back(static_cast<int>(s));
  job.goal_needed = job.goal_needed || !job.to_compute.empty();
}

/// Stores the automatic segments computed for a demo that had none (inside
/// the caller's write transaction) and gives the job's segments the stored
/// ids and revisions. Returns how many were stored.
int StoreComputedSegments(Database& db, DemoJob& job) {
  db.ReplaceAutomaticSegments(job.input.demo.id, job.input.segments);
  const std::vector<Segment> stored = db.ReadSegments(job.input.demo.id);
  // SegmentDemo sorts as the store does, so indices do not move.
  bool same = stored.size() == job.input.segments.size();
  for (size_t i = 0; same && i < stored.size(); ++i)
    same = stored[i].obj_id == job.input.segments[i].obj_id &&
           stored[i].start_frame == job.input.segments[i].start_frame &&
           stored[i].end_frame == job.input.segments[i].end_frame;
  if (!same) throw std::logic_error("demo " + job.input.demo.info.id + ": stored segments are not in computed order");
  job.input.segments = stored;
  job.segment_here = false;
  return static_cast<int>(stored.size());
}

/// Adds the planner queries that failed in the run's decisions of `job`'s demo
/// (computed now, or kept) to `report`.
void CountPlannerFailures(const DemoJob& job, ReasonReport& report) {
  std::vector<const SegmentDecision*> decisions;
  for (const SegmentDecision& d : job.computed) decisions.push_back(&d);
  for (size_t i = 0; i < job.kept.size(); ++i)
    if (job.kept[i].segment_id != 0 &&
        std::find(job.to_compute.begin(), job.to_compute.end(), static_cast<int>(i)) == job.to_compute.end())
      decisions.push_back(&job.kept[i].decision);
  int segments = 0;
  for (const SegmentDecision* d : decisions) {
    int failed = 0;
    for (const Hypothesis& h : d->hypotheses) failed += h.failed_queries;
    report.failed_queries += failed;
    segments += failed > 0 ? 1 : 0;
  }
  report.failed_segments += segments;
  report.failed_demos += segments > 0 ? 1 : 0;
}

/// Prepares the cases of `work` (DemoCase) in parallel: for a demo with no
/// segments the automatic ones (kept in its job, to be stored with the
/// results), and with `plan` every planner cost ours and ours-no-motion need.
/// The poses move into the cases.
std::vector<std::unique_ptr<DemoCase>> BuildCases(const Domain& domain, std::vector<DemoJob*>& work,
                                                  const MethodConfig& config, bool plan, int jobs, bool progress) {
  const ReasoningParams reasoning = config.Reasoning();
  const SegmentationParams segmentation = config.Segmentation();
  std::vector<std::unique_ptr<DemoCase>> cases(work.size());
  ProgressBar bar(plan ? "preparing and planning" : "preparing", static_cast<int64_t>(work.size()), progress);
  ParallelFor(work.size(), jobs, [&](size_t i) {
    const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
    DemoJob& job = *work[i];
    try {
      if (job.segment_here) SegmentHere(domain, job, segmentation);
      auto demo = PrepareCase(domain, job.input.demo.info, std::move(*job.input.tracks), job.input.segments,
                              reasoning, geometry);
      job.input.tracks.reset();
      if (plan) PlanCosts(*demo, reasoning, config.seed, geometry, PlanOptimalPath);
      cases[i] = std::move(demo);
    } catch (const std::exception& e) {
      throw CommandError("demo " + job.input.demo.info.id + ": " + e.what());
    }
    bar.Advance();
  });
  bar.Finish();
  return cases;
}
}  // namespace

MethodConfig MethodConfig::Defaults(const std::string& method) {
  MethodConfig config;
  config.method = method;
  config.params = ReasoningParams().ToParamSet();
  config.params.Merge(SegmentationParams().ToParamSet());
  return config;
}

void MethodConfig::Apply(const std::vector<std::string>& assignments) {
  for (const auto& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set " + assignment + ": expected NAME=VALUE");
    const std::string name = assignment.substr(0, eq);
    try {
      params.SetFromString(name, assignment.substr(eq + 1));
    } catch (const std::exception& e) {
      throw UsageError("--set " + assignment + ": " + e.what());
    }
  }
}

std::string MethodConfig::ParamsJson() const {
  json params_json = json::object();
  for (const auto& spec : params.List()) params_json[spec.name] = spec.value;
  if (!track_filter_json.empty()) params_json["track_filter"] = json::parse(track_filter_json, nullptr, false);
  return params_json.dump();
}

std::string DemosTrackFilterJson(const std::vector<DemoRecord>& demos) {
  std::set<std::string> distinct;
  for (const auto& d : demos) distinct.insert(d.track_filter_json.empty() ? "{}" : d.track_filter_json);
  if (distinct.empty()) return "{}";
  if (distinct.size() == 1) return *distinct.begin();
  json per_demo = json::object();
  for (const auto& d : demos)
    per_demo[d.info.id] = json::parse(d.track_filter_json.empty() ? "{}" : d.track_filter_json, nullptr, false);
  return json{{"per_demo", per_demo}}.dump();
}

ReasoningParams MethodConfig::Reasoning() const { return ReasoningParams::FromParamSet(params); }
SegmentationParams MethodConfig::Segmentation() const { return SegmentationParams::FromParamSet(params); }

int SegmentDemos(Database& db, const Domain& domain, const std::vector<DemoRecord>& demos,
                 const SegmentationParams& params, bool only_unsegmented) {
  int written = 0;
  for (const auto& demo : demos) {
    const auto existing = db.ReadSegments(demo.id);
    if (only_unsegmented && !existing.empty()) continue;
    std::vector<Segment> edited;
    for (const auto& s : existing)
      if (s.origin == SegmentOrigin::kEdited) edited.push_back(s);
    const DemoTracks tracks = db.ReadTracks(demo.id);
    std::vector<Segment> automatic;
    for (const auto& s : SegmentDemo(domain, tracks, params)) {
      const bool clashes = std::any_of(edited.begin(), edited.end(), [&](const Segment& e) { return Overlaps(e, s); });
      if (!clashes) automatic.push_back(s);
    }
    db.ReplaceAutomaticSegments(demo.id, automatic);
    written += static_cast<int>(automatic.size());
  }
  return written;
}

std::vector<DemoRecord> SelectDemos(Database& db, const std::string& demo, bool all, const std::string& command) {
  if (!demo.empty()) {
    auto record = db.ReadDemo(demo);
    if (!record) throw CommandError(command + ": no demo \"" + demo + "\" in " + db.path());
    return {*record};
  }
  if (!all) throw UsageError(command + ": name a demo (--demo ID) or use --all");
  auto demos = db.ReadAllDemos();
  if (demos.empty()) throw CommandError(command + ": " + db.path() + " has no demos (run `motive import` first)");
  return demos;
}

Shard ParseShard(const std::string& text, const std::string& command) {
  const auto error = [&](const std::string& why) {
    return UsageError(command + ": --shard " + text + ": " + why + " (K/N, e.g. 1/4: the first of 4 shards)");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw error("expected K/N");
  const auto number = [&](const std::string& part) {
    const bool digits = std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (part.empty() || part.size() > 9 || !digits)
      throw error("expected K/N with whole numbers K and N");
    return std::stoi(part);
  };
  Shard shard;
  shard.index = number(text.substr(0, slash));
  shard.count = number(text.substr(slash + 1));
  if (shard.count < 1) throw error("N must be 1 or more");
  if (shard.index < 1 || shard.index > shard.count) throw error("K must be from 1 to N");
  return shard;
}

std::vector<DemoRecord> ShardDemos(std::vector<DemoRecord> demos, const Shard& shard) {
  std::sort(demos.begin(), demos.end(), [](const DemoRecord& a, const DemoRecord& b) { return a.info.id < b.info.id; });
  std::vector<DemoRecord> share;
  for (size_t i = 0; i < demos.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(shard.count)) == shard.index - 1)
      share.push_back(std::move(demos[i]));
  return share;
}

std::string DbOptionText(const std::string& db_path, const CommandEnv& env) {
  return db_path == env.default_db ? "" : " --db " + CommandWord(db_path);
}

RunRecord ReadNamedRun(Database& db, const CommandEnv& env, int64_t run_id, const std::string& command) {
  auto run = db.ReadRun(run_id);
  if (!run)
    throw CommandError(command + ": no run " + std::to_string(run_id) + " in " + db.path() + " (`motive ls runs" +
                       DbOptionText(db.path(), env) + "` lists them)");
  return *run;
}

std::optional<RunRecord> FindDemoRun(Database& db, const CommandEnv& env, int64_t run_id, const DemoRecord& demo,
                                     RunCoverage coverage, const std::string& command) {
  if (run_id > 0) return ReadNamedRun(db, env, run_id, command);
  return db.ReadLatestRunCovering(demo.id, coverage);
}

namespace {

std::string CoverageText(RunCoverage coverage) {
  switch (coverage) {
    case RunCoverage::kDecisions: return "has decisions for";
    case RunCoverage::kGoal: return "has a goal for";
    case RunCoverage::kAny: break;
  }
  return "covers";
}

}  // namespace

RunRecord SelectDemoRun(Database& db, const CommandEnv& env, int64_t run_id, const DemoRecord& demo,
                        RunCoverage coverage, const std::string& command) {
  if (auto run = FindDemoRun(db, env, run_id, demo, coverage, command)) return *run;
  throw CommandError(command + ": no complete run " + CoverageText(coverage) + " demo " + demo.info.id + " (" +
                     ReasonHintForUncovered(db, env, demo.info.id, coverage) + ")");
}

std::vector<DemoRun> FindDemoRuns(Database& db, const CommandEnv& env, int64_t run_id,
                                  const std::vector<DemoRecord>& demos, RunCoverage coverage,
                                  const std::string& command) {
  std::vector<DemoRun> out;
  std::optional<RunRecord> named;
  if (run_id > 0) named = ReadNamedRun(db, env, run_id, command);
  for (const auto& demo : demos) {
    if (named) out.push_back({demo, *named});
    else if (auto run = db.ReadLatestRunCovering(demo.id, coverage)) out.push_back({demo, *run});
  }
  return out;
}

const RunRecord& NewestRun(const std::vector<DemoRun>& runs) {
  const DemoRun* newest = &runs.at(0);
  for (const auto& r : runs)
    if (r.run.id > newest->run.id) newest = &r;
  return newest->run;
}

namespace {

/// A parameter's value as `--set` takes it back unchanged: "5" for 5.0, else the shortest text that reads back.
std::string ParamValueText(double value) {
  std::string text = json(value).dump();
  if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
  return text;
}

/// What `motive reason` is given to reproduce `run`'s configuration: its method, seed, parameters and training
/// tasks, each option only where it differs from the defaults; `config` receives the configuration.
std::vector<std::string> RunConfigArgs(const RunRecord& run, MethodConfig* config) {
  std::vector<std::string> args;
  MethodConfig c = MethodConfig::Defaults(run.method);
  c.seed = run.seed;
  if (run.method != "ours") args.insert(args.end(), {"--method", run.method});
  if (run.seed != 1) args.insert(args.end(), {"--seed", std::to_string(run.seed)});
  const json params = json::parse(run.params_json, nullptr, false);
  if (params.is_object()) {
    const MethodConfig defaults = MethodConfig::Defaults(run.method);
    for (const auto& spec : defaults.params.List()) {
      const auto it = params.find(spec.name);
      if (it == params.end() || !it->is_number() || it->get<double>() == spec.value) continue;
      const std::string assignment = spec.name + "=" + ParamValueText(it->get<double>());
      try {
        c.Apply({assignment});
      } catch (const CommandError&) {
        continue;  // out of today's range: reason would refuse it
      }
      args.insert(args.end(), {"--set", assignment});
    }
    const auto tasks = params.find("train_tasks");
    if (tasks != params.end() && tasks->is_array()) {
      std::string list;
      for (const auto& t : *tasks)
        if (t.is_string()) {
          list += (list.empty() ? "" : ",") + t.get<std::string>();
          c.train_tasks.push_back(t.get<std::string>());
        }
      if (!list.empty()) args.insert(args.end(), {"--train-tasks", list});
    }
  }
  if (config) *config = c;
  return args;
}

bool DecidesIncrementally(const std::string& method) {
  if (method == "rnn" || !IsMethodName(method)) return false;  // the rnn is loaded only to run it
  try {
    return MakeMethod(method, ReasoningParams())->DecidesSegmentsIncrementally();
  } catch (const std::exception&) {
    return false;
  }
}

RunRecord FindReusableRun(Database& db, const MethodConfig& config, const std::string& params_json);

}  // namespace

std::string ReasonCommandFor(const RunRecord* run, const std::string& demo, const std::string& db_option) {
  std::string text = demo.empty() ? "motive reason --all" : "motive reason --demo " + CommandWord(demo);
  if (run)
    for (const auto& word : RunConfigArgs(*run, nullptr)) text += " " + CommandWord(word);
  return text + db_option;
}

bool ReasonContinuesRun(Database& db, const RunRecord& run, const DemoRecord& demo) {
  if (run.status != "complete" || !DecidesIncrementally(run.method)) return false;
  MethodConfig config;
  RunConfigArgs(run, &config);
  config.track_filter_json = DemosTrackFilterJson({demo});
  const std::string params_json = config.ParamsJson();
  return params_json == run.params_json && FindReusableRun(db, config, params_json).id == run.id;
}

std::string ReasonHintForUncovered(Database& db, const CommandEnv& env, const std::string& demo,
                                   RunCoverage coverage) {
  const auto newest = db.ReadLatestRunCovering(0, coverage);
  const std::string command = ReasonCommandFor(newest ? &*newest : nullptr, demo, DbOptionText(db.path(), env));
  if (!newest) return "run `" + command + "`";
  return "run `" + command + "`, run " + std::to_string(newest->id) + "'s configuration";
}

std::string ReasonHintForRun(Database& db, const CommandEnv& env, const RunRecord& run, const DemoRecord& demo,
                             bool run_named) {
  const std::string command = ReasonCommandFor(&run, demo.info.id, DbOptionText(db.path(), env));
  if (!run_named || ReasonContinuesRun(db, run, demo)) return "run `" + command + "`";
  return "`" + command + "` computes it in a new run; leave out --run to see that one";
}

std::string RunParamsText(const RunRecord& run) {
  std::string text;
  const std::vector<std::string> args = RunConfigArgs(run, nullptr);
  for (size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] == "--set") text += (text.empty() ? "" : ", ") + args[i + 1];
    else if (args[i] == "--train-tasks") text += (text.empty() ? "" : ", ") + ("trained on " + args[i + 1]);
  }
  return text;
}

std::string RunConfigText(const RunRecord& run) {
  const std::string params = RunParamsText(run);
  return run.method + ", seed " + std::to_string(run.seed) + (params.empty() ? "" : ", " + params);
}

std::string CompactDemoList(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  const auto numeric = [](const std::string& name) {
    return !name.empty() && name.size() <= 18 &&
           std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  std::string text;
  size_t i = 0;
  while (i < names.size()) {
    size_t j = i;
    // Extend while the next name is the next number of the same width.
    while (j + 1 < names.size() && numeric(names[j]) && numeric(names[j + 1]) &&
           names[j].size() == names[j + 1].size() && std::stoll(names[j + 1]) == std::stoll(names[j]) + 1)
      ++j;
    text += (text.empty() ? "" : ", ") + names[i];
    if (j > i) text += (j == i + 1 ? ", " : "–") + names[j];
    i = j + 1;
  }
  return text;
}

std::unique_ptr<GoalMethod> MakeGoalMethod(const std::string& name, const ReasoningParams& params) {
  if (name == "rnn") return LoadRnnMethod();
  try {
    return MakeMethod(name, params);
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what());
  }
}

std::vector<std::unique_ptr<DemoCase>> PrepareCases(Database& db, const Domain& domain,
                                                    const std::vector<DemoRecord>& demos, const MethodConfig& config,
                                                    bool plan, int jobs, bool progress) {
  std::vector<DemoJob> work(demos.size());
  std::vector<DemoJob*> pending;
  {
    ReadSnapshot snapshot(db);
    for (size_t i = 0; i < demos.size(); ++i) {
      work[i].input.demo = demos[i];
      ReadJob(db, work[i], 0, "prepare");
      pending.push_back(&work[i]);
    }
    snapshot.End();
  }
  return BuildCases(domain, pending, config, plan, jobs, progress);
}

namespace {

/// The newest complete run with this method, parameters and seed (id 0 when none).
RunRecord FindReusableRun(Database& db, const MethodConfig& config, const std::string& params_json) {
  RunRecord run;
  run.id = 0;
  for (const auto& r : db.ReadRuns())
    if (r.status == "complete" && r.method == config.method && r.seed == config.seed && r.params_json == params_json)
      run = r;
  return run;
}

std::string InputsChangedError(const std::vector<std::string>& demos) {
  std::string list;
  for (size_t i = 0; i < demos.size() && i < 3; ++i) list += (i ? ", " : "") + demos[i];
  if (demos.size() > 3) list += " and " + std::to_string(demos.size() - 3) + " more";
  return "reason: other commands changed the inputs (demos " + list + ") each of the " +
         std::to_string(kMaxReasonAttempts) + " times reasoning finished; nothing was written (run it again)";
}

/// The demos with a ground-truth goal a method trains on: every one, or
/// those of --train-tasks (which must all be found).
std::vector<std::string> ReadTrainingDemos(Database& db, const MethodConfig& config) {
  const std::set<std::string> wanted(config.train_tasks.begin(), config.train_tasks.end());
  std::vector<std::string> training;
  std::set<std::string> found;
  for (const auto& d : db.ReadAllDemos()) {
    if (!d.info.has_goal) continue;
    if (!wanted.empty() && !wanted.count(d.info.task)) continue;
    training.push_back(d.info.id);
    found.insert(d.info.task);
  }
  for (const auto& t : wanted)
    if (!found.count(t))
      throw CommandError("reason: --train-tasks names \"" + t + "\", which no demo with a ground-truth goal has");
  return training;
}

/// Trains `method` on the training jobs' cases, or gives it the learned
/// parameters of `stored` (its newest run) when there are none; returns
/// the note the run records.
std::string TrainMethod(GoalMethod& method, const MethodConfig& config, const std::vector<DemoJob>& work,
                        const std::vector<std::unique_ptr<DemoCase>>& cases, const std::optional<RunRecord>& stored,
                        int& training_demos) {
  std::vector<const DemoCase*> train_cases;
  std::set<std::string> tasks;
  for (size_t i = 0; i < work.size(); ++i) {
    if (!work[i].input.demo.info.has_goal) continue;
    if (!config.train_tasks.empty() &&
        std::find(config.train_tasks.begin(), config.train_tasks.end(), work[i].input.demo.info.task) ==
            config.train_tasks.end())
      continue;
    train_cases.push_back(cases[i].get());
    tasks.insert(work[i].input.demo.info.task);
  }
  const std::string name = method.name();
  if (!train_cases.empty()) {
    method.Train(train_cases, config.seed);
    training_demos = static_cast<int>(train_cases.size());
    return name + ": trained on " + Counted(static_cast<long long>(train_cases.size()), "demo") + " with a ground-truth goal (" +
           std::to_string(tasks.size()) + " tasks" +
           (config.train_tasks.empty() ? ", every demo with a goal" : ", --train-tasks") + ")";
  }
  if (stored) {
    const nlohmann::json params = nlohmann::json::parse(stored->params_json, nullptr, false);
    if (params.is_discarded() || !params.contains("learned"))
      throw CommandError("reason: no demo has a ground-truth goal, and run " + std::to_string(stored->id) + " of " +
                         name + " stored no parameters to reuse");
    method.LoadParametersJson(params["learned"].dump());
    return name + ": no demo has a ground-truth goal; parameters of run " + std::to_string(stored->id) + " reused";
  }
  if (!method.RunsUntrained())
    throw CommandError("reason: " + name + " learns from demos with a ground-truth goal, and there are none (and no "
                       "earlier " + name + " run to take its parameters from)");
  return name + ": no demo has a ground-truth goal; default parameters";
}

/// Decides the segments each pending job lacks and pools its goal, with a
/// method that decides segment by segment (GoalMethod::DecidesSegmentsIncrementally).
void DecideIncrementally(const GoalMethod& method, const Domain& domain, const std::vector<DemoJob*>& pending,
                         const MethodConfig& config, int jobs, bool progress) {
  const ReasoningParams reasoning = config.Reasoning();
  const SegmentationParams segmentation = config.Segmentation();
  ProgressBar bar("reasoning", static_cast<int64_t>(pending.size()), progress);
  ParallelFor(pending.size(), jobs, [&](size_t p) {
    DemoJob& job = *pending[p];
    const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
    try {
      if (job.segment_here) SegmentHere(domain, job, segmentation);
      if (job.goal_needed) {
        const std::vector<Segment>& segments = job.input.segments;
        const DemoEvidence evidence = PrepareDemo(domain, *job.input.tracks, segments, reasoning, geometry);
        std::vector<SegmentDecision> all(segments.size());
        for (size_t s = 0; s < segments.size(); ++s) all[s] = job.kept[s].decision;
        for (int index : job.to_compute) {
          int queries = 0;
          SegmentDecision d = method.DecideSegmentAt(evidence, index, config.seed, job.input.demo.info.id, &queries);
          job.planner_queries += queries;
          all[static_cast<size_t>(index)] = d;
          job.computed.push_back(std::move(d));
        }
        job.goal = method.PoolGoal(evidence, all);
      }
    } catch (const std::exception& e) {
      job.error = "demo " + job.input.demo.info.id + ": " + e.what();
    }
    job.done = true;
    bar.Advance();
  });
  bar.Finish();
}

}  // namespace

ReasonReport RunMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& given_config,
                       int jobs, bool progress, const BeforeWriteHook& before_write) {
  MethodConfig config = given_config;
  config.track_filter_json = DemosTrackFilterJson(demos);
  if (!IsMethodName(config.method)) throw CommandError("reason: unknown method \"" + config.method + "\"");
  const ReasoningParams reasoning = config.Reasoning();
  const std::string params_json = config.ParamsJson();
  const std::string started_at = UtcNow();
  // What the method is asks the method, not its name.
  const std::unique_ptr<GoalMethod> probe = MakeGoalMethod(config.method, reasoning);
  // A method that decides segment by segment continues its complete run of
  // the same parameters and seed, deciding only what is missing, stale or
  // changed; each demo is then read, computed and checked on its own, so
  // that when another command changes one demo while the others are
  // reasoned about, only that one is read and computed again. Any other
  // method computes a new run from a fresh read of every demo (and of its
  // training demos) on each attempt.
  const bool incremental = probe->DecidesSegmentsIncrementally();
  const bool trains = probe->TrainsBeforeReasoning();

  std::vector<DemoJob> work(demos.size());
  for (size_t i = 0; i < demos.size(); ++i) work[i].input.demo = demos[i];
  Domain domain;
  std::string domain_sha;
  int64_t run_id_read = -1;
  std::vector<std::string> changed;
  for (int attempt = 1; attempt <= kMaxReasonAttempts; ++attempt) {
    std::unique_ptr<GoalMethod> method = attempt == 1 ? nullptr : MakeGoalMethod(config.method, reasoning);
    GoalMethod& m = method ? *method : *probe;
    ReasonReport report;

    // Read: one snapshot of the domain, the run and every demo not read yet or changed.
    RunRecord run;
    std::optional<RunRecord> stored;
    {
      ReadSnapshot snapshot(db);
      const std::string sha = db.ReadDomainSha256();
      if (sha != domain_sha) {
        domain = db.ReadDomain();
        domain_sha = sha;
        for (auto& job : work) job.read = false;
      }
      if (incremental) run = FindReusableRun(db, config, params_json);
      if (run.id != run_id_read) {
        run_id_read = run.id;
        for (auto& job : work) job.read = false;
      }
      if (!incremental) {
        work.resize(demos.size());
        for (auto& job : work) job.read = false;
        if (trains) {
          std::set<std::string> selected;
          for (const auto& d : demos) selected.insert(d.info.id);
          for (const auto& name : ReadTrainingDemos(db, config))
            if (!selected.count(name)) {
              DemoJob job;
              job.input.demo.info.id = name;
              job.selected = false;
              work.push_back(std::move(job));
            }
          stored = db.ReadLatestRun(config.method);
        }
      }
      for (auto& job : work)
        if (!job.read) ReadJob(db, job, run.id, "reason");
      snapshot.End();
    }

    // Compute, with no lock held.
    std::vector<DemoJob*> pending;
    for (auto& job : work)
      if ((job.goal_needed || job.segment_here) && !job.done) pending.push_back(&job);
    std::string learned_json = "{}";
    if (incremental) {
      DecideIncrementally(m, domain, pending, config, jobs, progress);
      for (const auto& job : work)
        if (!job.error.empty()) throw CommandError("reason: " + job.error);
    } else {
      const auto cases = BuildCases(domain, pending, config, m.NeedsPlanning(), jobs, progress);
      if (trains) {
        report.note = TrainMethod(m, config, work, cases, stored, report.training_demos);
        learned_json = m.ParametersJson();
      }
      std::vector<MethodOutput> outputs(pending.size());
      ParallelFor(pending.size(), m.RunsConcurrently() ? jobs : 1, [&](size_t i) {
        if (pending[i]->selected) outputs[i] = m.Run(*cases[i]);
      });
      for (size_t i = 0; i < pending.size(); ++i) {
        DemoJob& job = *pending[i];
        job.computed = std::move(outputs[i].decisions);
        job.goal = std::move(outputs[i].goal);
        job.planner_queries = cases[i]->planner_queries;
        job.done = true;
      }
    }

    // Write, if nothing read has changed since; else read again what changed.
    if (before_write) before_write(attempt);
    try {
      Transaction tx(db);
      changed.clear();
      if (db.ReadDomainSha256() != domain_sha) changed.push_back("the domain");
      if (incremental && FindReusableRun(db, config, params_json).id != run.id) changed.push_back("the run");
      for (auto& job : work)
        if (db.ReadDemoFingerprint(job.input.demo.id, run.id) != job.input.fingerprint) {
          changed.push_back(job.input.demo.info.id);
          job.read = false;
        }
      if (!changed.empty()) continue;  // rolls back: nothing was written

      report.attempts = attempt;
      report.demos = static_cast<int>(demos.size());
      report.reused_run = run.id != 0;
      for (auto& job : work)
        if (job.segment_here) report.segments_written_by_segmentation += StoreComputedSegments(db, job);
      if (run.id == 0) {
        nlohmann::json params = nlohmann::json::parse(params_json);
        if (trains) {
          params["train_tasks"] = config.train_tasks.empty() ? nlohmann::json("all with a ground-truth goal")
                                                             : nlohmann::json(config.train_tasks);
          params["training_demos"] = report.training_demos;
          params["learned"] = nlohmann::json::parse(learned_json);
        }
        run.method = config.method;
        run.params_json = trains ? params.dump() : params_json;
        run.seed = config.seed;
        run.program_version = MOTIVE_VERSION;
        run.started_at = started_at;
        run.status = "running";
        run.note = report.note;
        run.id = db.WriteRun(run);
      }
      report.run_id = run.id;
      for (const auto& job : work) {
        if (!job.selected) continue;
        report.segments_kept += static_cast<int>(job.input.segments.size() - job.to_compute.size());
        CountPlannerFailures(job, report);
        if (!job.goal_needed) continue;
        std::vector<int64_t> ids;
        for (const auto& s : job.input.segments) ids.push_back(s.id);
        for (const auto& d : job.computed) {
          const Segment& segment = job.input.segments.at(static_cast<size_t>(d.segment_index));
          db.WriteDecision(run.id, segment.id, segment.revision, d, ids);
        }
        db.WriteGoal(run.id, job.input.demo.id, job.goal);
        report.demos_recomputed += 1;
        report.segments_recomputed += static_cast<int>(job.computed.size());
        report.planner_queries += job.planner_queries;
      }
      run.status = "complete";
      run.finished_at = UtcNow();
      db.UpdateRun(run);
      tx.Commit();
      return report;
    } catch (const StoreError& e) {
      ThrowWriteFailure(e, "writing the " + config.method + " run's decisions and goals into " + db.path(),
                        "nothing was written");
    }
  }
  throw CommandError(InputsChangedError(changed));
}

}  // namespace motive
