// A planner that finds no path is not certainty: a decision resting on a
// query the planner did not solve is marked unreliable (the achieved task
// predicates stand, no margin), and every planned hypothesis carries the
// exact planar optimum of its query from the start beside the planner's
// estimate.
#include "reasoning/inverse_planning.h"

#include "reasoning/methods.h"
#include "reasoning/reason_demo.h"
#include "reasoning/visibility.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motive {
namespace {

using test::FigureOneMotion;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The exact costs, except that every motion-predicate query (clear of the
// hulls) that does not start in its goal fails as `status` would.
CostOracle MotionQueriesFail(PlanStatus status) {
  return [status](const PlanningQuery& query, const PlannerOptions& options) {
    PlanResult result = test::ExactCostOracle{}(query, options);
    if (query.goal.kind != GoalRegion::Kind::kClearOfHulls || result.status == PlanStatus::kAlreadySatisfied)
      return result;
    result.status = status;
    // An approximate path ends short of the goal with a finite estimate; no path costs infinity.
    result.cost = status == PlanStatus::kApproximateSolution ? 0.01 : kInfinity;
    return result;
  };
}

SegmentDecision DecideFirstSegment(const test::FigureOneScene& scene, const CostOracle& oracle,
                                   const ReasoningParams& params = {}) {
  const Domain domain = test::KitchenDomain();
  const MotionGeometry geometry = test::AxisAlignedGeometry();
  const DemoEvidence evidence = PrepareDemo(domain, scene.tracks, scene.segments, params, geometry);
  return DecideSegment(evidence, 0, params, 1, "000001", geometry, oracle);
}

TEST(PlannerFailure, SolvedQueriesKeepTheRuleOfThePaper) {
  const SegmentDecision d = DecideFirstSegment(FigureOneMotion(), test::ExactCostOracle{});
  EXPECT_FALSE(d.unreliable);
  EXPECT_EQ(d.decision, "motion");
  EXPECT_TRUE(std::isfinite(d.margin));
  for (const Hypothesis& h : d.hypotheses) EXPECT_EQ(h.failed_queries, 0) << h.planner_status;
  EXPECT_EQ(d.hypotheses[0].planner_status, "from start: reached the goal region; from end: starts in the goal region");
}

TEST(PlannerFailure, AFailedMotionQueryMakesTheDecisionUnreliableNotCertain) {
  // With the exact costs the box clears the way (motion); when the motion
  // predicate's queries fail, Eq. 2 would give "task" with an infinite
  // margin (log P = −∞ against a finite one). It is unreliable instead.
  for (PlanStatus status : {PlanStatus::kNoSolution, PlanStatus::kApproximateSolution, PlanStatus::kInvalidGoal}) {
    SCOPED_TRACE(ToString(status));
    const SegmentDecision d = DecideFirstSegment(FigureOneMotion(), MotionQueriesFail(status));
    EXPECT_TRUE(d.unreliable);
    EXPECT_EQ(d.decision, "task");
    EXPECT_EQ(d.intended, std::vector<std::string>{"in_storage(cracker_box)"});
    EXPECT_TRUE(std::isnan(d.margin)) << d.margin;
    ASSERT_EQ(d.hypotheses.size(), 2u);
    EXPECT_EQ(d.hypotheses[0].failed_queries, 0);
    EXPECT_EQ(d.hypotheses[1].kind, HypothesisKind::kMotion);
    // From s the box blocks (the query fails); from q it is already clear.
    EXPECT_EQ(d.hypotheses[1].failed_queries, 1);
    EXPECT_NE(d.hypotheses[1].planner_status.find("from start: " + ToString(status)), std::string::npos)
        << d.hypotheses[1].planner_status;
    EXPECT_NE(d.reason.find("The planner did not solve 1 of the 4 queries Eq. 2 compares (clearing the way (from "
                            "start: " + ToString(status)),
              std::string::npos)
        << d.reason;
  }
}

TEST(PlannerFailure, RedecidingWithOtherParametersKeepsItUnreliable) {
  const SegmentDecision planned = DecideFirstSegment(FigureOneMotion(), MotionQueriesFail(PlanStatus::kNoSolution));
  ReasoningParams params;
  params.beta = 100.0;
  params.task_log_odds = -3.0;  // a prior for motion: without evidence it still does not decide
  const SegmentDecision again = RedecideSegment(planned, params);
  EXPECT_TRUE(again.unreliable);
  EXPECT_EQ(again.decision, "task");
  EXPECT_TRUE(std::isnan(again.margin));
  // And DecideSegment with those parameters says the same.
  const SegmentDecision direct = DecideFirstSegment(FigureOneMotion(), MotionQueriesFail(PlanStatus::kNoSolution),
                                                    params);
  EXPECT_EQ(direct.decision, again.decision);
  EXPECT_EQ(direct.intended, again.intended);
  EXPECT_EQ(direct.unreliable, again.unreliable);
}

TEST(PlannerFailure, TheExactPlanarOptimumIsNotAFailureEvenWhenUnreachable) {
  ReasoningParams params;
  params.exact_costs = true;
  const SegmentDecision d = DecideFirstSegment(FigureOneMotion(), test::ExactCostOracle{}, params);
  EXPECT_FALSE(d.unreliable);
  for (const Hypothesis& h : d.hypotheses) {
    EXPECT_EQ(h.failed_queries, 0);
    EXPECT_EQ(h.exact_cost_from_start, h.cost_from_start);  // the same query, answered the same way
    EXPECT_EQ(h.planner_status.find("reached"), std::string::npos) << h.planner_status;  // not RRT*'s words
  }
}

// ------------------------------------------------------- the exact check

// A hand-built planar scene: the cracker box (0.16 × 0.06) at (0.20, 0.40)
// must reach storage (x ∈ [0.3, 0.9], y ≥ 0.55), with the bowl (0.16 × 0.16)
// at (0.20, 0.52) right in front of it.
struct FailurePlanarScene {
  Domain domain = test::KitchenDomain();
  PlanningQuery query;
  Eigen::Isometry3d start = test::PoseAt(0.20, 0.40);
  Eigen::Isometry3d end = test::PoseAt(0.40, 0.70);

  explicit FailurePlanarScene(bool planar) {
    query.obj_id = test::kCrackerBox;
    query.moved_mesh = &domain.FindObjectById(test::kCrackerBox)->mesh;
    query.bounds_min = domain.table_min;
    query.bounds_max = domain.table_max;
    query.planar = planar;
    query.obstacles.push_back({test::kBowl, &domain.FindObjectById(test::kBowl)->mesh, test::PoseAt(0.20, 0.52)});
  }
};

Hypothesis PlanStorage(const FailurePlanarScene& scene, const ReasoningParams& params, const CostOracle& plan) {
  Hypothesis h;
  h.atom = "in_storage(cracker_box)";
  PlanHypothesis(h, scene.query, TaskGoalRegion(scene.domain, h.atom), scene.start, scene.end, 0.35, params, 1,
                 "000001", 0, 0, plan);
  return h;
}

TEST(ExactCost, BesideTheRrtCostOnAPlanarSceneAndNeverAbove) {
  const FailurePlanarScene scene(/*planar=*/true);
  ReasoningParams params;
  const Hypothesis h = PlanStorage(scene, params, PlanOptimalPath);
  ASSERT_EQ(h.failed_queries, 0) << h.planner_status;
  ASSERT_TRUE(std::isfinite(h.exact_cost_from_start));
  // The bowl's C-obstacle spans x ∈ [0.04, 0.36], y ∈ [0.41, 0.63]: the
  // shortest way goes to its corner (0.36, 0.41), then up its edge into
  // storage at (0.36, 0.55).
  EXPECT_NEAR(h.exact_cost_from_start, std::hypot(0.16, 0.01) + 0.14, 1e-9);
  PlanningQuery from_start = scene.query;
  from_start.X_WO_start = scene.start;
  from_start.goal = TaskGoalRegion(scene.domain, h.atom);
  EXPECT_DOUBLE_EQ(h.exact_cost_from_start, ExactShortestPath(from_start).length);
  // RRT* estimates C* from above (it may cut a corner by a fraction of the
  // collision resolution) and lands close.
  EXPECT_LE(h.exact_cost_from_start, h.cost_from_start + params.planner.collision_resolution);
  EXPECT_LT(h.cost_from_start, 1.10 * h.exact_cost_from_start);
}

TEST(ExactCost, NullForANonPlanarQuery) {
  const FailurePlanarScene scene(/*planar=*/false);
  ReasoningParams params;
  params.planar = false;
  const Hypothesis h = PlanStorage(scene, params, test::ExactCostOracle{});
  EXPECT_TRUE(std::isfinite(h.cost_from_start));
  EXPECT_TRUE(std::isnan(h.exact_cost_from_start)) << h.exact_cost_from_start;
}

TEST(ExactCost, InfiniteWhereTheExactModelHasNoPath) {
  // A wall across the whole table between the box and storage.
  FailurePlanarScene scene(/*planar=*/true);
  const TriangleMesh wall = test::BoxMesh(1.2, 0.04, 0.2);
  scene.query.obstacles = {{90, &wall, test::PoseAt(0.6, 0.47)}};
  const Hypothesis h = PlanStorage(scene, ReasoningParams(), test::ExactCostOracle{});
  EXPECT_EQ(h.exact_cost_from_start, kInfinity);  // stored and exported as null
}

TEST(ExactCost, InTheDecisionOfEveryPlannedHypothesis) {
  const SegmentDecision d = DecideFirstSegment(FigureOneMotion(), test::ExactCostOracle{});
  ASSERT_EQ(d.hypotheses.size(), 2u);
  // FigureOneMotion: C*(s→storage) = 0.03 m, exactly.
  EXPECT_NEAR(d.hypotheses[0].exact_cost_from_start, 0.03, 0.004);
  EXPECT_TRUE(std::isfinite(d.hypotheses[1].exact_cost_from_start));
  const SegmentDecision easy = DecideFirstSegment(test::FigureOne({0.80, 0.20}, {0.80, 0.70}, 0.003, 2),
                                                  test::ExactCostOracle{});
  ASSERT_EQ(easy.hypotheses.size(), 1u);
  EXPECT_TRUE(std::isnan(easy.hypotheses[0].exact_cost_from_start));  // not planned
}

}  // namespace
}  // namespace motive
