// Online intent recognition: Eq. 2 on the prefixes of the paper's Figure 1
// blocker's move, with exact costs, the exact planar optimum and RRT*.
#include "reasoning/recognition.h"

#include "reasoning/methods.h"

#include "reasoning/visibility.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motive {
namespace {

// A scene's box segment decided and recognized; owns what the evidence points to.
struct Recognized {
  Domain domain = test::KitchenDomain();
  test::FigureOneScene scene;
  DemoEvidence evidence;
  SegmentDecision decision;
  std::optional<Recognition> recognition;
  int planner_calls = 0;
};

std::unique_ptr<Recognized> Recognize(const test::FigureOneScene& scene, const ReasoningParams& params,
                                      int stride, bool rrt_star = false, bool axis_aligned = true,
                                      uint64_t run_seed = 1, int index = 0) {
  auto r = std::make_unique<Recognized>();
  r->scene = scene;
  const MotionGeometry geometry =
      axis_aligned ? test::AxisAlignedGeometry() : MotionGeometry::Default(params.swept_hull_max_poses);
  const CostOracle oracle =
      rrt_star ? CostOracle(PlanOptimalPath) : CostOracle(test::ExactCostOracle{&r->planner_calls});
  ReasoningParams with_stride = params;
  with_stride.recognition_stride = stride;
  r->evidence = PrepareDemo(r->domain, r->scene.tracks, r->scene.segments, with_stride, geometry);
  // The decision carries its recognition; RecognizeSegment on its own says the same.
  r->decision = DecideSegment(r->evidence, index, with_stride, run_seed, "000001", geometry, oracle);
  r->recognition = r->decision.recognition;
  const std::optional<Recognition> again =
      RecognizeSegment(r->evidence, index, r->decision, with_stride, run_seed, "000001", oracle);
  EXPECT_EQ(again.has_value(), r->recognition.has_value());
  if (again && r->recognition) {
    EXPECT_EQ(again->curves.back().posterior, r->recognition->curves.back().posterior);
  }
  return r;
}

// The first frame at which the noiseless box's centre reaches y = `y` (it moves in +y).
int FrameReaching(const test::FigureOneScene& noiseless, double y) {
  const ObjectTrack* box = noiseless.tracks.Find(test::kCrackerBox);
  for (size_t f = 0; f < box->samples.size(); ++f)
    if (box->samples[f].X_WO.translation().y() >= y) return static_cast<int>(f);
  return -1;
}

const RecognitionCurve& CurveOf(const Recognition& recognition, HypothesisKind kind) {
  for (const RecognitionCurve& curve : recognition.curves)
    if (curve.kind == kind) return curve;
  throw std::logic_error("no curve of that kind");
}

TEST(RecognitionTest, CarriedPastTheClearPlaceIntoStorageIsRecognizedAsTaskBeforeItArrives) {
  // The box could clear the bowl's way by stepping 3 cm back; it is carried
  // forward across the way into storage (which begins at y = 0.55).
  const auto r = Recognize(test::FigureOneTask(), ReasoningParams(), 1);
  ASSERT_EQ(r->decision.decision, "task") << r->decision.reason;
  ASSERT_TRUE(r->recognition.has_value());
  const Recognition& recognition = *r->recognition;
  EXPECT_EQ(recognition.frames.front(), 30);
  EXPECT_EQ(recognition.frames.back(), 80);
  EXPECT_EQ(recognition.frames.size(), 51u);
  EXPECT_EQ(recognition.cost_source, "exact planar optimum");  // planar: the visibility graph
  const int enters_storage = FrameReaching(test::FigureOneTask(0.0), 0.55);
  ASSERT_GT(enters_storage, 30);
  ASSERT_TRUE(recognition.recognized_frame.has_value());
  EXPECT_LT(*recognition.recognized_frame, enters_storage);
  EXPECT_LT(*recognition.recognized_fraction, (enters_storage - 30) / 50.0);
  // At the start the prior ties the hypotheses: that is no recognition yet.
  EXPECT_GT(*recognition.recognized_fraction, 0.0);
  // Just before it arrives, the task is already clearly the more probable.
  const std::vector<double> task = recognition.KindPosterior(HypothesisKind::kTask);
  EXPECT_GT(task[static_cast<size_t>(enters_storage - 1 - 30)], 0.75);
  // Before anything moved, Eq. 2 is 0 for both: the prior (even odds) stands.
  EXPECT_DOUBLE_EQ(task.front(), 0.5);
}

TEST(RecognitionTest, ClearedToTheNearestClearPlaceIsRecognizedAsMotionOnceItPassesStorage) {
  // The box steps from the bowl's way to the nearest clear place (y = 0.59),
  // which lies in storage: until it crosses the storage edge (0.55) both
  // explanations fit equally; past it, only clearing the way explains going
  // on. A slight prior for the task breaks the tie.
  ReasoningParams params;
  params.task_log_odds = 0.05;
  const auto r = Recognize(test::FigureOneMotion(), params, 1);
  ASSERT_EQ(r->decision.decision, "motion") << r->decision.reason;
  ASSERT_TRUE(r->recognition.has_value());
  const Recognition& recognition = *r->recognition;
  const test::FigureOneScene noiseless = test::FigureOneMotion(0.0);
  const int enters_storage = FrameReaching(noiseless, 0.55);
  const int clear = FrameReaching(noiseless, 0.59);
  ASSERT_TRUE(recognition.recognized_frame.has_value());
  EXPECT_GE(*recognition.recognized_frame, enters_storage);
  EXPECT_LE(*recognition.recognized_frame, clear);
  EXPECT_LT(*recognition.recognized_frame, 80);
  // Before it reaches storage the task (with its prior) is still ahead.
  const std::vector<double> motion = recognition.KindPosterior(HypothesisKind::kMotion);
  for (size_t k = 0; recognition.frames[k] < enters_storage - 1; ++k) EXPECT_LT(motion[k], 0.5) << recognition.frames[k];
}

TEST(RecognitionTest, TheFullPrefixIsTheDecisionsEquationTwo) {
  for (const bool exact_planar : {false, true}) {
    for (const test::FigureOneScene& scene : {test::FigureOneTask(), test::FigureOneMotion()}) {
      ReasoningParams params;
      params.exact_costs = exact_planar;
      const auto r = Recognize(scene, params, 7);
      ASSERT_TRUE(r->recognition.has_value());
      const Recognition& recognition = *r->recognition;
      EXPECT_EQ(recognition.cost_source, "exact planar optimum");
      // Stride 7 over [30, 80]: 30, 37, ..., 79, and the end.
      EXPECT_EQ(recognition.frames, (std::vector<int>{30, 37, 44, 51, 58, 65, 72, 79, 80}));
      EXPECT_DOUBLE_EQ(recognition.observed_cost.back(), r->decision.observed_cost);
      ASSERT_EQ(recognition.curves.size(), 2u);
      double total = 0.0;
      const RecognitionCurve* best = nullptr;
      for (const RecognitionCurve& curve : recognition.curves) {
        const Hypothesis& h = r->decision.hypotheses[static_cast<size_t>(curve.hypothesis)];
        EXPECT_EQ(curve.kind, h.kind);
        EXPECT_EQ(curve.log_likelihood.back(), h.log_likelihood);
        EXPECT_EQ(curve.cost_to_go.back(), h.cost_from_end);
        total += curve.posterior.back();
        if (!best || curve.posterior.back() > best->posterior.back()) best = &curve;
      }
      EXPECT_NEAR(total, 1.0, 1e-12);
      EXPECT_EQ(best->kind == HypothesisKind::kTask ? "task" : "motion", r->decision.decision);
      // The posterior log-odds at the end are the decision's margin.
      const double task = CurveOf(recognition, HypothesisKind::kTask).posterior.back();
      const double motion = CurveOf(recognition, HypothesisKind::kMotion).posterior.back();
      EXPECT_NEAR(std::abs(std::log(task / motion)), r->decision.margin, 1e-9);
      EXPECT_EQ(recognition.recognized_frame.has_value(), true);
      // Every prefix query in between was answered (or started in the goal).
      EXPECT_EQ(recognition.planner_queries + recognition.satisfied_queries, 2 * 7);
      EXPECT_EQ(recognition.failed_queries, 0);
      // Watching the whole segment is the decision.
      EXPECT_EQ(KindAtFraction(recognition, 1.0) == HypothesisKind::kTask ? "task" : "motion", r->decision.decision);
    }
  }
}

TEST(RecognitionTest, AnotherBetaAndPriorRescoreTheSameCosts) {
  const auto r = Recognize(test::FigureOneTask(), ReasoningParams(), 5);
  ASSERT_TRUE(r->recognition.has_value());
  ReasoningParams other;
  other.beta = 3.0;
  other.task_log_odds = -1.0;
  const SegmentDecision redecided = RedecideSegment(r->decision, other);
  ASSERT_TRUE(redecided.recognition.has_value());
  const Recognition& a = *r->recognition;
  const Recognition& b = *redecided.recognition;
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (size_t i = 0; i < a.curves.size(); ++i) EXPECT_EQ(a.curves[i].cost_to_go, b.curves[i].cost_to_go);
  EXPECT_NE(a.curves[0].posterior, b.curves[0].posterior);
  // The end is the redecided decision's Eq. 2, whatever it decided.
  const double task = CurveOf(b, HypothesisKind::kTask).posterior.back();
  const double motion = CurveOf(b, HypothesisKind::kMotion).posterior.back();
  EXPECT_NEAR(std::abs(std::log(task / motion)), redecided.margin, 1e-9);
  EXPECT_EQ(KindAtFraction(b, 1.0) == HypothesisKind::kTask ? "task" : "motion", redecided.decision);
  // At the start nothing is known but the prior.
  EXPECT_NEAR(std::log(CurveOf(b, HypothesisKind::kTask).posterior.front() /
                       CurveOf(b, HypothesisKind::kMotion).posterior.front()),
              other.task_log_odds, 1e-9);
}

TEST(RecognitionTest, TheDecisionAtAFractionIsEquationTwoOnThatPrefix) {
  for (const test::FigureOneScene& scene : {test::FigureOneTask(), test::FigureOneMotion()}) {
    const auto r = Recognize(scene, ReasoningParams(), 1);
    ASSERT_TRUE(r->recognition.has_value());
    // The whole segment: the decision itself.
    const SegmentDecision whole = DecideAtFraction(r->decision, 1.0);
    EXPECT_EQ(whole.decision, r->decision.decision);
    EXPECT_EQ(whole.intended, r->decision.intended);
    EXPECT_NEAR(whole.margin, r->decision.margin, 1e-9);
    // Nothing watched: the prior, a tie, goes to the task.
    const SegmentDecision none = DecideAtFraction(r->decision, 0.0);
    EXPECT_EQ(none.decision, "task");
    EXPECT_EQ(none.intended, r->decision.task_predicates);
    EXPECT_NEAR(none.margin, 0.0, 1e-12);
    // In between, what the curve says at that frame.
    for (const double f : {0.25, 0.5, 0.75}) {
      const SegmentDecision at = DecideAtFraction(r->decision, f);
      EXPECT_EQ(at.decision == "task", KindAtFraction(*r->recognition, f) == HypothesisKind::kTask) << f;
      EXPECT_EQ(at.intended.empty(), at.decision == "motion") << f;
    }
  }
  // A decision that does not rest on the motion stands at every fraction.
  const auto easy = Recognize(test::FigureOneTask(), ReasoningParams(), 1, false, true, 1, 1);
  EXPECT_EQ(DecideAtFraction(easy->decision, 0.1).intended, easy->decision.intended);
}

TEST(RecognitionTest, AnEasyCaseHasNoCurve) {
  // The bowl's move unblocks nothing: nothing was compared by Eq. 2.
  const auto r = Recognize(test::FigureOneTask(), ReasoningParams(), 1, false, true, 1, 1);
  EXPECT_EQ(r->decision.decision, "task");
  EXPECT_FALSE(r->recognition.has_value());
}

TEST(RecognitionTest, TheStrideIsANamedParameterAndZeroComputesNone) {
  ReasoningParams params;
  params.Set("recognition_stride", 5);
  EXPECT_EQ(params.recognition_stride, 5);
  EXPECT_EQ(ReasoningParams::FromParamSet(params.ToParamSet()).recognition_stride, 5);
  EXPECT_THROW(params.Set("recognition_stride", -1), std::invalid_argument);
  const auto r = Recognize(test::FigureOneTask(), ReasoningParams(), 0);
  EXPECT_EQ(r->decision.decision, "task");
  EXPECT_FALSE(r->recognition.has_value());
}

TEST(RecognitionTest, WithRrtStarTheCurveIsDeterministicForASeed) {
  // The real machinery (Qhull hulls, FCL, RRT*), every 10th frame, in 3-D:
  // the prefix queries are RRT*'s, seeded per query.
  const test::FigureOneScene scene = test::FigureOneTask();
  ReasoningParams params;
  params.planar = false;
  const auto first = Recognize(scene, params, 10, true, false, 7);
  const auto again = Recognize(scene, params, 10, true, false, 7);
  ASSERT_EQ(first->decision.decision, "task") << first->decision.reason;
  ASSERT_TRUE(first->recognition.has_value());
  ASSERT_TRUE(again->recognition.has_value());
  const Recognition& a = *first->recognition;
  const Recognition& b = *again->recognition;
  EXPECT_EQ(a.cost_source, "RRT*");
  EXPECT_EQ(a.frames, (std::vector<int>{30, 40, 50, 60, 70, 80}));
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.observed_cost, b.observed_cost);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (size_t i = 0; i < a.curves.size(); ++i) {
    EXPECT_EQ(a.curves[i].cost_to_go, b.curves[i].cost_to_go);
    EXPECT_EQ(a.curves[i].posterior, b.curves[i].posterior);
  }
  EXPECT_EQ(a.recognized_frame, b.recognized_frame);
  EXPECT_EQ(a.planner_queries, b.planner_queries);
  EXPECT_EQ(a.failed_queries, 0);
  // RRT* agrees with the exact costs on where the task becomes clear.
  ASSERT_TRUE(a.recognized_frame.has_value());
  EXPECT_LT(*a.recognized_frame, FrameReaching(test::FigureOneTask(0.0), 0.55));
  // The query's identity includes the frame: a different frame, a different seed.
  EXPECT_NE(RecognitionQuerySeed(7, "000001", 0, 0, 40), RecognitionQuerySeed(7, "000001", 0, 0, 41));
  EXPECT_NE(RecognitionQuerySeed(7, "000001", 0, 0, 40), QuerySeed(7, "000001", 0, 0, true));
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

TEST(RecognitionTest, OneBackwardSearchGivesTheExactOptimumFromEveryStart) {
  // The box behind the bowl: the way to storage or out of a hull in front
  // of it bends around the bowl's C-obstacle.
  const Domain domain = test::KitchenDomain();
  PlanningQuery query;
  query.moved_mesh = &domain.FindObjectById(test::kCrackerBox)->mesh;
  query.bounds_min = domain.table_min;
  query.bounds_max = domain.table_max;
  query.obstacles.push_back({test::kBowl, &domain.FindObjectById(test::kBowl)->mesh, test::PoseAt(0.60, 0.48)});
  query.obstacles.push_back({test::kSoupCan, &domain.FindObjectById(test::kSoupCan)->mesh, test::PoseAt(0.35, 0.47)});
  std::vector<GoalRegion> goals(2);
  goals[0].polygons = {test::Rectangle(0.3, 0.55, 0.9, 0.8)};
  goals[1].kind = GoalRegion::Kind::kClearOfHulls;
  goals[1].hulls = {test::BoxHull(Eigen::AlignedBox3d(Eigen::Vector3d(0.45, 0.2, 0.0), Eigen::Vector3d(0.75, 0.4, 0.2)))};
  for (const GoalRegion& goal : goals) {
    query.goal = goal;
    ExactPlanarCostToGo field(query);
    int bent = 0;
    for (double x = 0.02; x < 1.2; x += 0.07) {
      for (double y = 0.02; y < 0.8; y += 0.05) {
        PlanningQuery from = query;
        from.X_WO_start = test::PoseAt(x, y);
        const ExactPlanarPath exact = ExactShortestPath(from);
        const double cost = field.Cost(from.X_WO_start);
        if (std::isinf(exact.length)) {
          EXPECT_TRUE(std::isinf(cost)) << x << ", " << y;
        } else {
          EXPECT_NEAR(cost, exact.length, 1e-9) << x << ", " << y;
        }
        bent += exact.path.size() > 2 ? 1 : 0;
      }
    }
    EXPECT_GT(bent, 0);  // some optima bend around an obstacle
    EXPECT_EQ(field.searches(), 1);  // one orientation, one search
    // Another orientation is another scene.
    field.Cost(test::PoseAt(0.6, 0.2, 0.0, 0.0, M_PI / 2));
    EXPECT_EQ(field.searches(), 2);
  }
}

}  // namespace
}  // namespace motive
