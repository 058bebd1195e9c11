#include "app/pipeline.h"

#include "app/cli.h"
#include "motive/version.h"
#include "reasoning/atoms.h"
#include "reasoning/reason_demo.h"
#include "reasoning/rnn_baseline.h"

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

/// Everything one demo's reasoning reads, loaded on the calling thread.
struct DemoJob {
  DemoRecord demo;
  DemoTracks tracks;
  std::vector<Segment> segments;
  std::vector<StoredDecision> kept;     ///< by segment index; segment_id 0 when missing
  std::vector<int> to_compute;          ///< segment indices
  bool goal_needed = false;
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
  return params_json.dump();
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
  if (name == "rnn") return MakeRnnMethod();
  try {
    return MakeMethod(name, params);
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what());
  }
}

std::vector<std::unique_ptr<DemoCase>> PrepareCases(Database& db, const Domain& domain,
                                                    const std::vector<DemoRecord>& demos, const MethodConfig& config,
                                                    bool plan, int jobs, bool progress) {
  const ReasoningParams reasoning = config.Reasoning();
  const SegmentationParams segmentation = config.Segmentation();
  struct Input {
    DemoInfo info;
    DemoTracks tracks;
    std::vector<Segment> segments;
    bool segment_here = false;
  };
  std::vector<Input> inputs;
  for (const auto& demo : demos) {
    Input input;
    input.info = demo.info;
    input.tracks = db.ReadTracks(demo.id);
    input.segments = db.ReadSegments(demo.id);
    input.segment_here = input.segments.empty();
    inputs.push_back(std::move(input));
  }
  std::vector<std::unique_ptr<DemoCase>> cases(inputs.size());
  ProgressBar bar(plan ? "preparing and planning" : "preparing", static_cast<int64_t>(inputs.size()), progress);
  ParallelFor(inputs.size(), jobs, [&](size_t i) {
    const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
    Input& input = inputs[i];
    try {
      if (input.segment_here) input.segments = SegmentDemo(domain, input.tracks, segmentation);
      auto demo = PrepareCase(domain, std::move(input.info), std::move(input.tracks), std::move(input.segments),
                              reasoning, geometry);
      if (plan) PlanCosts(*demo, reasoning, config.seed, geometry, PlanOptimalPath);
      cases[i] = std::move(demo);
    } catch (const std::exception& e) {
      throw CommandError("demo " + demos[i].info.id + ": " + e.what());
    }
    bar.Advance();
  });
  bar.Finish();
  return cases;
}

