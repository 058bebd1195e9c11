// Inverse planning for one segment (paper Eq. 2, after Dragan's legibility):
//   log P(ξ|g) = β · (C*(s→g) − C(ξ) − C*(q→g)),
//   decide argmax_g log P(ξ|g) + log P(g) over g ∈ {task predicate, motion predicate}.
#pragma once

#include "reasoning/motion_predicate.h"
#include "reasoning/params.h"
#include "reasoning/planning.h"
#include "reasoning/predicates.h"
#include "reasoning/track_filter.h"
#include "reasoning/tracks.h"
#include "reasoning/types.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

/// Answers C*(x→g) queries; defaults to PlanOptimalPath (RRT*). Tests inject exact costs.
using CostOracle = std::function<PlanResult(const PlanningQuery&, const PlannerOptions&)>;

/// Parameters of the decision, listed and settable by name.
struct ReasoningParams {
  double beta = 10.0;          ///< rationality, per metre of path
  double task_log_odds = 0.0;  ///< log P(task) − log P(motion) (priors sum to one)
  PlannerOptions planner;      ///< seed is replaced per query by QuerySeed()
  bool planar = true;          ///< plan x-y at the start height and measure C(ξ) in x-y
  double max_lift = 0.30;      ///< 3-D planning: highest z above the start, metres
  int smoothing_half_window = kDefaultSmoothingHalfWindow;  ///< frames each side when smoothing C(ξ) and swept hulls
  int swept_hull_max_poses = kDefaultSweptHullMaxPoses;
  /// Planar queries answered by the exact planar optimum (visibility.h)
  /// instead of RRT*: the reference C* of the method, for measuring what the
  /// planner's estimates cost.
  bool exact_costs = false;
  /// Online recognition (SegmentDecision::recognition): Eq. 2 on every k-th
  /// prefix of a decided segment (its end always); 0 computes none. It
  /// changes no decision.
  int recognition_stride = 1;
  /// Online recognition, planar queries: the visibility graph of a
  /// hypothesis is searched again only when the object's orientation moves
  /// more than this (degrees) from the one it was searched for.
  double recognition_rotation_tolerance = 5.0;

  /// log P(task) and log P(motion) from task_log_odds.
  double LogPriorTask() const;
  double LogPriorMotion() const;

  ParamSet ToParamSet() const;
  static ReasoningParams FromParamSet(const ParamSet& params);
  void Set(std::string_view name, double value);
};

/// What the decision of one segment is computed from; built once per demo by
/// PrepareDemo and reusable when a single segment is recomputed. Holds
/// pointers to the inputs, which must outlive it.
struct DemoEvidence {
  const Domain* domain = nullptr;
  /// The tracks every decision reads: the input's with robust rest poses
  /// (RestRobustTracks), owned by `rest_tracks` (shared so that the evidence
  /// can be copied and moved without `tracks` dangling).
  const DemoTracks* tracks = nullptr;
  std::shared_ptr<const DemoTracks> rest_tracks;
  /// The tracking noise of each object, measured on the input tracks
  /// (EstimateTrackNoise), in the order of domain->objects.
  std::vector<TrackNoise> noise;
  /// The tracks as given (before the rest poses), for counting what each
  /// rest pose rests on.
  const DemoTracks* input_tracks = nullptr;
  const std::vector<Segment>* segments = nullptr;
  PredicateTimeline timeline;
  std::vector<std::vector<std::string>> task_predicates;  ///< per segment
  std::vector<ConvexHull3> swept_hulls;                   ///< per segment
};

/// Measures each object's noise, replaces its rests by robust poses, and
/// evaluates predicates, task predicates and swept hulls of every segment.
DemoEvidence PrepareDemo(const Domain& domain, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         const MotionGeometry& geometry);

/// C(ξ): the observed path length of the segment's object from smoothed
/// positions, in x-y when `planar` (the planner plans x-y translation while
/// the person also lifts the object, so like is compared with like).
double ObservedCost(const DemoTracks& tracks, const Segment& segment, bool planar,
                    int smoothing_half_window);

