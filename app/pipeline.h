// The glue between the store and the pure reasoning: segmentation of demos
// that have none, and runs of a method that recompute only what is missing
// or out of date. Demos are reasoned in parallel; all writes happen on the
// calling thread. A run reads in a snapshot, computes holding no lock and
// writes in one short transaction (docs/reliability.md, Concurrency).
#pragma once

#include "app/progress.h"
#include "reasoning/inverse_planning.h"
#include "reasoning/methods.h"
#include "reasoning/params.h"
#include "reasoning/segmentation.h"
#include "store/database.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace motive {

/// A method with all its parameters and its seed: what identifies a run.
struct MethodConfig {
  std::string method = "ours";
  ParamSet params;  ///< reasoning and segmentation parameters (segmentation prefixed "seg_")
  uint64_t seed = 1;
  /// Methods that learn or tune train on the demos of these tasks (all demos
  /// with a ground-truth goal when empty).
  std::vector<std::string> train_tasks;
  /// The track filter parameters (`filter_*`, JSON) the run's demos were
  /// imported with: part of what the run was computed from, so stored with
  /// its parameters (`track_filter`). Empty: not recorded. RunMethod fills it.
  std::string track_filter_json;

  /// The defaults of `method`.
  static MethodConfig Defaults(const std::string& method);
  /// Applies "name=value" assignments; throws CommandError naming the bad one.
  void Apply(const std::vector<std::string>& assignments);
  std::string ParamsJson() const;
  ReasoningParams Reasoning() const;
  SegmentationParams Segmentation() const;
};

/// Writes automatic segments for each demo (all of them, or only those
/// without segments); segments a person edited are kept, and automatic ones
/// that would overlap them (same object) are dropped. Returns the number of
/// segments written.
int SegmentDemos(Database& db, const Domain& domain, const std::vector<DemoRecord>& demos,
                 const SegmentationParams& params, bool only_unsegmented);

struct ReasonReport {
  int64_t run_id = 0;
  bool reused_run = false;
  int demos = 0;
  int demos_recomputed = 0;
  int segments_recomputed = 0;
  int segments_kept = 0;
  int planner_queries = 0;
  /// Planner queries that failed (Hypothesis::failed_queries) in the run's
  /// decisions of the demos reasoned about, computed now or kept, and the
  /// segments (their decisions are unreliable) and demos they are in.
  int failed_queries = 0;
  int failed_segments = 0;
  int failed_demos = 0;
  int segments_written_by_segmentation = 0;
  int training_demos = 0;  ///< methods that learn or tune
  std::string note;        ///< what the run trained on, or why it did not
  /// Reads and computations it took: 1, plus one for each time another
  /// command changed what it had read before it could write.
  int attempts = 0;
};

/// Called by RunMethod after each computation, before its write
/// transaction, with the attempt (1 first); no lock is held. Tests change
/// the inputs there, at the moment another process could.
using BeforeWriteHook = std::function<void(int attempt)>;

/// Any method by name (MethodNames()), the rnn included.
std::unique_ptr<GoalMethod> MakeGoalMethod(const std::string& name, const ReasoningParams& params);

/// Reads (in one snapshot) and prepares `demos` for the methods (DemoCase),
/// in parallel: stored segments, or automatic ones computed here (not
/// stored) for a demo that has none; with `plan`, also every planner cost
/// ours and ours-no-motion need, seeded from `seed`. The cases point into
/// `domain`.
std::vector<std::unique_ptr<DemoCase>> PrepareCases(Database& db, const Domain& domain,
                                                    const std::vector<DemoRecord>& demos, const MethodConfig& config,
                                                    bool plan, int jobs, bool progress);

/// The track filter parameters of `demos` as one JSON object: the filter's
/// parameters when every demo was filtered alike, else {"per_demo": {id: ...}}.
std::string DemosTrackFilterJson(const std::vector<DemoRecord>& demos);

/// Runs `config` over `demos` (recording their track filter parameters with
/// the run's): reuses the complete run with the same method,
/// parameters and seed when there is one (recomputing only decisions whose
/// segment changed, that are stale, or missing), else starts a new run.
/// Reads in a ReadSnapshot, computes with no lock held, and writes in one
/// short transaction after checking that nothing it read has changed
/// (Database::ReadDemoFingerprint); what changed is read and computed again,
/// up to 4 times in all, then it throws CommandError having written nothing.
ReasonReport RunMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& config, int jobs,
                       bool progress, const BeforeWriteHook& before_write = nullptr);

/// The demos a command names: `demo` alone, or all of them.
std::vector<DemoRecord> SelectDemos(Database& db, const std::string& demo, bool all, const std::string& command);

/// The run a command names (`run_id` > 0), else the newest complete run.
RunRecord SelectRun(Database& db, int64_t run_id, const std::string& command);

}  // namespace motive
