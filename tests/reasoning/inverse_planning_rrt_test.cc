// The decision with the real machinery: Qhull swept hulls, FCL intersection
// tests and OMPL's RRT* for the optimal costs.
#include "reasoning/reason_demo.h"

#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

// Equal, NaN (not planned) included.
bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

DemoReasoning ReasonWithRrtStar(const test::FigureOneScene& scene, uint64_t run_seed) {
  DemoInfo info;
  info.id = "000001";
  return ReasonDemo(test::KitchenDomain(), info, scene.tracks, scene.segments, ReasoningParams(), run_seed);
}

TEST(InversePlanningRrtTest, FigureOneClearingTheWayIsMotion) {
  const DemoReasoning result = ReasonWithRrtStar(test::FigureOneMotion(), 1);
  const SegmentDecision& box = result.decisions[0];
  EXPECT_EQ(box.unblocks, std::vector<int>{1});
  ASSERT_EQ(box.hypotheses.size(), 2u);
  EXPECT_EQ(box.decision, "motion") << box.reason;
  // Near the exact optima 0.03 (to storage) and 0.07 (clear of the bowl's hull).
  EXPECT_NEAR(box.hypotheses[0].cost_from_start, 0.03, 0.01);
  EXPECT_NEAR(box.hypotheses[1].cost_from_start, 0.07, 0.015);
  EXPECT_EQ(box.hypotheses[0].cost_from_end, 0.0);
  EXPECT_EQ(box.hypotheses[1].cost_from_end, 0.0);
  EXPECT_FALSE(box.hypotheses[1].path_from_start.empty());
  EXPECT_EQ(result.goal, std::vector<std::string>{"on_stove(bowl)"});
}

TEST(InversePlanningRrtTest, FigureOneCarriedDeepIntoStorageIsTask) {
  const DemoReasoning result = ReasonWithRrtStar(test::FigureOneTask(), 1);
  const SegmentDecision& box = result.decisions[0];
  EXPECT_EQ(box.unblocks, std::vector<int>{1});
  EXPECT_EQ(box.decision, "task") << box.reason;
  EXPECT_NEAR(box.hypotheses[0].cost_from_start, 0.15, 0.015);
  EXPECT_NEAR(box.hypotheses[1].cost_from_start, 0.03, 0.015);
  EXPECT_EQ(result.goal, (std::vector<std::string>{"in_storage(cracker_box)", "on_stove(bowl)"}));
}

TEST(InversePlanningRrtTest, SameSeedSameDecisionsAcrossSeedsSameVerdict) {
  const test::FigureOneScene scene = test::FigureOneMotion();
  const DemoReasoning first = ReasonWithRrtStar(scene, 7);
  const DemoReasoning again = ReasonWithRrtStar(scene, 7);
  ASSERT_EQ(first.decisions.size(), again.decisions.size());
  for (size_t i = 0; i < first.decisions.size(); ++i) {
    const SegmentDecision& a = first.decisions[i];
    const SegmentDecision& b = again.decisions[i];
    EXPECT_EQ(a.decision, b.decision);
    EXPECT_TRUE(Same(a.margin, b.margin));
    EXPECT_EQ(a.reason, b.reason);
    ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
    for (size_t k = 0; k < a.hypotheses.size(); ++k) {
      EXPECT_TRUE(Same(a.hypotheses[k].cost_from_start, b.hypotheses[k].cost_from_start));
      EXPECT_TRUE(Same(a.hypotheses[k].log_likelihood, b.hypotheses[k].log_likelihood));
      EXPECT_EQ(a.hypotheses[k].path_from_start, b.hypotheses[k].path_from_start);
    }
  }
  // Another run seed changes the sampled paths, not the verdict.
  for (uint64_t seed : {2u, 3u}) EXPECT_EQ(ReasonWithRrtStar(scene, seed).decisions[0].decision, "motion");
}

}  // namespace
}  // namespace motive
