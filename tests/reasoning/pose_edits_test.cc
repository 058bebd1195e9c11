// What a correction of poses by hand changes (reasoning/pose_edits.h): the
// frames each decision reads, which decisions a change makes stale (only
// those), the interpolation's anchors and poses, and roll-pitch-yaw.
#include "reasoning/pose_edits.h"

#include "reasoning/motion_predicate.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

#include <set>

namespace motive {
namespace {

using test::KitchenDomain;
using test::MakeSegment;
using test::PoseAt;
using test::TrackFromKeyframes;

/// Over 100 frames: the cracker box moves in the workspace over frames
/// 10–25 (segment 21), then to the storage over 60–70 (segment 23); the soup
/// can moves over 40–50 (segment 22). The box's rests: 0–9, 26–59, 71–99.
struct Scene {
  Domain domain = KitchenDomain();
  DemoTracks tracks;
  std::vector<Segment> segments = {MakeSegment(21, test::kCrackerBox, 10, 25),
                                   MakeSegment(22, test::kSoupCan, 40, 50),
                                   MakeSegment(23, test::kCrackerBox, 60, 70)};

  Scene() {
    tracks.fps = 30.0;
    tracks.num_frames = 100;
    tracks.tracks = {TrackFromKeyframes(test::kCrackerBox, 100,
                                        {{10, PoseAt(0.30, 0.15)}, {25, PoseAt(0.45, 0.15)}, {60, PoseAt(0.45, 0.15)},
                                         {70, PoseAt(0.60, 0.68)}}),
                     TrackFromKeyframes(test::kSoupCan, 100, {{40, PoseAt(0.70, 0.20)}, {50, PoseAt(0.75, 0.30)}})};
  }

  /// The decisions a run would have stored (the evidence StaleSegments
  /// recomputes), with the default parameters; of the segments at `indices` only when given.
  PriorRun Run(std::vector<int> indices = {}) const {
    if (indices.empty())
      for (size_t i = 0; i < segments.size(); ++i) indices.push_back(static_cast<int>(i));
    const ReasoningParams params;
    const MotionGeometry geometry = MotionGeometry::Default(params.swept_hull_max_poses);
    const DemoEvidence evidence = PrepareDemo(domain, tracks, segments, params, geometry);
    PriorRun run;
    run.params = params;
    for (int i : indices) {
      const BlockingRelation blocking = FindBlocking(domain, *evidence.tracks, segments, evidence.swept_hulls, i, geometry);
      run.decisions.push_back({segments[static_cast<size_t>(i)].id, evidence.task_predicates[static_cast<size_t>(i)],
                               SortedSegmentIds(blocking.blocked, segments),
                               SortedSegmentIds(blocking.unblocks, segments)});
    }
    return run;
  }

