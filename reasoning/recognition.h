// Online intent recognition (paper Eq. 2 on prefixes): how a segment's
// decision unfolds over its motion. For every prefix ξ_{s→t} of the
// segment's observed path,
//   log P(ξ_{s→t} | g) = β · (C*(s→g) − C(ξ_{s→t}) − C*(ξ(t)→g)),
// with the prior, normalized over the hypotheses the decision compared. The
// full prefix (t = end frame) is the decision's own Eq. 2: its costs are the
// decision's, not planned again, so the curve ends where the decision did.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/types.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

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
/// params.recognition_stride-th prefix. C*(ξ(t)→g) is asked from the
/// object's smoothed position at t (the one C(ξ) is measured on; at the
/// start height when planar) with its orientation at t, towards the
/// hypothesis's goal (the task region, or clear of the hulls of the
/// decision's blocked segments). A planar query is answered by the exact
/// planar optimum, one backward search of the visibility graph per
/// hypothesis reused by every prefix (ExactPlanarCostToGo) while the object
/// keeps its orientation to within recognition_rotation_tolerance (the
/// orientation held is that of the last frame, walking the segment frame by
/// frame, that turned further than the tolerance: the same at any stride),
/// and its curve
/// measures C*(s→g) in that model too (Hypothesis::exact_cost_from_start);
/// a 3-D query by `plan` (RRT*), seeded by RecognitionQuerySeed, positions
/// already in the goal costing 0 without a query. The first and the last
/// frame take the decision's own costs, so the curve ends in the decision's
/// Eq. 2. nullopt when recognition_stride is 0 or the decision compared no
/// hypotheses by Eq. 2 (an easy case, "none", or an unreliable decision).
std::optional<Recognition> RecognizeSegment(const DemoEvidence& evidence, int index, const SegmentDecision& decision,
                                            const ReasoningParams& params, uint64_t run_seed,
                                            std::string_view demo_id, const CostOracle& plan);

/// Fills a recognition's scores from its costs and `decision`'s hypotheses
/// (their log_prior and, at the last frame, log_likelihood) with params.beta:
/// log-likelihoods, posteriors and the recognized frame and fraction of
/// `decision`'s kind. RedecideSegment calls it with another β and prior.
void ScoreRecognition(Recognition& recognition, const SegmentDecision& decision, const ReasoningParams& params);

/// The kind `recognition` says is the most probable after watching
/// `fraction` (0 to 1) of its segment's frames: at the last evaluated frame
/// at or before start + fraction · (end − start), rounded to a frame.
HypothesisKind KindAtFraction(const Recognition& recognition, double fraction);

/// What the decision would have been had the video stopped after
/// `fraction` (0 to 1) of its segment's frames: Eq. 2 at that prefix
/// (KindAtFraction's frame), with the rule of the decision itself — the
/// region task predicates whose prefix score (log P + log prior) is at least
/// the motion predicate's are intended, with those that have no spatial goal;
/// `decision` the leading kind, `margin` the winner's score minus the
/// loser's. A decision without a recognition (an easy case, "none", an
/// unreliable one) does not rest on the motion and is returned as it is.
SegmentDecision DecideAtFraction(const SegmentDecision& decision, double fraction);

}  // namespace motive
