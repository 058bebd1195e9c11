#include "reasoning/predicates.h"

#include "reasoning/atoms.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::PoseAt;

TEST(PredicatesTest, PointInPolygon) {
  const Polygon2 square = test::Rectangle(0, 0, 1, 1);
  EXPECT_TRUE(PointInPolygon(square, {0.5, 0.5}));
  EXPECT_FALSE(PointInPolygon(square, {1.5, 0.5}));
  const Polygon2 ell = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // non-convex
  EXPECT_TRUE(PointInPolygon(ell, {0.5, 1.5}));
  EXPECT_FALSE(PointInPolygon(ell, {1.5, 1.5}));
}

TEST(PredicatesTest, RegionAtomsHoldOnlyWhileResting) {
  const Domain domain = test::KitchenDomain();
  const int n = 120;
  const ObjectTrack box =
      test::CarryTrack(test::kCrackerBox, n, PoseAt(0.5, 0.2), PoseAt(0.5, 0.7), 30, 80);
  const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 30, 80)};
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(n, {box}), segments);
  ASSERT_EQ(timeline.num_frames(), n);
  EXPECT_EQ(timeline.At(10), std::vector<std::string>{"in_workspace(cracker_box)"});
  EXPECT_TRUE(timeline.At(79).empty());  // carried: rests nowhere
  EXPECT_EQ(timeline.At(100), std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_EQ(StateBefore(timeline, segments[0]), timeline.At(29));
  EXPECT_EQ(SegmentTaskPredicates(domain, segments, timeline, 0),
            std::vector<std::string>{"in_storage(cracker_box)"});
}

TEST(PredicatesTest, MovingWithinARegionAchievesNothing) {
  const Domain domain = test::KitchenDomain();
  const ObjectTrack box =
      test::CarryTrack(test::kCrackerBox, 120, PoseAt(0.4, 0.6), PoseAt(0.8, 0.7), 30, 80);
  const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 30, 80)};
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(120, {box}), segments);
  EXPECT_TRUE(SegmentTaskPredicates(domain, segments, timeline, 0).empty());
}

TEST(PredicatesTest, ARestingObjectKeepsItsAtomsThroughADropout) {
  const Domain domain = test::KitchenDomain();
  ObjectTrack box = test::TrackFromKeyframes(test::kCrackerBox, 50, {{0, PoseAt(0.5, 0.7)}});
  test::Drop(box, 10, 40);
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(50, {box}), {});
  EXPECT_EQ(timeline.At(25), std::vector<std::string>{"in_storage(cracker_box)"});
}

TEST(PredicatesTest, PouringPoseNeedsOverAboveAndTilted) {
  const Domain domain = test::KitchenDomain();
  const ObjectModel& bowl = *domain.FindObject("bowl");
  const Eigen::Isometry3d X_WC = PoseAt(0.5, 0.2);
  EXPECT_TRUE(IsPouringPose(bowl, X_WC, PoseAt(0.52, 0.21, 0.15, 2.0)));
  EXPECT_FALSE(IsPouringPose(bowl, X_WC, PoseAt(0.52, 0.21, 0.15, 1.4)));   // tilted < 90°
  EXPECT_FALSE(IsPouringPose(bowl, X_WC, PoseAt(0.62, 0.21, 0.15, 2.0)));   // beyond the radius 0.08
  EXPECT_FALSE(IsPouringPose(bowl, X_WC, PoseAt(0.52, 0.21, -0.05, 2.0)));  // below the bowl
}

TEST(PredicatesTest, PourAndCookAreLatchedAndAttributed) {
  const Domain domain = test::KitchenDomain();
  const test::CookingScene scene = test::Cooking(90);  // 3 s on the stove, cook_seconds is 2
  const PredicateTimeline timeline = EvaluatePredicates(domain, scene.tracks, scene.segments);
  EXPECT_TRUE(SetContains(timeline.At(45), "in(tomato_soup_can,bowl)"));
  EXPECT_FALSE(SetContains(timeline.At(34), "in(tomato_soup_can,bowl)"));
  EXPECT_FALSE(SetContains(timeline.At(175), "cooked(tomato_soup_can)"));  // 1.8 s
  EXPECT_TRUE(SetContains(timeline.At(185), "cooked(tomato_soup_can)"));   // 2.1 s
  const int last = timeline.num_frames() - 1;
  EXPECT_EQ(timeline.At(last), (std::vector<std::string>{"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)",
                                                         "in_storage(tomato_soup_can)", "in_workspace(bowl)"}));
  const auto task = AllTaskPredicates(domain, scene.segments, timeline);
  ASSERT_EQ(task.size(), 3u);
  EXPECT_EQ(task[0], std::vector<std::string>{"in(tomato_soup_can,bowl)"});
  EXPECT_EQ(task[1], (std::vector<std::string>{"cooked(tomato_soup_can)", "on_stove(bowl)"}));
  EXPECT_EQ(task[2], std::vector<std::string>{"in_workspace(bowl)"});
}

TEST(PredicatesTest, TooShortOnTheStoveOrNoStovePredicateNeverCooks) {
  const test::CookingScene short_stay = test::Cooking(45);  // 1.5 s
  const Domain domain = test::KitchenDomain();
  const PredicateTimeline timeline = EvaluatePredicates(domain, short_stay.tracks, short_stay.segments);
  EXPECT_FALSE(SetContains(timeline.At(timeline.num_frames() - 1), "cooked(tomato_soup_can)"));
  const test::CookingScene long_stay = test::Cooking(90);
  const PredicateTimeline no_stove =
      EvaluatePredicates(test::KitchenDomain(false), long_stay.tracks, long_stay.segments);
  EXPECT_FALSE(SetContains(no_stove.At(no_stove.num_frames() - 1), "cooked(tomato_soup_can)"));
  EXPECT_TRUE(SetContains(no_stove.At(no_stove.num_frames() - 1), "in(tomato_soup_can,bowl)"));
}

TEST(PredicatesTest, PouringIntoABowlAlreadyOnTheStoveCooksByThePour) {
  const Domain domain = test::KitchenDomain();
  const int n = 200;
  const Eigen::Isometry3d over = PoseAt(0.12, 0.45, 0.15);
  const Eigen::Isometry3d tilted = PoseAt(0.12, 0.45, 0.15, 2.1);
  const ObjectTrack can = test::TrackFromKeyframes(
      test::kSoupCan, n, {{10, PoseAt(0.7, 0.65)}, {30, over}, {40, tilted}, {50, tilted}, {60, over}, {80, PoseAt(0.7, 0.65)}});
  const ObjectTrack bowl = test::TrackFromKeyframes(test::kBowl, n, {{0, PoseAt(0.12, 0.45)}});
  const std::vector<Segment> segments = {test::MakeSegment(test::kSoupCan, 10, 80)};
  const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(n, {can, bowl}), segments);
  EXPECT_EQ(SegmentTaskPredicates(domain, segments, timeline, 0),
            (std::vector<std::string>{"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)"}));
}

}  // namespace
}  // namespace motive
