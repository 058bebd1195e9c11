#include "reasoning/segmentation.h"

#include "reasoning/tracks.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::PoseAt;

constexpr double kNoise = 0.003;        // tracker noise, m per frame
constexpr double kAngleNoise = 0.01;    // rad

// A cracker box carried to storage over [40, 100] and a bowl carried to the
// stove over [140, 200]; both at about 0.3 m/s.
DemoTracks TwoCarries(uint64_t seed) {
  const int n = 260;
  ObjectTrack box = test::CarryTrack(test::kCrackerBox, n, PoseAt(0.40, 0.40), PoseAt(0.40, 0.70), 40, 100);
  ObjectTrack bowl = test::CarryTrack(test::kBowl, n, PoseAt(0.60, 0.48), PoseAt(0.12, 0.48), 140, 200);
  test::AddNoise(box, kNoise, kAngleNoise, seed);
  test::AddNoise(bowl, kNoise, kAngleNoise, seed + 1);
  return test::Tracks(n, {box, bowl});
}

void ExpectSegment(const Segment& s, int obj_id, int start, int end, int tolerance) {
  EXPECT_EQ(s.obj_id, obj_id);
  EXPECT_NEAR(s.start_frame, start, tolerance);
  EXPECT_NEAR(s.end_frame, end, tolerance);
}

TEST(SegmentationTest, RecoversCarriesUnderTrackerNoise) {
  const Domain domain = test::KitchenDomain();
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const std::vector<Segment> segments = SegmentDemo(domain, TwoCarries(seed), SegmentationParams());
    ASSERT_EQ(segments.size(), 2u) << "seed " << seed;
    ExpectSegment(segments[0], test::kCrackerBox, 40, 100, 6);
    ExpectSegment(segments[1], test::kBowl, 140, 200, 6);
  }
}

TEST(SegmentationTest, StillObjectsUnderNoiseGiveNoSegment) {
  ObjectTrack box = test::TrackFromKeyframes(test::kCrackerBox, 600, {{0, PoseAt(0.4, 0.4)}});
  test::AddNoise(box, kNoise, kAngleNoise, 11);
  EXPECT_TRUE(SegmentDemo(test::KitchenDomain(), test::Tracks(600, {box}), SegmentationParams()).empty());
}

TEST(SegmentationTest, DropoutsNeitherStartNorSplitASegment) {
  DemoTracks tracks = TwoCarries(9);
  ObjectTrack& box = *tracks.Find(test::kCrackerBox);
  test::Drop(box, 10, 25);   // while resting
  test::Drop(box, 60, 80);   // mid-carry, longer than interpolation fills
  test::Drop(box, 120, 123);
  InterpolateShortGaps(tracks);
  const std::vector<Segment> segments = SegmentDemo(test::KitchenDomain(), tracks, SegmentationParams());
  ASSERT_EQ(segments.size(), 2u);
  ExpectSegment(segments[0], test::kCrackerBox, 40, 100, 6);
  ExpectSegment(segments[1], test::kBowl, 140, 200, 6);
}

TEST(SegmentationTest, AnObjectThatReappearsElsewhereWasMoved) {
  // Tracking lost for the whole carry: the segment spans the dropout.
  DemoTracks tracks = TwoCarries(3);
  test::Drop(*tracks.Find(test::kCrackerBox), 45, 98);
  const std::vector<Segment> segments = SegmentDemo(test::KitchenDomain(), tracks, SegmentationParams());
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].obj_id, test::kCrackerBox);
  EXPECT_LE(segments[0].start_frame, 45);
  EXPECT_GE(segments[0].end_frame, 99);
  EXPECT_LE(segments[0].end_frame, 106);
}

TEST(SegmentationTest, PouringPauseInTheAirDoesNotEndTheSegment) {
  // The can is carried over the bowl, tilted 120°, held still for a second
  // while tilted, turned back and carried back.
  const int n = 300;
  const Eigen::Isometry3d rest = PoseAt(0.70, 0.65);
  const Eigen::Isometry3d over = PoseAt(0.55, 0.25, 0.15);
  const Eigen::Isometry3d tilted = PoseAt(0.55, 0.25, 0.15, 2.1);
  ObjectTrack can = test::TrackFromKeyframes(
      test::kSoupCan, n,
      {{40, rest}, {80, over}, {100, tilted}, {130, tilted}, {150, over}, {190, rest}});
  test::AddNoise(can, kNoise, kAngleNoise, 5);
  const std::vector<Segment> segments =
      SegmentDemo(test::KitchenDomain(), test::Tracks(n, {can}), SegmentationParams());
  ASSERT_EQ(segments.size(), 1u);
  ExpectSegment(segments[0], test::kSoupCan, 40, 190, 6);
}

TEST(SegmentationTest, RotationWithoutTranslationCounts) {
  // Turned by 90° about z in place over 1.5 s: no translation at all.
  const int n = 200;
  ObjectTrack box = test::TrackFromKeyframes(
      test::kCrackerBox, n, {{60, PoseAt(0.4, 0.4)}, {105, PoseAt(0.4, 0.4, 0.0, 0.0, M_PI / 2)}});
  test::AddNoise(box, kNoise, kAngleNoise, 8);
  const std::vector<Segment> segments =
      SegmentDemo(test::KitchenDomain(), test::Tracks(n, {box}), SegmentationParams());
  ASSERT_EQ(segments.size(), 1u);
  ExpectSegment(segments[0], test::kCrackerBox, 60, 105, 8);
}

TEST(SegmentationTest, OverlappingManipulationsOfTwoObjectsStayApartAndSorted) {
  const int n = 200;
  ObjectTrack box = test::CarryTrack(test::kCrackerBox, n, PoseAt(0.4, 0.4), PoseAt(0.4, 0.7), 50, 110);
  ObjectTrack can = test::CarryTrack(test::kSoupCan, n, PoseAt(0.8, 0.1), PoseAt(0.6, 0.1), 30, 90);
  test::AddNoise(box, kNoise, kAngleNoise, 1);
  test::AddNoise(can, kNoise, kAngleNoise, 2);
  const std::vector<Segment> segments =
      SegmentDemo(test::KitchenDomain(), test::Tracks(n, {box, can}), SegmentationParams());
  ASSERT_EQ(segments.size(), 2u);
  ExpectSegment(segments[0], test::kSoupCan, 30, 90, 6);
  ExpectSegment(segments[1], test::kCrackerBox, 50, 110, 6);
}

TEST(SegmentationTest, ThresholdsAreParameters) {
  SegmentationParams params;
  params.Set("seg_min_segment_frames", 500);  // longer than any carry
  EXPECT_TRUE(SegmentDemo(test::KitchenDomain(), TwoCarries(1), params).empty());
  EXPECT_THROW(params.Set("seg_speed_enter", -1), std::invalid_argument);
}

}  // namespace
}  // namespace motive
