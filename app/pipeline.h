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
#include <optional>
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

/// One share of a dataset's demos (`reason --all --shard K/N`): the `index`-th of `count`, 1 ≤ index ≤ count.
struct Shard {
  int index = 1;
  int count = 1;
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Parses "K/N" (decimal digits only, 1 ≤ K ≤ N); a UsageError "COMMAND: --shard TEXT: ..." otherwise.
Shard ParseShard(const std::string& text, const std::string& command);

/// The demos of `shard`: those whose position in name order, counted from 0, is ≡ index − 1 (mod count).
std::vector<DemoRecord> ShardDemos(std::vector<DemoRecord> demos, const Shard& shard);

// ------------------------------------------------------------------ runs
// Which run a command that reads decisions or goals shows: for each demo, the
// newest complete run that covers that demo (RunCoverage), unless --run names
// one. Their messages suggest commands that work when followed.

struct CommandEnv;

/// How the commands a message suggests name the project file: "" for the
/// default one (env.default_db: in the shell, the shell's), else " --db PATH".
std::string DbOptionText(const std::string& db_path, const CommandEnv& env);

/// Run `run_id` (> 0); a CommandError "COMMAND: no run R in P (`motive ls
/// runs` lists them)" when there is none.
RunRecord ReadNamedRun(Database& db, const CommandEnv& env, int64_t run_id, const std::string& command);

/// The run a command reads for `demo`: run `run_id` when > 0, else the newest
/// complete run that holds what `coverage` says of the demo; nullopt when no
/// run does.
std::optional<RunRecord> FindDemoRun(Database& db, const CommandEnv& env, int64_t run_id, const DemoRecord& demo,
                                     RunCoverage coverage, const std::string& command);

/// FindDemoRun; where no run covers the demo, a CommandError "COMMAND: no
/// complete run has decisions for demo D (run `motive reason --demo D ...`)".
RunRecord SelectDemoRun(Database& db, const CommandEnv& env, int64_t run_id, const DemoRecord& demo,
                        RunCoverage coverage, const std::string& command);

/// One demo and the run a command reads for it.
struct DemoRun {
  DemoRecord demo;
  RunRecord run;
};

/// FindDemoRun for each of `demos`, in their order; demos no run covers are
/// left out.
std::vector<DemoRun> FindDemoRuns(Database& db, const CommandEnv& env, int64_t run_id,
                                  const std::vector<DemoRecord>& demos, RunCoverage coverage,
                                  const std::string& command);

/// The run among `runs` with the highest id (the newest); `runs` not empty.
const RunRecord& NewestRun(const std::vector<DemoRun>& runs);

/// What covers nothing yet says to do: "run `motive reason --demo D ...`"
/// (`demo` empty: `--all`), with the configuration of the newest complete run
/// holding what `coverage` says of any demo (it continues that run, or makes
/// one like it), or the defaults when there is none.
std::string ReasonHintForUncovered(Database& db, const CommandEnv& env, const std::string& demo, RunCoverage coverage);

/// What to run so that `run` gets a decision or goal of `demo` it lacks, or
/// recomputes a stale one: "run `motive reason --demo D` with the run's
/// configuration". Where that makes a new run instead of continuing `run`
/// (a method that does not decide segment by segment, another track filter)
/// and `run_named` (the command has --run), it says so: "`motive reason ...`
/// computes it in a new run; leave out --run to see that one".
std::string ReasonHintForRun(Database& db, const CommandEnv& env, const RunRecord& run, const DemoRecord& demo,
                             bool run_named);

/// `motive reason --demo DEMO` (`demo` empty: `--all`) with the method,
/// seed, parameters and training tasks of `run` where they differ from the
/// defaults (null: the defaults), and `db_option` (DbOptionText).
std::string ReasonCommandFor(const RunRecord* run, const std::string& demo, const std::string& db_option);

/// Whether `motive reason` with `run`'s configuration over `demo` continues
/// `run` itself: a complete run of a method that decides segment by segment,
/// whose parameters (track filter included) it reproduces, and the newest
/// such run. Else it makes a new run.
bool ReasonContinuesRun(Database& db, const RunRecord& run, const DemoRecord& demo);

/// The parameters of a run that differ from its method's defaults, and the
/// tasks it trained on where --train-tasks named them: "beta=5,
/// planner_iterations=300"; empty when none do.
std::string RunParamsText(const RunRecord& run);

/// A run's method, seed and RunParamsText: "ours, seed 5, beta=5".
std::string RunConfigText(const RunRecord& run);

/// Demo names as a short text: consecutive numeric names of one width as a
/// range ("000001–000004, 000007"); "none" when empty.
std::string CompactDemoList(const std::vector<std::string>& names);

}  // namespace motive
