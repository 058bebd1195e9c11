// The methods that recognise a demonstration's goal, behind one interface
// (DESIGN.md, "Baselines"): final-state, task-predicates, dgm,
// ours-no-motion and ours here; rnn in reasoning/rnn_baseline.h. Each takes
// the same prepared demo and returns a goal, plus per-segment decisions where
// it works on segments. Methods that learn or tune have a Train step on
// demos with a ground-truth goal; what they learned or chose is JSON for the
// run record.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/metrics.h"
#include "reasoning/motion_predicate.h"
#include "reasoning/types.h"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// Every method, in the order of the paper's table.
const std::vector<std::string>& MethodNames();
bool IsMethodName(std::string_view name);

/// One demo with everything every method reads, computed once and reused
/// across methods, parameter grids and splits. Neither copied nor moved:
/// `evidence` points into it.
struct DemoCase {
  const Domain* domain = nullptr;
  DemoInfo info;
  DemoTracks tracks;
  std::vector<Segment> segments;
  DemoEvidence evidence;
  std::vector<BlockingRelation> blocking;  ///< per segment
  std::vector<std::string> start_region;   ///< per segment: region holding the object's centre at s ("" for none)
  std::vector<std::string> end_region;     ///< per segment: likewise at q
  std::vector<std::string> final_state;    ///< the atoms of the last frame

  // Filled by PlanCosts.
  bool planned = false;
  /// DecideSegment of every segment (ours) at the planning parameters.
  std::vector<SegmentDecision> ours_decisions;
  /// Per segment, one planned task hypothesis per region task predicate
  /// (for ours-no-motion, which plans even where ours needs not).
  std::vector<std::vector<Hypothesis>> task_hypotheses;
  int planner_queries = 0;

  DemoCase() = default;
  DemoCase(const DemoCase&) = delete;
  DemoCase& operator=(const DemoCase&) = delete;
};

/// Evaluates predicates, task predicates, swept hulls, blocking and regions.
std::unique_ptr<DemoCase> PrepareCase(const Domain& domain, DemoInfo info, DemoTracks tracks,
                                      std::vector<Segment> segments, const ReasoningParams& params,
                                      const MotionGeometry& geometry);

/// Plans every C* query ours and ours-no-motion need (seeded per query by
/// QuerySeed(run_seed, ...), as DecideSegment). β and the prior do not enter
/// C*, so the decisions for any β and prior follow from these costs.
void PlanCosts(DemoCase& demo, const ReasoningParams& params, uint64_t run_seed,
               const MotionGeometry& geometry, const CostOracle& plan = PlanOptimalPath);

/// Eq. 2 again on the costs of a decision made by DecideSegment, with other
/// β and prior: the same decision DecideSegment would make with `params`.
SegmentDecision RedecideSegment(const SegmentDecision& planned, const ReasoningParams& params);

/// A method's goal for one demo, with per-segment decisions where it has them.
struct MethodOutput {
  std::vector<std::string> goal;           ///< sorted
  std::vector<SegmentDecision> decisions;  ///< one per segment, or empty
};

