#include "reasoning/pooling.h"

#include "reasoning/reason_demo.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::PoseAt;

TEST(PoolingTest, OnStoveIsAPreconditionOfCookedAndIsDropped) {
  const Domain domain = test::KitchenDomain();
  const test::CookingScene scene = test::Cooking(90);
  const PredicateTimeline timeline = EvaluatePredicates(domain, scene.tracks, scene.segments);
  const std::vector<std::vector<std::string>> intended = {
      {"in(tomato_soup_can,bowl)"}, {"cooked(tomato_soup_can)", "on_stove(bowl)"}, {"in_workspace(bowl)"}};
  EXPECT_EQ(PoolGoal(domain, scene.segments, intended, timeline),
            (std::vector<std::string>{"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)",
                                      "in_workspace(bowl)"}));
}

TEST(PoolingTest, OnStoveStaysWithoutCooking) {
  // The bowl is carried onto the stove and left there; nothing was poured.
  const Domain domain = test::KitchenDomain();
  const ObjectTrack bowl = test::CarryTrack(test::kBowl, 200, PoseAt(0.5, 0.2), PoseAt(0.12, 0.45), 20, 60);
  const std::vector<Segment> segments = {test::MakeSegment(test::kBowl, 20, 60)};
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(200, {bowl}), segments);
  EXPECT_EQ(PoolGoal(domain, segments, {{"on_stove(bowl)"}}, timeline),
            std::vector<std::string>{"on_stove(bowl)"});
}

TEST(PoolingTest, AnAtomUndoneLaterIsDropped) {
  // The box goes to storage, later back to the workspace.
  const Domain domain = test::KitchenDomain();
  const int n = 200;
  const ObjectTrack box = test::TrackFromKeyframes(
      test::kCrackerBox, n,
      {{20, PoseAt(0.5, 0.2)}, {60, PoseAt(0.5, 0.7)}, {120, PoseAt(0.5, 0.7)}, {160, PoseAt(0.6, 0.2)}});
  const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 20, 60),
                                         test::MakeSegment(test::kCrackerBox, 120, 160)};
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(n, {box}), segments);
  EXPECT_EQ(PoolGoal(domain, segments, {{"in_storage(cracker_box)"}, {"in_workspace(cracker_box)"}}, timeline),
            std::vector<std::string>{"in_workspace(cracker_box)"});
  // Undone even when the move back was not judged intended.
  EXPECT_TRUE(PoolGoal(domain, segments, {{"in_storage(cracker_box)"}, {}}, timeline).empty());
  EXPECT_THROW(PoolGoal(domain, segments, {{}}, timeline), std::invalid_argument);
}

TEST(PoolingTest, WholeCookingDemoGivesTheTrueGoal) {
  const Domain domain = test::KitchenDomain();
  test::CookingScene scene = test::Cooking(90);
  DemoInfo info;
  info.id = "000003";
  const DemoReasoning result = ReasonDemo(domain, info, scene.tracks, scene.segments, ReasoningParams(), 1,
                                          test::ExactCostOracle{}, test::AxisAlignedGeometry());
  ASSERT_EQ(result.decisions.size(), 3u);
  for (const auto& d : result.decisions) EXPECT_EQ(d.decision, "task") << d.reason;
  EXPECT_EQ(result.goal, (std::vector<std::string>{"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)",
                                                   "in_workspace(bowl)"}));
}

}  // namespace
}  // namespace motive
