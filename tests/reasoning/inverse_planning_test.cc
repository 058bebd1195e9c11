#include "reasoning/inverse_planning.h"

#include "reasoning/reason_demo.h"
#include "reasoning/segmentation.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::FigureOneMotion;
using test::FigureOneTask;

struct Outcome {
  DemoReasoning reasoning;
  int planner_calls = 0;
};

Outcome ReasonWithExactCosts(const test::FigureOneScene& scene, const ReasoningParams& params = {}) {
  Outcome outcome;
  DemoInfo info;
  info.id = "000001";
  const CostOracle oracle = test::ExactCostOracle{&outcome.planner_calls};
  outcome.reasoning = ReasonDemo(test::KitchenDomain(), info, scene.tracks, scene.segments, params,
                                 1, oracle, test::AxisAlignedGeometry());
  return outcome;
}

TEST(InversePlanningTest, LogLikelihoodIsEquationTwo) {
  // FORMATS.md's example: β = 10, C* = 0.38, C(ξ) = 0.41, C*(q) = 0.
  EXPECT_NEAR(LogLikelihood(10.0, 0.38, 0.41, 0.0), -0.3, 1e-12);
  EXPECT_NEAR(LogLikelihood(10.0, 0.12, 0.41, 0.0), -2.9, 1e-12);
  EXPECT_EQ(LogLikelihood(10.0, std::numeric_limits<double>::infinity(), 0.41, 0.0),
            -std::numeric_limits<double>::infinity());
}

TEST(InversePlanningTest, ObservedCostIsTheHorizontalPathWhenPlanningIsPlanar) {
  const test::FigureOneScene scene = FigureOneTask(0.0);
  // Carried 0.30 m in y while lifted 0.08 m and set down again.
  EXPECT_NEAR(ObservedCost(scene.tracks, scene.segments[0], true, 7), 0.30, 0.005);
  EXPECT_NEAR(ObservedCost(scene.tracks, scene.segments[0], false, 0), 0.30 + 2 * 0.08, 0.005);
  // Smoothing cuts the corners of the lift but the 3-D path stays longer.
  EXPECT_GT(ObservedCost(scene.tracks, scene.segments[0], false, 7), 0.30 + 0.08);
  const test::FigureOneScene noisy = FigureOneTask(0.003, 4);
  EXPECT_NEAR(ObservedCost(noisy.tracks, noisy.segments[0], true, 7), 0.30, 0.02);
}

