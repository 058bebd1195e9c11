// Online intent recognition (paper Eq. 2 on prefixes): how a segment's
// decision unfolds over its motion. For every prefix ξ_{s→t} of the
// segment's observed path,
//   log P(ξ_{s→t} | g) = β · (C*(s→g) − C(ξ_{s→t}) − C*(ξ(t)→g)),
// with the prior, normalized over the hypotheses the decision compared. The
// full prefix (t = end frame) is the decision's own Eq. 2: its costs are the
// decision's, not planned again, so the curve ends where the decision did.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/params.h"
#include "reasoning/types.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// Parameters of recognition, listed and settable by name (a ParamSet to
/// merge beside ReasoningParams'; they do not change any decision).
struct RecognitionParams {
  /// Evaluate every `stride` frames from the start (the end frame always).
  int stride = 1;

  ParamSet ToParamSet() const;
  static RecognitionParams FromParamSet(const ParamSet& params);
  void Set(std::string_view name, double value);
};

/// One hypothesis's curve, per frame of Recognition::frames.
struct RecognitionCurve {
  int hypothesis = 0;  ///< index into SegmentDecision::hypotheses
  HypothesisKind kind = HypothesisKind::kTask;
  std::string atom;                    ///< empty for the motion predicate
  std::vector<double> cost_to_go;      ///< C*(ξ(t)→g), metres
  std::vector<double> log_likelihood;  ///< log P(ξ_{s→t} | g)
  std::vector<double> posterior;       ///< P(g | ξ_{s→t}), normalized over the curves with the prior
};

/// How a segment's decision unfolds over its motion (FORMATS.md `recognition`).
struct Recognition {
  int start_frame = 0;
  int end_frame = 0;
  std::vector<int> frames;            ///< start, start + stride, ..., end (the end always)
  std::vector<double> observed_cost;  ///< C(ξ_{s→t}) per frame, metres
  std::vector<RecognitionCurve> curves;  ///< the planned hypotheses, in the decision's order
  /// Where C*(ξ(t)→g) came from: "exact planar optimum" (planner_exact=1 on
  /// planar queries) or "RRT*" (the decision's planner, or the injected oracle).
  std::string cost_source;
  /// Of the prefix queries (neither the first nor the last frame, which
  /// reuse the decision's costs): how many were asked of the planner, how
  /// many started in the goal (cost 0, no planning), and how many the
  /// planner failed (PlanFailed: their costs are estimates, kept as such).
  int planner_queries = 0;
  int satisfied_queries = 0;
  int failed_queries = 0;
  /// With the exact planar optimum: the backward searches of the visibility
  /// graph those queries took (ExactPlanarCostToGo; one per hypothesis while
  /// the object's orientation holds).
  int exact_searches = 0;
  /// The first frame from which the decision's hypothesis (the best task
  /// predicate for "task", the motion predicate for "motion"; a tie goes to
  /// the task, as in the decision) stays the most probable to the end;
  /// nullopt when it never does.
  std::optional<int> recognized_frame;
  /// (recognized_frame − start_frame) / (end_frame − start_frame); 0 for a
  /// one-frame segment; nullopt with recognized_frame.
  std::optional<double> recognized_fraction;

  /// The posterior of a kind per frame, summed over its curves (FORMATS.md's
  /// "task" and "motion" series).
  std::vector<double> KindPosterior(HypothesisKind kind) const;
};

/// C*(x→g) of one planar query for many starts x: ExactShortestPath's
/// optimum (visibility.h), with the visibility graph searched once from the
/// goal backwards and reused while the moved object's orientation stays the
/// same (a new search for each new orientation), so that another start costs
/// one pass over the vertices it sees. Equal to ExactShortestPath of the
/// query from X_WO up to rounding.
class ExactPlanarCostToGo {
 public:
  /// `query`'s obstacles, bounds and goal; its start is ignored. Throws
  /// std::invalid_argument for a query that is not planar.
  explicit ExactPlanarCostToGo(PlanningQuery query);
  /// C*(X_WO→g), metres; infinity when the goal is unreachable.
  double Cost(const Eigen::Isometry3d& X_WO);
  /// Backward searches made so far (one per orientation met in a row).
  int searches() const { return fields_built_; }

 private:
  class Field;
  PlanningQuery query_;
  std::shared_ptr<const Field> field_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  int fields_built_ = 0;
};

/// The seed of the prefix query ending at `frame`: QuerySeed's, with the
/// frame in the query's identity (stable, independent of the stride and of
/// the order queries are made in).
uint64_t RecognitionQuerySeed(uint64_t run_seed, std::string_view demo_id, int segment_index,
                              int hypothesis_index, int frame);

/// Recognition of segment `index` from its decision (DecideSegment with the
/// same evidence, params, run seed, demo id and oracle): Eq. 2 on every
/// stride-th prefix. C*(ξ(t)→g) is planned from the object's smoothed
/// position at t (the one C(ξ) is measured on; at the start height when
/// planar) with its orientation at t, towards the hypothesis's goal (the
/// task region, or clear of the hulls of the decision's blocked segments),
/// by `plan` seeded by RecognitionQuerySeed, or, when params.exact_costs
/// and the query is planar, by the exact planar optimum (one backward search
/// per hypothesis, ExactPlanarCostToGo). For the planner,
/// positions already in the goal (GoalSatisfied, PlanOptimalPath's own first
/// test) cost 0 without a query. nullopt when the decision compared no
/// hypotheses by Eq. 2 (an easy case, "none", or an unreliable decision).
std::optional<Recognition> RecognizeSegment(const DemoEvidence& evidence, int index, const SegmentDecision& decision,
                                            const ReasoningParams& params, const RecognitionParams& recognition,
                                            uint64_t run_seed, std::string_view demo_id, const CostOracle& plan);

}  // namespace motive
