// What an edit of segments changes (reasoning/segment_edits.h): which stored
// decisions go stale, where a segment now stands, whether its object moves.
#include "reasoning/segment_edits.h"

#include "reasoning/motion_predicate.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::CarryTrack;
using test::KitchenDomain;
using test::MakeSegment;
using test::PoseAt;
using test::TrackFromKeyframes;

/// The cracker box carried from the workspace to the storage over frames
/// 10–40; the soup can stands in the workspace all along.
struct EditScene {
  Domain domain = KitchenDomain();
  DemoTracks tracks;
  std::vector<Segment> segments = {MakeSegment(11, test::kCrackerBox, 10, 40),
                                   MakeSegment(12, test::kSoupCan, 50, 60)};

  EditScene() {
    tracks.fps = 30.0;
    tracks.num_frames = 80;
    tracks.tracks = {CarryTrack(test::kCrackerBox, 80, PoseAt(0.45, 0.15), PoseAt(0.6, 0.68), 10, 40),
                     TrackFromKeyframes(test::kSoupCan, 80, {{0, PoseAt(0.7, 0.2)}})};
  }

  /// The decisions a run would have stored for `segments` now (what
  /// StaleSegments recomputes), with the default parameters.
  PriorRun CurrentRun() const {
    const ReasoningParams params;
    const MotionGeometry geometry = MotionGeometry::Default(params.swept_hull_max_poses);
    const DemoEvidence evidence = PrepareDemo(domain, tracks, segments, params, geometry);
    PriorRun run;
    run.params = params;
    for (size_t i = 0; i < segments.size(); ++i) {
      const BlockingRelation blocking =
          FindBlocking(domain, *evidence.tracks, segments, evidence.swept_hulls, static_cast<int>(i), geometry);
      run.decisions.push_back({segments[i].id, evidence.task_predicates[i],
                               SortedSegmentIds(blocking.blocked, segments),
                               SortedSegmentIds(blocking.unblocks, segments)});
    }
    return run;
  }
};

TEST(SegmentEditsTest, IndexOfSegmentIsThePositionOrMinusOne) {
  const EditScene scene;
  EXPECT_EQ(IndexOfSegment(scene.segments, 11), 0);
  EXPECT_EQ(IndexOfSegment(scene.segments, 12), 1);
  EXPECT_EQ(IndexOfSegment(scene.segments, 99), -1);
  EXPECT_EQ(IndexOfSegment({}, 11), -1);
}

TEST(SegmentEditsTest, SortedSegmentIdsMapsIndicesAndSkipsThoseOutside) {
  const EditScene scene;
  EXPECT_EQ(SortedSegmentIds({1, 0, 5, -1}, scene.segments), (std::vector<int64_t>{11, 12}));
  EXPECT_TRUE(SortedSegmentIds({}, scene.segments).empty());
}

TEST(SegmentEditsTest, NothingIsStaleWhenTheEvidenceIsUnchanged) {
  const EditScene scene;
  const PriorRun run = scene.CurrentRun();
  ASSERT_EQ(run.decisions[0].task_predicates, std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_TRUE(StaleSegments(scene.domain, scene.tracks, scene.segments, {run}, {}).empty());
}

TEST(SegmentEditsTest, ChangedSegmentsAndThoseWhoseEvidenceChangedAreStale) {
  const EditScene scene;
  PriorRun run = scene.CurrentRun();
  // The changed segment itself.
  EXPECT_EQ(StaleSegments(scene.domain, scene.tracks, scene.segments, {run}, {12}), (std::vector<int64_t>{12}));
  // A decision whose stored blocked set names a changed segment.
  PriorRun blocked = run;
  blocked.decisions[0].blocked_ids = {12};
  EXPECT_EQ(StaleSegments(scene.domain, scene.tracks, scene.segments, {blocked}, {12}),
            (std::vector<int64_t>{11, 12}));
  // A decision whose task predicates no longer match what the segments give.
  PriorRun other_predicates = run;
  other_predicates.decisions[0].task_predicates = {"in_workspace(cracker_box)"};
  EXPECT_EQ(StaleSegments(scene.domain, scene.tracks, scene.segments, {other_predicates}, {}),
            (std::vector<int64_t>{11}));
  // A decision whose segment is unchanged but whose predicates change with
  // the others: split at frame 9, the carry is a new segment's, and the first
  // part achieves nothing.
  const std::vector<Segment> split = {MakeSegment(11, test::kCrackerBox, 0, 8),
                                      MakeSegment(13, test::kCrackerBox, 10, 40), scene.segments[1]};
  EXPECT_EQ(StaleSegments(scene.domain, scene.tracks, split, {run}, {13}), (std::vector<int64_t>{11}));
}

TEST(SegmentEditsTest, DecisionsOfDeletedSegmentsAreSkipped) {
  const EditScene scene;
  const PriorRun run = scene.CurrentRun();
  const std::vector<Segment> without_can = {scene.segments[0]};
  EXPECT_TRUE(StaleSegments(scene.domain, scene.tracks, without_can, {run}, {12}).empty());
}

TEST(SegmentEditsTest, StillObjectWarningNamesTheObjectAndTheFrames) {
  const EditScene scene;
  EXPECT_FALSE(StillObjectWarning(scene.domain, scene.tracks, scene.segments[0]).has_value());
  const auto still = StillObjectWarning(scene.domain, scene.tracks, scene.segments[1]);
  ASSERT_TRUE(still.has_value());
  EXPECT_NE(still->find("tomato_soup_can does not move over frames 50–60"), std::string::npos) << *still;
  const auto absent = StillObjectWarning(scene.domain, scene.tracks, MakeSegment(13, test::kSugarBox, 0, 10));
  ASSERT_TRUE(absent.has_value());
  EXPECT_EQ(*absent, "sugar_box has no poses in this demo");
}

}  // namespace
}  // namespace motive