/// One method, behind the one interface every caller uses: `motive reason`
/// (app/pipeline.cc, RunMethod), `motive eval` and the benchmarks. A caller
/// asks what the method needs (planning, training) instead of comparing its
/// name, in the spirit of OMPL's Planner. Instances are not shared between
/// threads, except that Run and DecideSegmentAt are const and may be called
/// on several demos at once when RunsConcurrently().
class GoalMethod {
 public:
  virtual ~GoalMethod() = default;
  virtual std::string name() const = 0;
  /// Whether Run reads the planner costs of PlanCosts on its demos.
  virtual bool NeedsPlanning() const { return false; }
  /// Whether Train learns or chooses anything.
  virtual bool Trains() const { return false; }
  /// Whether `motive reason` trains it before running (on demos with a
  /// ground-truth goal): methods whose parameters are learned. Ours takes β
  /// and the prior as given (--set) and is tuned only by `motive eval`.
  virtual bool TrainsBeforeReasoning() const { return Trains(); }
  /// Whether it can run with its default parameters when there is nothing
  /// to train on and no stored run to take learned parameters from.
  virtual bool RunsUntrained() const { return true; }
  /// Whether Run may be called on several demos at once (from different threads).
  virtual bool RunsConcurrently() const { return true; }
  /// Learns or chooses parameters from demos with a ground-truth goal.
  virtual void Train(const std::vector<const DemoCase*>& training, uint64_t seed) {}
  /// The declared grid, the chosen values and what was learned, as JSON text.
  virtual std::string ParametersJson() const { return "{}"; }
  /// Restores what ParametersJson saved (e.g. from a stored run); throws
  /// std::invalid_argument on text this method did not write.
  virtual void LoadParametersJson(const std::string& json_text) {}
  /// The goal of a prepared demo (PrepareCase; PlanCosts first when NeedsPlanning()).
  virtual MethodOutput Run(const DemoCase& demo) const = 0;

  /// Whether the method decides each segment on its own from the demo's
  /// evidence (PrepareDemo) and pools the decisions into the goal: then a
  /// stored run of it is completed by deciding only the segments that are
  /// missing, stale or changed (DecideSegmentAt), and pooling again (PoolGoal).
  virtual bool DecidesSegmentsIncrementally() const { return false; }
  /// Decides segment `index` of `evidence`, seeded by `run_seed` and the
  /// demo's id. Only for DecidesSegmentsIncrementally(); throws
  /// std::logic_error otherwise. Returns the number of planner queries made
  /// in `planner_queries`.
  virtual SegmentDecision DecideSegmentAt(const DemoEvidence& evidence, int index, uint64_t run_seed,
                                          const std::string& demo_id, int* planner_queries) const;
  /// The goal pooled from every segment's decision (DecidesSegmentsIncrementally()).
  virtual std::vector<std::string> PoolGoal(const DemoEvidence& evidence,
                                            const std::vector<SegmentDecision>& decisions) const;

  /// Whether the method says what it would have decided had the video
  /// stopped part-way through each segment from the full demo's own
  /// decisions (ours: Eq. 2 on the prefix, SegmentDecision::recognition),
  /// by RunAtFraction; any other method is run on a demo cut at the prefix
  /// (`motive eval --prefix`, PrefixCase in reasoning/evaluation.h).
  virtual bool DecidesOnPrefixes() const { return false; }
  /// The goal had the video of `demo` stopped after `fraction` (0 to 1) of
  /// each segment's frames, with the decisions it made at that prefix. Only
  /// for DecidesOnPrefixes(); throws std::logic_error otherwise.
  virtual MethodOutput RunAtFraction(const DemoCase& demo, double fraction) const;
};

/// Any method but rnn (see MakeRnnMethod); `params` gives ours' defaults
/// (β, prior) and the planning parameters. Throws std::invalid_argument for
/// an unknown name.
std::unique_ptr<GoalMethod> MakeMethod(const std::string& name, const ReasoningParams& params);

/// The mean scores of `method` over `demos` (each against its true goal).
GoalScores ScoreMethod(const GoalMethod& method, const std::vector<const DemoCase*>& demos);

// The declared parameter grids (chosen on the training split by success,
// then F1_blk, then F1; the defaults come first and win ties).
const std::vector<double>& OursBetaGrid();
const std::vector<double>& OursTaskLogOddsGrid();
/// Thresholds on log P(ξ|ḡ) of Eq. 2 for the task hypothesis alone.
const std::vector<double>& NoMotionThresholdGrid();

/// The DGM's discretised state of an atom achieved by a segment: its
/// predicate, the object's region at the segment's start and end, and
/// whether the object blocked a later segment at its start.
std::string DgmStateKey(const DemoCase& demo, int segment_index, const std::string& atom);

}  // namespace motive
