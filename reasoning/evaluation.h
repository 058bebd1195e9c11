// The paper's evaluation protocol (DESIGN.md, "Evaluation protocol"): random
// splits of the tasks, each method trained or tuned on the training half and
// scored on the test half, scores averaged over the test demos of a split
// and then over the splits.
#pragma once

#include "reasoning/methods.h"
#include "reasoning/metrics.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// Makes a fresh instance of a method by name (one per split and method).
using MethodFactory = std::function<std::unique_ptr<GoalMethod>(const std::string& name)>;

/// The test demos of one prefix fraction for the methods that run on a cut
/// demo (those that do not DecidesOnPrefixes()).
struct PrefixDemos {
  double fraction = 1.0;  ///< in (0, 1]
  /// One per demo given to Evaluate, in its order: that demo cut at
  /// `fraction` (PrefixCase; at 1 the demo itself). May be empty when every
  /// method DecidesOnPrefixes().
  std::vector<const DemoCase*> demos;
};

struct EvaluationOptions {
  int splits = 10;
  uint64_t seed = 0;
  std::vector<std::string> methods;  ///< in output order
  int jobs = 1;                      ///< (split, method) pairs evaluated in parallel
  /// Prefix evaluation (`motive eval --prefix`), in increasing fraction; empty
  /// for none. Each method is trained as without it (on the full training
  /// demos) and scored again per fraction on the test demos cut there.
  std::vector<PrefixDemos> prefixes;
};

/// A method's scores on the test demos cut at one prefix fraction.
struct PrefixScores {
  double fraction = 1.0;
  GoalScores mean;  ///< over the splits of the per-split means, as MethodEvaluation::mean
  GoalScores std;
  std::vector<GoalScores> per_split;
};

struct MethodEvaluation {
  std::string method;
  GoalScores mean;
  GoalScores std;
  std::vector<GoalScores> per_split;
  std::vector<std::string> parameters_per_split;  ///< ParametersJson after training, per split
  /// Per task: the mean over every test demo of the task, over all splits
  /// that tested it.
  std::map<std::string, GoalScores> per_task;
  /// With EvaluationOptions::prefixes: one per fraction, in their order.
  std::vector<PrefixScores> prefixes;
  /// With prefixes, for a method that DecidesOnPrefixes(): the
  /// recognized_fraction of every decision of a test demo that has a
  /// recognition and a recognized frame, with the parameters trained on that
  /// split, over every split (a segment tested by k splits counts k times),
  /// sorted; and how many decisions had a recognition but no recognized frame.
  std::vector<double> recognized_fractions;
  int unrecognized_segments = 0;
  bool decides_on_prefixes = false;  ///< GoalMethod::DecidesOnPrefixes() (set with prefixes only)
};

struct EvaluationResult {
  int splits = 0;
  int train_tasks = 0;
  int test_tasks = 0;
  uint64_t seed = 0;
  int demos = 0;
  std::vector<TaskSplit> task_splits;
  std::vector<MethodEvaluation> methods;
  std::vector<double> prefix_fractions;  ///< EvaluationOptions::prefixes' fractions; empty without
};

/// Evaluates each method on `demos` (every one with a task and a ground-truth
/// goal; those that need it already planned). Throws std::invalid_argument
/// for fewer than two tasks or a demo without a task or goal, and for
/// prefixes whose fractions are not increasing in (0, 1] or that lack their
/// cut demos while a method needs them. Deterministic for a seed, whatever
/// `options.jobs`.
///
/// With prefixes, each (split, method) is trained once, scored on the test
/// demos as without prefixes, then per fraction f: a method that
/// DecidesOnPrefixes() by RunAtFraction(test demo, f); any other by Run on
/// the test demo cut at f (PrefixDemos::demos).
EvaluationResult Evaluate(const std::vector<const DemoCase*>& demos, const EvaluationOptions& options,
                          const MethodFactory& make_method);

/// The median of sorted `values` (the mean of the middle two for an even
/// count); nullopt for none.
std::optional<double> MedianOf(const std::vector<double>& values);

/// What a watcher knows of `tracks` had each segment's motion been seen only
/// up to `fraction` (in [0, 1]) of its frames: for every segment [s, e], with
/// the cut c = s + round(fraction · (e − s)) before e, the moved object's
/// samples after c up to the start of its next segment (or the demo's end)
/// are its last known sample at or before c (missing when it has none), and
/// its rejected observations there are dropped: it is seen to stop at c and
/// stay there. A segment cut at its end (c = e) hides nothing, so at
/// fraction 1 the tracks are `tracks`. Segments of objects without a track
/// are skipped.
DemoTracks PrefixTracks(const DemoTracks& tracks, const std::vector<Segment>& segments, double fraction);

/// `demo` cut at `fraction`: PrepareCase on PrefixTracks with the same info
/// and segments, and with `plan` PlanCosts with `run_seed` (seeded per query
/// as the full demo's, so deterministic), its recognition_stride set to 0
/// (the methods that read a cut demo read no recognition).
std::unique_ptr<DemoCase> PrefixCase(const DemoCase& demo, double fraction, const ReasoningParams& params,
                                     bool plan, uint64_t run_seed, const MotionGeometry& geometry,
                                     const CostOracle& oracle = PlanOptimalPath);

/// The seed of the training of split `split_index` (the RNN's initial weights).
uint64_t SplitSeed(uint64_t seed, int split_index);

}  // namespace motive