TEST(InversePlanningTest, FigureOneClearingTheWayIsMotion) {
  const test::FigureOneScene scene = FigureOneMotion();
  const Outcome outcome = ReasonWithExactCosts(scene);
  const auto& decisions = outcome.reasoning.decisions;
  ASSERT_EQ(decisions.size(), 2u);
  const SegmentDecision& box = decisions[0];
  EXPECT_EQ(box.task_predicates, std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_EQ(box.blocked, std::vector<int>{1});
  EXPECT_EQ(box.unblocks, std::vector<int>{1});
  EXPECT_EQ(box.decision, "motion");
  EXPECT_TRUE(box.intended.empty());
  ASSERT_EQ(box.hypotheses.size(), 2u);
  const Hypothesis& task = box.hypotheses[0];
  const Hypothesis& motion = box.hypotheses[1];
  EXPECT_EQ(task.kind, HypothesisKind::kTask);
  EXPECT_EQ(task.atom, "in_storage(cracker_box)");
  EXPECT_NEAR(task.cost_from_start, 0.03, 0.004);
  EXPECT_EQ(task.cost_from_end, 0.0);
  EXPECT_EQ(motion.kind, HypothesisKind::kMotion);
  EXPECT_NEAR(motion.cost_from_start, 0.07, 0.01);  // the swept box grows with the noise
  EXPECT_EQ(motion.cost_from_end, 0.0);
  EXPECT_NEAR(box.observed_cost, 0.08, 0.01);
  EXPECT_NEAR(task.log_likelihood, 10 * (task.cost_from_start - box.observed_cost), 1e-9);
  EXPECT_NEAR(box.margin, motion.log_likelihood - task.log_likelihood, 1e-9);
  EXPECT_GT(box.margin, 0.2);
  EXPECT_FALSE(task.path_from_start.empty());
  // The blocked segment by object and frames, which stay true when an edit renumbers segments.
  const Segment& bowl = scene.segments[1];
  EXPECT_NE(box.reason.find("clearing the way for the bowl's move over frames " + std::to_string(bowl.start_frame) +
                            "–" + std::to_string(bowl.end_frame)),
            std::string::npos)
      << box.reason;
  EXPECT_EQ(outcome.planner_calls, 4);  // two hypotheses, from s and from q
  // The bowl unblocks nothing: its task predicate is intended without planning.
  EXPECT_EQ(decisions[1].decision, "task");
  EXPECT_EQ(decisions[1].intended, std::vector<std::string>{"on_stove(bowl)"});
  EXPECT_EQ(outcome.reasoning.goal, std::vector<std::string>{"on_stove(bowl)"});
}

TEST(InversePlanningTest, FigureOneCarriedDeepIntoStorageIsTask) {
  const Outcome outcome = ReasonWithExactCosts(FigureOneTask());
  const SegmentDecision& box = outcome.reasoning.decisions[0];
  EXPECT_EQ(box.unblocks, std::vector<int>{1});
  EXPECT_EQ(box.decision, "task");
  EXPECT_EQ(box.intended, std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_NEAR(box.hypotheses[0].cost_from_start, 0.15, 0.004);
  EXPECT_NEAR(box.hypotheses[1].cost_from_start, 0.03, 0.01);
  EXPECT_GT(box.margin, 0.8);
  EXPECT_NE(box.reason.find("better explained by in_storage(cracker_box)"), std::string::npos) << box.reason;
  EXPECT_EQ(outcome.reasoning.goal,
            (std::vector<std::string>{"in_storage(cracker_box)", "on_stove(bowl)"}));
}

TEST(InversePlanningTest, ThePriorCanOverturnAWeakDecision) {
  ReasoningParams params;
  params.Set("task_log_odds", 3.0);  // strong belief in task predicates
  const Outcome outcome = ReasonWithExactCosts(FigureOneMotion(), params);
  EXPECT_EQ(outcome.reasoning.decisions[0].decision, "task");
}

TEST(InversePlanningTest, EasyCaseTaskPredicateWithoutUnblocking) {
  // From the workspace to storage, nowhere near the bowl's way.
  const Outcome outcome = ReasonWithExactCosts(test::FigureOne({0.80, 0.20}, {0.80, 0.70}, 0.003, 2));
  const SegmentDecision& box = outcome.reasoning.decisions[0];
  EXPECT_TRUE(box.blocked.empty());
  EXPECT_EQ(box.decision, "task");
  EXPECT_EQ(box.intended, std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_EQ(box.margin, std::numeric_limits<double>::infinity());
  ASSERT_EQ(box.hypotheses.size(), 1u);
  EXPECT_EQ(box.hypotheses[0].planner_status, "not planned (easy case)");
  EXPECT_EQ(outcome.planner_calls, 0);
}

TEST(InversePlanningTest, EasyCaseMotionWithoutTaskPredicate) {
  // Out of the bowl's way to a spot in no region.
  const Outcome outcome = ReasonWithExactCosts(test::FigureOne({0.40, 0.46}, {0.85, 0.46}, 0.003, 3));
  const SegmentDecision& box = outcome.reasoning.decisions[0];
  EXPECT_TRUE(box.task_predicates.empty());
  EXPECT_EQ(box.unblocks, std::vector<int>{1});
  EXPECT_EQ(box.decision, "motion");
  EXPECT_TRUE(box.intended.empty());
  EXPECT_EQ(outcome.planner_calls, 0);
  EXPECT_NE(box.reason.find("achieves no task predicate but unblocks the bowl's move over frames"), std::string::npos)
      << box.reason;
}

TEST(InversePlanningTest, EasyCaseNeither) {
  // Moved within storage, out of everyone's way.
  const Outcome outcome = ReasonWithExactCosts(test::FigureOne({0.40, 0.68}, {0.80, 0.72}, 0.003, 4));
  const SegmentDecision& box = outcome.reasoning.decisions[0];
  EXPECT_EQ(box.decision, "none");
  EXPECT_TRUE(box.intended.empty());
  EXPECT_TRUE(box.hypotheses.empty());
  EXPECT_EQ(outcome.planner_calls, 0);
}

TEST(InversePlanningTest, StillBlockingAtTheEndDoesNotUnblock) {
  // Moved along the bowl's way: still blocking it at the end.
  const Outcome outcome = ReasonWithExactCosts(test::FigureOne({0.40, 0.48}, {0.30, 0.48}, 0.003, 5));
  const SegmentDecision& box = outcome.reasoning.decisions[0];
  EXPECT_EQ(box.blocked, std::vector<int>{1});
  EXPECT_TRUE(box.unblocks.empty());
  EXPECT_EQ(box.decision, "none");
}

TEST(InversePlanningTest, QueriesAreSeededPerHypothesis) {
  std::vector<uint64_t> seeds;
  const CostOracle recorder = [&](const PlanningQuery& query, const PlannerOptions& options) {
    seeds.push_back(options.seed);
    return test::ExactCostOracle{}(query, options);
  };
  const test::FigureOneScene scene = FigureOneMotion();
  DemoInfo info;
  info.id = "000007";
  ReasonDemo(test::KitchenDomain(), info, scene.tracks, scene.segments, ReasoningParams(), 42, recorder,
             test::AxisAlignedGeometry());
  ASSERT_EQ(seeds.size(), 4u);
  EXPECT_EQ(seeds[0], QuerySeed(42, "000007", 0, 0, false));
  EXPECT_EQ(seeds[1], QuerySeed(42, "000007", 0, 0, true));
  EXPECT_EQ(seeds[2], QuerySeed(42, "000007", 0, 1, false));
  EXPECT_EQ(seeds[3], QuerySeed(42, "000007", 0, 1, true));
}

TEST(InversePlanningTest, ASingleSegmentCanBeRecomputed) {
  const test::FigureOneScene scene = FigureOneTask();
  const Domain domain = test::KitchenDomain();
  const MotionGeometry geometry = test::AxisAlignedGeometry();
  const DemoEvidence evidence = PrepareDemo(domain, scene.tracks, scene.segments, ReasoningParams(), geometry);
  const SegmentDecision alone = DecideSegment(evidence, 0, ReasoningParams(), 1, "000001", geometry,
                                              test::ExactCostOracle{});
  const Outcome whole = ReasonWithExactCosts(scene);
  EXPECT_EQ(alone.decision, whole.reasoning.decisions[0].decision);
  EXPECT_EQ(alone.margin, whole.reasoning.decisions[0].margin);
  EXPECT_EQ(PoolDecisions(evidence, whole.reasoning.decisions), whole.reasoning.goal);
  EXPECT_THROW(DecideSegment(evidence, 2, ReasoningParams(), 1, "000001", geometry, test::ExactCostOracle{}),
               std::out_of_range);
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

TEST(InversePlanningTest, FromNoisyTracksThroughSegmentationToTheGoal) {
  const Domain domain = test::KitchenDomain();
  for (uint64_t seed : {1u, 2u, 3u}) {
    for (bool clearing : {true, false}) {
      const test::FigureOneScene scene = clearing ? FigureOneMotion(0.003, seed) : FigureOneTask(0.003, seed);
      const std::vector<Segment> segments = SegmentDemo(domain, scene.tracks, SegmentationParams());
      ASSERT_EQ(segments.size(), 2u);
      DemoInfo info;
      info.id = "000001";
      const DemoReasoning result = ReasonDemo(domain, info, scene.tracks, segments, ReasoningParams(), seed,
                                              test::ExactCostOracle{}, test::AxisAlignedGeometry());
      EXPECT_EQ(result.decisions[0].decision, clearing ? "motion" : "task") << "seed " << seed;
      const std::vector<std::string> expected =
          clearing ? std::vector<std::string>{"on_stove(bowl)"}
                   : std::vector<std::string>{"in_storage(cracker_box)", "on_stove(bowl)"};
      EXPECT_EQ(result.goal, expected);
    }
  }
}

}  // namespace
}  // namespace motive