  /// The tracks with the box shifted by `dx` metres over frames [first, last].
  DemoTracks BoxShifted(int first, int last, double dx) const {
    DemoTracks shifted = tracks;
    for (int f = first; f <= last; ++f)
      shifted.Find(test::kCrackerBox)->samples[static_cast<size_t>(f)].X_WO.translation().x() += dx;
    return shifted;
  }
};

std::set<std::tuple<int, int, int>> AsSet(const std::vector<PoseFrames>& ranges) {
  std::set<std::tuple<int, int, int>> set;
  for (const PoseFrames& r : ranges) set.emplace(r.obj_id, r.first_frame, r.last_frame);
  return set;
}

TEST(PoseEditsTest, ADecisionReadsItsObjectsRestsTheObstaclesRestAndTheLaterHulls) {
  const Scene scene;
  // The can's segment (40–50), smoothing window 7: the can itself over
  // 33–57 and its rests either side (all of it); the box at frame 40, in its
  // rest 26–59; the box's later segment 60–70 over 53–77, with the rests it
  // touches (26–59 and 71–99).
  EXPECT_EQ(AsSet(DecisionPoseDependencies(scene.tracks, scene.segments, 1, 7)),
            (std::set<std::tuple<int, int, int>>{{test::kCrackerBox, 26, 99}, {test::kSoupCan, 0, 99}}));
  // The box's first segment (10–25): the box over 3–32 and its rests 0–9 and
  // 26–59; the can at frame 10 in its rest 0–39, and the can's later
  // segment 40–50 over 33–57 with its rests (all of it). The box's own later
  // segment is not a hull it is tested against.
  EXPECT_EQ(AsSet(DecisionPoseDependencies(scene.tracks, scene.segments, 0, 7)),
            (std::set<std::tuple<int, int, int>>{{test::kCrackerBox, 0, 59}, {test::kSoupCan, 0, 99}}));
  // The box's last segment (60–70) without smoothing: s and q still read 5
  // frames either side (55–75), so both rests around it; the can at frame 60,
  // in its rest 51–99; no later segment.
  EXPECT_EQ(AsSet(DecisionPoseDependencies(scene.tracks, scene.segments, 2, 0)),
            (std::set<std::tuple<int, int, int>>{{test::kCrackerBox, 26, 99}, {test::kSoupCan, 51, 99}}));
  EXPECT_TRUE(DecisionPoseDependencies(scene.tracks, scene.segments, 3, 7).empty());
}

TEST(PoseEditsTest, AnObstacleWithoutAPoseAtTheStartFrameIsReadUpToItsNearestKnownPoses) {
  Scene scene;
  // The can moves over 5–95 (no rest around frame 40), and is lost over 38–44.
  scene.segments[1] = MakeSegment(22, test::kSoupCan, 5, 95);
  for (int f = 38; f <= 44; ++f) scene.tracks.Find(test::kSoupCan)->samples[static_cast<size_t>(f)] = PoseSample{};
  const Segment box = MakeSegment(24, test::kCrackerBox, 40, 45);
  const std::vector<Segment> segments = {scene.segments[1], box};
  const auto ranges = AsSet(DecisionPoseDependencies(scene.tracks, segments, 1, 7));
  EXPECT_TRUE(ranges.count({test::kSoupCan, 37, 45})) << "the can is read from frame 37 to 45";
}

TEST(PoseEditsTest, AChangeInsideADependencyMarksExactlyTheDecisionsThatReadIt) {
  const Scene scene;
  const PriorRun run = scene.Run();
  ASSERT_TRUE(PoseEditStaleSegments(scene.domain, scene.tracks, scene.tracks, scene.segments, {run}, {}).empty());
  // The box's last rest (80–90) is read by its own last segment (s, q) and,
  // through the box's swept hull, by the can's; not by the box's first.
  const DemoTracks after = scene.BoxShifted(80, 90, 0.01);
  EXPECT_EQ(PoseEditStaleSegments(scene.domain, scene.tracks, after, scene.segments, {run},
                                  {{test::kCrackerBox, 80, 90}}),
            (std::vector<int64_t>{22, 23}));
  // In the middle of the box's first motion (frame 17, in no rest): its own
  // segment only; the can's reads the box from frame 26 on.
  const DemoTracks moved = scene.BoxShifted(17, 17, 0.02);
  EXPECT_EQ(PoseEditStaleSegments(scene.domain, scene.tracks, moved, scene.segments, {run},
                                  {{test::kCrackerBox, 17, 17}}),
            (std::vector<int64_t>{21}));
}

TEST(PoseEditsTest, AChangeOutsideEveryDependencyMarksNothing) {
  const Scene scene;
  // A run that decided only the box's first segment: the box's last rest is
  // not among what it read.
  const PriorRun first_only = scene.Run({0});
  const DemoTracks after = scene.BoxShifted(80, 90, 0.01);
  EXPECT_TRUE(PoseEditStaleSegments(scene.domain, scene.tracks, after, scene.segments, {first_only},
                                    {{test::kCrackerBox, 80, 90}})
                  .empty());
  // Nor does a change of another demo's object (no track here) reach it.
  EXPECT_TRUE(PoseEditStaleSegments(scene.domain, scene.tracks, scene.tracks, scene.segments, {first_only},
                                    {{test::kBowl, 0, 99}})
                  .empty());
}

TEST(PoseEditsTest, AChangeOfEvidenceOutsideTheWindowsIsStaleToo) {
  const Scene scene;
  PriorRun run = scene.Run({0});
  // Stored evidence that no longer matches what the poses give now.
  run.decisions[0].task_predicates = {"in_storage(cracker_box)"};
  EXPECT_EQ(PoseEditStaleSegments(scene.domain, scene.tracks, scene.tracks, scene.segments, {run}, {}),
            (std::vector<int64_t>{21}));
}

TEST(PoseEditsTest, InterpolationAnchorsAreTheNearestObservedPosesOutsideTheRange) {
  Scene scene;
  ObjectTrack& box = *scene.tracks.Find(test::kCrackerBox);
  box.samples[19].status = PoseStatus::kInterpolated;  // not an anchor
  box.samples[31] = PoseSample{};
  InterpolationAnchors anchors = FindInterpolationAnchors(box, 20, 30);
  EXPECT_EQ(anchors.before, 18);
  EXPECT_EQ(anchors.after, 32);
  anchors = FindInterpolationAnchors(box, 0, 10);
  EXPECT_FALSE(anchors.before.has_value());
  EXPECT_EQ(anchors.after, 11);
  anchors = FindInterpolationAnchors(box, 90, 99);
  EXPECT_EQ(anchors.before, 89);
  EXPECT_FALSE(anchors.after.has_value());

  box.samples[18].X_WO = PoseAt(0.30, 0.10);
  box.samples[32].X_WO = PoseAt(0.44, 0.24, 0.0, M_PI / 2);
  const std::vector<PoseSample> samples = InterpolateFrames(box, 20, 30, 18, 32);
  ASSERT_EQ(samples.size(), 11u);
  const PoseSample& middle = samples[5];  // frame 25, halfway
  EXPECT_NEAR(middle.X_WO.translation().x(), 0.37, 1e-12);
  EXPECT_NEAR(middle.X_WO.translation().y(), 0.17, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(middle.X_WO.linear()).angle(), M_PI / 4, 1e-9);
  for (const PoseSample& s : samples) {
    EXPECT_EQ(s.status, PoseStatus::kInterpolated);
    EXPECT_TRUE(s.corrected);
    EXPECT_EQ(s.score, 0.0);
  }
}

TEST(PoseEditsTest, RollPitchYawIsExtrinsicXYZInDegrees) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE((RotationFromRpyDegrees(0, 0, 90) * x).isApprox(y, 1e-12));
  EXPECT_TRUE((RotationFromRpyDegrees(90, 0, 0) * y).isApprox(z, 1e-12));
  EXPECT_TRUE((RotationFromRpyDegrees(0, 90, 0) * z).isApprox(x, 1e-12));
  // Roll first about the fixed x, then yaw about the fixed z: y → z → z; x → x → y.
  const Eigen::Matrix3d R = RotationFromRpyDegrees(90, 0, 90);
  EXPECT_TRUE((R * y).isApprox(z, 1e-12));
  EXPECT_TRUE((R * x).isApprox(y, 1e-12));
  const Eigen::Vector3d rpy = RpyDegreesFromRotation(RotationFromRpyDegrees(10, -20, 30));
  EXPECT_TRUE(rpy.isApprox(Eigen::Vector3d(10, -20, 30), 1e-9)) << rpy.transpose();
}

TEST(PoseEditsTest, AWarningWhenASegmentsObjectNoLongerMoves) {
  const Scene scene;
  DemoTracks still = scene.tracks;
  ObjectTrack& box = *still.Find(test::kCrackerBox);
  for (int f = 0; f <= 40; ++f) box.samples[static_cast<size_t>(f)].X_WO = PoseAt(0.30, 0.15);
  const auto warnings =
      StillObjectWarnings(scene.domain, scene.tracks, still, scene.segments, {{test::kCrackerBox, 0, 40}});
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cracker_box does not move over frames 10–25"), std::string::npos) << warnings[0];
  EXPECT_TRUE(StillObjectWarnings(scene.domain, scene.tracks, scene.tracks, scene.segments,
                                  {{test::kCrackerBox, 0, 40}})
                  .empty());
}

}  // namespace
}  // namespace motive