namespace {

/// A baseline (or ours-no-motion): trains or takes stored parameters, runs
/// on every selected demo and stores the run with its decisions and goals.
ReasonReport RunGoalMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& config, int jobs,
                           bool progress) {
  const Domain domain = db.ReadDomain();
  ReasonReport report;
  Transaction tx(db);
  const ReasoningParams reasoning = config.Reasoning();
  std::unique_ptr<GoalMethod> method = MakeGoalMethod(config.method, reasoning);

  // The training demos: every demo with a ground-truth goal, or those of --train-tasks.
  std::vector<DemoRecord> training;
  if (method->Trains()) {
    const std::set<std::string> wanted(config.train_tasks.begin(), config.train_tasks.end());
    std::set<std::string> found;
    for (const auto& d : db.ReadAllDemos()) {
      if (!d.info.has_goal) continue;
      if (!wanted.empty() && !wanted.count(d.info.task)) continue;
      training.push_back(d);
      found.insert(d.info.task);
    }
    for (const auto& t : wanted)
      if (!found.count(t))
        throw CommandError("reason: --train-tasks names \"" + t + "\", which no demo with a ground-truth goal has");
  }
  std::vector<DemoRecord> all = demos;
  std::set<int64_t> selected;
  for (const auto& d : demos) selected.insert(d.id);
  for (const auto& d : training)
    if (!selected.count(d.id)) all.push_back(d);
  report.segments_written_by_segmentation = SegmentDemos(db, domain, all, config.Segmentation(), true);
  const auto cases = PrepareCases(db, domain, all, config, MethodNeedsPlanning(config.method), jobs, progress);

  std::string learned_json = "{}";
  if (method->Trains()) {
    std::vector<const DemoCase*> train_cases;
    std::set<int64_t> training_ids;
    for (const auto& d : training) training_ids.insert(d.id);
    std::set<std::string> tasks;
    for (size_t i = 0; i < all.size(); ++i) {
      if (!training_ids.count(all[i].id)) continue;
      train_cases.push_back(cases[i].get());
      tasks.insert(all[i].info.task);
    }
    if (!train_cases.empty()) {
      method->Train(train_cases, config.seed);
      report.training_demos = static_cast<int>(train_cases.size());
      report.note = config.method + ": trained on " + std::to_string(train_cases.size()) + " demos with a ground-truth goal (" +
                    std::to_string(tasks.size()) + " tasks" +
                    (config.train_tasks.empty() ? ", every demo with a goal" : ", --train-tasks") + ")";
    } else if (auto stored = db.ReadLatestRun(config.method)) {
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
  run.status = "running";
  run.note = report.note;
  run.id = db.WriteRun(run);
  report.run_id = run.id;
  report.demos = static_cast<int>(demos.size());

  std::vector<MethodOutput> outputs(demos.size());
  ParallelFor(demos.size(), method->name() == "rnn" ? 1 : jobs, [&](size_t i) { outputs[i] = method->Run(*cases[i]); });
  for (size_t i = 0; i < demos.size(); ++i) {
    const DemoCase& c = *cases[i];
    report.planner_queries += c.planner_queries;
    std::vector<int64_t> ids;
    for (const auto& s : c.segments) ids.push_back(s.id);
    for (const SegmentDecision& d : outputs[i].decisions) {
      const Segment& segment = c.segments[static_cast<size_t>(d.segment_index)];
      db.WriteDecision(run.id, segment.id, segment.revision, d, ids);
    }
    db.WriteGoal(run.id, demos[i].id, outputs[i].goal);
    report.demos_recomputed += 1;
    report.segments_recomputed += static_cast<int>(outputs[i].decisions.size());
  }
  run.status = "complete";
  run.finished_at = UtcNow();
  db.UpdateRun(run);
  tx.Commit();
  return report;
}

}  // namespace

ReasonReport RunMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& config, int jobs,
                       bool progress) {
  if (config.method != "ours") {
    if (!IsMethodName(config.method)) throw CommandError("reason: unknown method \"" + config.method + "\"");
    return RunGoalMethod(db, demos, config, jobs, progress);
  }
  const Domain domain = db.ReadDomain();
  const ReasoningParams reasoning = config.Reasoning();
  ReasonReport report;
  Transaction tx(db);
  report.segments_written_by_segmentation = SegmentDemos(db, domain, demos, config.Segmentation(), true);

  // The run: the complete one with the same configuration, or a new one.
  const std::string params_json = config.ParamsJson();
  RunRecord run;
  for (const auto& r : db.ReadRuns())
    if (r.status == "complete" && r.method == config.method && r.seed == config.seed && r.params_json == params_json)
      run = r;
  if (run.id != 0) {
    report.reused_run = true;
  } else {
    run.method = config.method;
    run.params_json = params_json;
    run.seed = config.seed;
    run.program_version = MOTIVE_VERSION;
    run.status = "running";
    run.id = db.WriteRun(run);
  }
  report.run_id = run.id;

  std::vector<DemoJob> work;
  for (const auto& demo : demos) {
    DemoJob job;
    job.demo = demo;
    job.segments = db.ReadSegments(demo.id);
    const auto stored = db.ReadDecisions(run.id, demo.id);
    job.kept.resize(job.segments.size());
    for (const auto& s : stored) job.kept[static_cast<size_t>(s.decision.segment_index)] = s;
    for (size_t i = 0; i < job.segments.size(); ++i) {
      const StoredDecision& k = job.kept[i];
      const bool valid = k.segment_id == job.segments[i].id && k.segment_revision == job.segments[i].revision && !k.stale;
      if (!valid) job.to_compute.push_back(static_cast<int>(i));
    }
    const auto goal = db.ReadGoal(run.id, demo.id);
    job.goal_needed = !job.to_compute.empty() || !goal || goal->stale;
    report.segments_kept += static_cast<int>(job.segments.size() - job.to_compute.size());
    if (job.goal_needed) {
      job.tracks = db.ReadTracks(demo.id);
      work.push_back(std::move(job));
    }
  }
  report.demos = static_cast<int>(demos.size());

  ProgressBar bar("reasoning", static_cast<int64_t>(work.size()), progress);
  std::atomic<size_t> next{0};
  auto worker = [&] {
    const MotionGeometry geometry = MotionGeometry::Default(reasoning.swept_hull_max_poses);
    for (size_t i = next++; i < work.size(); i = next++) {
      DemoJob& job = work[i];
      try {
        const DemoEvidence evidence = PrepareDemo(domain, job.tracks, job.segments, reasoning, geometry);
        std::vector<SegmentDecision> all(job.segments.size());
        for (size_t s = 0; s < job.segments.size(); ++s) all[s] = job.kept[s].decision;
        for (int index : job.to_compute) {
          SegmentDecision d = DecideSegment(evidence, index, reasoning, run.seed, job.demo.info.id, geometry,
                                            PlanOptimalPath);
          job.planner_queries += CountQueries(d);
          all[static_cast<size_t>(index)] = d;
          job.computed.push_back(std::move(d));
        }
        job.goal = PoolDecisions(evidence, all);
      } catch (const std::exception& e) {
        job.error = "demo " + job.demo.info.id + ": " + e.what();
      }
      bar.Advance();
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(work.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  bar.Finish();

  for (auto& job : work) {
    if (!job.error.empty()) throw CommandError("reason: " + job.error);
    std::vector<int64_t> ids;
    for (const auto& s : job.segments) ids.push_back(s.id);
    for (const auto& d : job.computed) {
      const Segment& segment = job.segments[static_cast<size_t>(d.segment_index)];
      db.WriteDecision(run.id, segment.id, segment.revision, d, ids);
    }
    db.WriteGoal(run.id, job.demo.id, job.goal);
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

}  // namespace motive