/// log P(ξ|g) of Eq. 2; −infinity when C*(s→g) is not finite (g unreachable).
double LogLikelihood(double beta, double cost_from_start, double observed_cost,
                     double cost_from_end);

/// The planning problem of segment `segment`'s object for the C* queries of
/// Eq. 2: the other objects at their poses of the segment's start frame (the
/// paper's configuration space at t) as obstacles, the table as bounds; the
/// start pose and the goal are the caller's. Throws std::invalid_argument
/// for an object the domain does not have.
PlanningQuery SegmentPlanningQuery(const Domain& domain, const DemoTracks& tracks, const Segment& segment,
                                   const ReasoningParams& params);

/// The goal region of a region atom such as in_storage(X): inside any of its
/// predicate's polygons. Throws std::invalid_argument for another atom.
GoalRegion TaskGoalRegion(const Domain& domain, const std::string& atom);

/// Plans C*(s→g) and C*(q→g) of Eq. 2 for `h` towards `goal` from the
/// segment's start and end poses, seeded by QuerySeed(run_seed, demo_id,
/// segment_index, hypothesis_index, from_end), and fills its costs, paths,
/// planner status, failed queries, log-likelihood, and (planar queries) the
/// exact planar optimum of the query from the start.
void PlanHypothesis(Hypothesis& h, PlanningQuery query, const GoalRegion& goal, const Eigen::Isometry3d& X_WO_start,
                    const Eigen::Isometry3d& X_WO_end, double observed_cost, const ReasoningParams& params,
                    uint64_t run_seed, std::string_view demo_id, int segment_index, int hypothesis_index,
                    const CostOracle& plan);

/// Whether `h` was planned (its planner status is neither empty nor "not planned (...)").
bool WasPlanned(const Hypothesis& h);

/// The decision of a segment whose compared hypotheses include one that
/// rests on a failed planner query (Hypothesis::failed_queries > 0): Eq. 2
/// cannot judge it, so, as without motion reasoning, every achieved task
/// predicate stands: "task", `intended` the task predicates, `margin` NaN,
/// `unreliable`, and a reason naming the failed queries. The rule of
/// DecideSegment and RedecideSegment alike.
void DecideOnFailedPlanning(SegmentDecision& decision);

/// Whether the tracking noise measured in the demo could flip `decision`
/// (FORMATS.md `uncertain`), by propagating it: s and q are robust rest
/// poses, off by about 2σ·√2/√n in the plane (σ the object's noise, n the
/// observed frames of the rest, at most 30); a swept hull by 2σ·√2/√N (N the
/// smoothing window). Each C* is 1-Lipschitz in its start and in its goal's
/// boundary, so Eq. 2's comparison moves by at most β·2·(δs + δq + δhull):
/// a smaller margin could flip. So could a region edge within δ of s or q,
/// or a blocking test of s or q that changes when the object is shifted by
/// δ (+ δhull) in x or y. Fills `uncertain` and `uncertainty`.
void AssessUncertainty(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                       const MotionGeometry& geometry, SegmentDecision& decision);

/// The decision for segment `index`. Easy cases need no planning: no
/// unblocked segment → "task" (or "none" without task predicates); no task
/// predicate but unblocks → "motion". Otherwise each region task predicate
/// and the motion predicate are planned and compared; in(X,C) and cooked(X)
/// have no spatial goal and are intended whenever achieved. `margin` is the
/// winner's score minus the loser's (+infinity in an easy case). When a
/// planned query failed, the decision is DecideOnFailedPlanning's. The
/// decision's uncertainty is assessed (AssessUncertainty).
SegmentDecision DecideSegment(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                              uint64_t run_seed, std::string_view demo_id,
                              const MotionGeometry& geometry, const CostOracle& plan);

}  // namespace motive
