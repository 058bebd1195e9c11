#include "app/pipeline.h"

#include "app/cli.h"
#include "app/rnn_module.h"
#include "motive/version.h"
#include "reasoning/atoms.h"
#include "reasoning/reason_demo.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <functional>
#include <map>
#include <set>
#include <mutex>
#include <thread>

namespace motive {
namespace {

using nlohmann::json;

bool Overlaps(const Segment& a, const Segment& b) {
  return a.obj_id == b.obj_id && a.start_frame <= b.end_frame && b.start_frame <= a.end_frame;
}

/// How often reason reads, computes and tries to write before it gives up
/// because other commands keep changing what it read.
constexpr int kMaxReasonAttempts = 4;

/// One demo's inputs as one read snapshot showed them.
struct DemoInput {
  DemoRecord demo;
  std::string fingerprint;  ///< Database::ReadDemoFingerprint at the read
  DemoTracks tracks;        ///< read when a computation needs them
  /// The stored segments; for a demo that had none, the automatic ones
  /// computed here (ids 0 until StoreComputedSegments).
  std::vector<Segment> segments;
  bool segment_here = false;
  bool has_tracks = false;
};

/// Reads a demo by name in the caller's snapshot: its record, fingerprint
/// (with `run_id`'s decisions when > 0), segments, and its poses when asked
/// or when it has no segments (they are computed from the poses).
DemoInput ReadDemoInput(Database& db, const std::string& name, int64_t run_id, bool with_tracks,
                        const std::string& command) {
  DemoInput input;
  auto record = db.ReadDemo(name);
  if (!record)
    throw CommandError(command + ": demo " + name + " is no longer in " + db.path() +
                       " (another command removed it); nothing was written");
  input.demo = *record;
  input.fingerprint = db.ReadDemoFingerprint(input.demo.id, run_id);
  input.segments = db.ReadSegments(input.demo.id);
  input.segment_here = input.segments.empty();
  if (with_tracks || input.segment_here) {
    input.tracks = db.ReadTracks(input.demo.id);
    input.has_tracks = true;
  }
  return input;
}

/// Stores the automatic segments computed for a demo that had none (inside
/// the caller's write transaction) and gives `input.segments` the stored ids
/// and revisions. Returns how many were stored.
int StoreComputedSegments(Database& db, DemoInput& input) {
  db.ReplaceAutomaticSegments(input.demo.id, input.segments);
  const std::vector<Segment> stored = db.ReadSegments(input.demo.id);
  // SegmentDemo sorts as the store does, so indices do not move.
  bool same = stored.size() == input.segments.size();
  for (size_t i = 0; same && i < stored.size(); ++i)
    same = stored[i].obj_id == input.segments[i].obj_id && stored[i].start_frame == input.segments[i].start_frame &&
           stored[i].end_frame == input.segments[i].end_frame;
  if (!same) throw std::logic_error("demo " + input.demo.info.id + ": stored segments are not in computed order");
  input.segments = stored;
  input.segment_here = false;
  return static_cast<int>(stored.size());
}

/// Everything one demo's reasoning (ours) needs, and its results.
struct DemoJob {
  DemoInput input;
  std::vector<StoredDecision> kept;  ///< by segment index; segment_id 0 when missing
  std::vector<int> to_compute;       ///< segment indices
  bool goal_needed = false;
  bool done = false;  ///< computed from `input`
  // Results.
  std::vector<SegmentDecision> computed;
  std::vector<std::string> goal;
  int planner_queries = 0;
  std::string error;
};

int CountQueries(const SegmentDecision& d) {
  int n = 0;
  for (const auto& h : d.hypotheses) {
    n += (h.planner_status.find("not planned") == std::string::npos && !h.planner_status.empty()) ? 1 : 0;
  }
  return n;
}

/// Runs body(i) for i in [0, n) on `jobs` threads; the first exception is
/// rethrown on the calling thread.
void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& body) {
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}


/// Prepares the cases of `inputs` (DemoCase) in parallel: for a demo with no
/// segments the automatic ones (kept in its input, to be stored with the
/// results), and with `plan` every planner cost ours and ours-no-motion need.
/// The poses move into the cases.
std::vector<std::unique_ptr<DemoCase>> BuildCases(const Domain& domain, std::vector<DemoInput>& inputs,
                                                  const MethodConfig& config, bool plan, int jobs, bool progress) {
  const ReasoningParams reasoning = config.Reasoning();
  const SegmentationParams segmentation = config.Segmentation();
  std::vector<std::unique_ptr<DemoCase>> cases(inputs.size());
  ProgressBar bar(plan ? "preparing and planning" : "preparing", static_cast<int64_t>(inputs.size()), progress);
  ParallelFor(inputs.size(), jobs, [&](size_t i) {
    const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
    DemoInput& input = inputs[i];
    try {
      if (input.segment_here) input.segments = SegmentDemo(domain, input.tracks, segmentation);
      auto demo = PrepareCase(domain, input.demo.info, std::move(input.tracks), input.segments, reasoning, geometry);
      input.has_tracks = false;
      if (plan) PlanCosts(*demo, reasoning, config.seed, geometry, PlanOptimalPath);
      cases[i] = std::move(demo);
    } catch (const std::exception& e) {
      throw CommandError("demo " + input.demo.info.id + ": " + e.what());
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
      throw CommandError("--set " + assignment + ": expected NAME=VALUE");
    const std::string name = assignment.substr(0, eq);
    try {
      params.SetFromString(name, assignment.substr(eq + 1));
    } catch (const std::exception& e) {
      throw CommandError("--set " + assignment + ": " + e.what());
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
  if (!all) throw CommandError(command + ": name a demo (--demo ID) or use --all");
  auto demos = db.ReadAllDemos();
  if (demos.empty()) throw CommandError(command + ": " + db.path() + " has no demos (run `motive import` first)");
  return demos;
}

RunRecord SelectRun(Database& db, int64_t run_id, const std::string& command) {
  if (run_id > 0) {
    auto run = db.ReadRun(run_id);
    if (!run) throw CommandError(command + ": no run " + std::to_string(run_id) + " in " + db.path());
    return *run;
  }
  auto run = db.ReadLatestRun();
  if (!run) throw CommandError(command + ": " + db.path() + " has no complete run yet (run `motive reason` first)");
  return *run;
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
  std::vector<DemoInput> inputs;
  {
    ReadSnapshot snapshot(db);
    for (const auto& demo : demos) inputs.push_back(ReadDemoInput(db, demo.info.id, 0, true, "prepare"));
    snapshot.End();
  }
  return BuildCases(domain, inputs, config, plan, jobs, progress);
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

/// A baseline (or ours-no-motion): trains or takes stored parameters, runs
/// on every selected demo and stores the run with its decisions and goals.
/// Reads in a snapshot, computes with no lock held, and writes in one short
/// transaction if nothing it read has changed; else reads and computes again.
ReasonReport RunGoalMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& config, int jobs,
                           bool progress, const BeforeWriteHook& before_write) {
  const ReasoningParams reasoning = config.Reasoning();
  const std::string started_at = UtcNow();
  std::vector<std::string> changed;
  for (int attempt = 1; attempt <= kMaxReasonAttempts; ++attempt) {
    ReasonReport report;
    std::unique_ptr<GoalMethod> method = MakeGoalMethod(config.method, reasoning);

    // Read: one snapshot of everything the method looks at.
    ReadSnapshot snapshot(db);
    const std::string domain_sha = db.ReadDomainSha256();
    const Domain domain = db.ReadDomain();
    // The training demos: every demo with a ground-truth goal, or those of --train-tasks.
    std::vector<std::string> training;
    if (method->Trains()) {
      const std::set<std::string> wanted(config.train_tasks.begin(), config.train_tasks.end());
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
    }
    std::vector<DemoInput> inputs;
    std::set<std::string> selected;
    for (const auto& d : demos) {
      inputs.push_back(ReadDemoInput(db, d.info.id, 0, true, "reason"));
      selected.insert(d.info.id);
    }
    for (const auto& name : training)
      if (!selected.count(name)) inputs.push_back(ReadDemoInput(db, name, 0, true, "reason"));
    const std::optional<RunRecord> stored = method->Trains() ? db.ReadLatestRun(config.method) : std::nullopt;
    snapshot.End();

    // Compute, with no lock held.
    const auto cases = BuildCases(domain, inputs, config, MethodNeedsPlanning(config.method), jobs, progress);
    std::string learned_json = "{}";
    if (method->Trains()) {
      std::vector<const DemoCase*> train_cases;
      const std::set<std::string> training_names(training.begin(), training.end());
      std::set<std::string> tasks;
      for (size_t i = 0; i < inputs.size(); ++i) {
        if (!training_names.count(inputs[i].demo.info.id)) continue;
        train_cases.push_back(cases[i].get());
        tasks.insert(inputs[i].demo.info.task);
      }
      if (!train_cases.empty()) {
        method->Train(train_cases, config.seed);
        report.training_demos = static_cast<int>(train_cases.size());
        report.note = config.method + ": trained on " + std::to_string(train_cases.size()) +
                      " demos with a ground-truth goal (" + std::to_string(tasks.size()) + " tasks" +
                      (config.train_tasks.empty() ? ", every demo with a goal" : ", --train-tasks") + ")";
      } else if (stored) {
        const nlohmann::json params = nlohmann::json::parse(stored->params_json, nullptr, false);
        if (params.is_discarded() || !params.contains("learned"))
          throw CommandError("reason: no demo has a ground-truth goal, and run " + std::to_string(stored->id) +
                             " of " + config.method + " stored no parameters to reuse");
        method->LoadParametersJson(params["learned"].dump());
        report.note = config.method + ": no demo has a ground-truth goal; parameters of run " +
                      std::to_string(stored->id) + " reused";
      } else if (config.method == "rnn" || config.method == "dgm") {
        throw CommandError("reason: " + config.method +
                           " learns from demos with a ground-truth goal, and there are none (and no earlier " +
                           config.method + " run to take its parameters from)");
      } else {
        report.note = config.method + ": no demo has a ground-truth goal; default parameters";
      }
      learned_json = method->ParametersJson();
    }
    std::vector<MethodOutput> outputs(demos.size());
    ParallelFor(demos.size(), method->name() == "rnn" ? 1 : jobs, [&](size_t i) { outputs[i] = method->Run(*cases[i]); });

    // Write, if nothing read has changed since; else read and compute again.
    if (before_write) before_write(attempt);
    Transaction tx(db);
    changed.clear();
    if (db.ReadDomainSha256() != domain_sha) changed.push_back("the domain");
    for (const auto& input : inputs)
      if (db.ReadDemoFingerprint(input.demo.id, 0) != input.fingerprint) changed.push_back(input.demo.info.id);
    if (!changed.empty()) continue;  // rolls back: nothing was written

    for (auto& input : inputs)
      if (input.segment_here) report.segments_written_by_segmentation += StoreComputedSegments(db, input);
    nlohmann::json params = nlohmann::json::parse(config.ParamsJson());
    if (method->Trains()) {
      params["train_tasks"] = config.train_tasks.empty() ? nlohmann::json("all with a ground-truth goal")
                                                         : nlohmann::json(config.train_tasks);
      params["training_demos"] = report.training_demos;
      params["learned"] = nlohmann::json::parse(learned_json);
    }
    RunRecord run;
    run.method = config.method;
    run.params_json = params.dump();
    run.seed = config.seed;
    run.program_version = MOTIVE_VERSION;
    run.started_at = started_at;
    run.finished_at = UtcNow();
    run.status = "complete";
    run.note = report.note;
    run.id = db.WriteRun(run);
    report.run_id = run.id;
    report.demos = static_cast<int>(demos.size());
    for (size_t i = 0; i < demos.size(); ++i) {
      const DemoCase& c = *cases[i];
      const std::vector<Segment>& segments = inputs[i].segments;  // with the ids just stored
      report.planner_queries += c.planner_queries;
      std::vector<int64_t> ids;
      for (const auto& s : segments) ids.push_back(s.id);
      for (const SegmentDecision& d : outputs[i].decisions) {
        const Segment& segment = segments.at(static_cast<size_t>(d.segment_index));
        db.WriteDecision(run.id, segment.id, segment.revision, d, ids);
      }
      db.WriteGoal(run.id, inputs[i].demo.id, outputs[i].goal);
      report.demos_recomputed += 1;
      report.segments_recomputed += static_cast<int>(outputs[i].decisions.size());
    }
    tx.Commit();
    report.attempts = attempt;
    return report;
  }
  throw CommandError(InputsChangedError(changed));
}

/// Reads one demo's job for `run` (id 0: a new run) in the caller's snapshot:
/// which decisions are missing, stale or for an older revision.
void ReadJob(Database& db, DemoJob& job, const RunRecord& run) {
  const bool reuse = run.id != 0;
  job.input = ReadDemoInput(db, job.input.demo.info.id, run.id, false, "reason");
  const std::vector<Segment>& segments = job.input.segments;
  job.kept.assign(segments.size(), StoredDecision());
  if (reuse)
    for (auto& s : db.ReadDecisions(run.id, job.input.demo.id))
      job.kept[static_cast<size_t>(s.decision.segment_index)] = std::move(s);
  job.to_compute.clear();
  for (size_t i = 0; i < segments.size(); ++i) {
    const StoredDecision& k = job.kept[i];
    const bool valid = k.segment_id == segments[i].id && k.segment_revision == segments[i].revision && !k.stale;
    if (!valid) job.to_compute.push_back(static_cast<int>(i));
  }
  const auto goal = reuse ? db.ReadGoal(run.id, job.input.demo.id) : std::nullopt;
  job.goal_needed = !job.to_compute.empty() || !goal || goal->stale;
  if (job.goal_needed && !job.input.has_tracks) {
    job.input.tracks = db.ReadTracks(job.input.demo.id);
    job.input.has_tracks = true;
  }
  job.computed.clear();
  job.goal.clear();
  job.planner_queries = 0;
  job.error.clear();
  job.done = false;
}

}  // namespace

ReasonReport RunMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& given_config,
                       int jobs, bool progress, const BeforeWriteHook& before_write) {
  MethodConfig config = given_config;
  config.track_filter_json = DemosTrackFilterJson(demos);
  if (config.method != "ours") {
    if (!IsMethodName(config.method)) throw CommandError("reason: unknown method \"" + config.method + "\"");
    return RunGoalMethod(db, demos, config, jobs, progress, before_write);
  }
  const ReasoningParams reasoning = config.Reasoning();
  const SegmentationParams segmentation = config.Segmentation();
  const std::string params_json = config.ParamsJson();
  const std::string started_at = UtcNow();

  // Each demo is read, computed and checked on its own: when another command
  // changes one demo while the others are reasoned about, only that one is
  // read and computed again.
  std::vector<DemoJob> work(demos.size());
  for (size_t i = 0; i < demos.size(); ++i) work[i].input.demo = demos[i];
  std::vector<bool> read(demos.size(), false);
  Domain domain;
  std::string domain_sha;
  int64_t run_id_read = -1;
  std::vector<std::string> changed;
  for (int attempt = 1; attempt <= kMaxReasonAttempts; ++attempt) {
    // Read: one snapshot of the run and of the demos not read yet or changed.
    RunRecord run;
    {
      ReadSnapshot snapshot(db);
      const std::string sha = db.ReadDomainSha256();
      if (sha != domain_sha) {
        domain = db.ReadDomain();
        domain_sha = sha;
        std::fill(read.begin(), read.end(), false);
      }
      run = FindReusableRun(db, config, params_json);
      if (run.id != run_id_read) {
        run_id_read = run.id;
        std::fill(read.begin(), read.end(), false);
      }
      for (size_t i = 0; i < work.size(); ++i)
        if (!read[i]) {
          ReadJob(db, work[i], run);
          read[i] = true;
        }
      snapshot.End();
    }

    // Compute, with no lock held: every demo to segment or whose goal must be recomputed.
    std::vector<DemoJob*> pending;
    for (auto& job : work)
      if ((job.goal_needed || job.input.segment_here) && !job.done) pending.push_back(&job);
    ProgressBar bar("reasoning", static_cast<int64_t>(pending.size()), progress);
    ParallelFor(pending.size(), jobs, [&](size_t p) {
      DemoJob& job = *pending[p];
      const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
      try {
        if (job.input.segment_here) {
          // As if segmented first: new segments have no decisions yet.
          job.input.segments = SegmentDemo(domain, job.input.tracks, segmentation);
          job.kept.assign(job.input.segments.size(), StoredDecision());
          job.to_compute.clear();
          for (size_t s = 0; s < job.input.segments.size(); ++s) job.to_compute.push_back(static_cast<int>(s));
          job.goal_needed = job.goal_needed || !job.to_compute.empty();
        }
        if (!job.goal_needed) {
          job.done = true;
          bar.Advance();
          return;
        }
        const std::vector<Segment>& segments = job.input.segments;
        const DemoEvidence evidence = PrepareDemo(domain, job.input.tracks, segments, reasoning, geometry);
        std::vector<SegmentDecision> all(segments.size());
        for (size_t s = 0; s < segments.size(); ++s) all[s] = job.kept[s].decision;
        for (int index : job.to_compute) {
          SegmentDecision d = DecideSegment(evidence, index, reasoning, config.seed, job.input.demo.info.id, geometry,
                                            PlanOptimalPath);
          job.planner_queries += CountQueries(d);
          all[static_cast<size_t>(index)] = d;
          job.computed.push_back(std::move(d));
        }
        job.goal = PoolDecisions(evidence, all);
      } catch (const std::exception& e) {
        job.error = "demo " + job.input.demo.info.id + ": " + e.what();
      }
      job.done = true;
      bar.Advance();
    });
    bar.Finish();
    for (const auto& job : work)
      if (!job.error.empty()) throw CommandError("reason: " + job.error);

    // Write, if nothing read has changed since; else read again what changed.
    if (before_write) before_write(attempt);
    Transaction tx(db);
    changed.clear();
    if (db.ReadDomainSha256() != domain_sha) changed.push_back("the domain");
    if (FindReusableRun(db, config, params_json).id != run.id) changed.push_back("the run");
    for (size_t i = 0; i < work.size(); ++i)
      if (db.ReadDemoFingerprint(work[i].input.demo.id, run.id) != work[i].input.fingerprint) {
        changed.push_back(work[i].input.demo.info.id);
        read[i] = false;
      }
    if (!changed.empty()) continue;  // rolls back: nothing was written

    ReasonReport report;
    report.attempts = attempt;
    report.demos = static_cast<int>(demos.size());
    report.reused_run = run.id != 0;
    for (auto& job : work)
      if (job.input.segment_here) report.segments_written_by_segmentation += StoreComputedSegments(db, job.input);
    if (run.id == 0) {
      run.method = config.method;
      run.params_json = params_json;
      run.seed = config.seed;
      run.program_version = MOTIVE_VERSION;
      run.started_at = started_at;
      run.status = "running";
      run.id = db.WriteRun(run);
    }
    report.run_id = run.id;
    for (const auto& job : work) {
      report.segments_kept += static_cast<int>(job.input.segments.size() - job.to_compute.size());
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
  }
  throw CommandError(InputsChangedError(changed));
}

}  // namespace motive
