// Real tracker output on hand-built tracks: symmetric objects reported with
// arbitrary rotations about their axis, gross outliers, noise measured at
// rest, noisy rest poses near a region's edge, and the uncertainty a
// decision inherits from the noise.
#include "reasoning/atoms.h"
#include "reasoning/inverse_planning.h"
#include "reasoning/predicates.h"
#include "reasoning/reason_demo.h"
#include "reasoning/rest_poses.h"
#include "reasoning/segmentation.h"
#include "reasoning/symmetry.h"
#include "reasoning/track_filter.h"
#include "reasoning/tracks.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

#include <random>

namespace motive {
namespace {

using test::PoseAt;

ObjectSymmetries AboutZ() {
  ObjectSymmetries s;
  s.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  return s;
}

// The kitchen with the can and the bowl declared symmetric about their z
// axes, as BOP declares cylinders and bowls.
Domain SymmetricKitchen() {
  Domain domain = test::KitchenDomain();
  for (ObjectModel& o : domain.objects)
    if (o.obj_id == test::kSoupCan || o.obj_id == test::kBowl) o.symmetries = AboutZ();
  return domain;
}

// Every known sample turned about its own z axis by a uniform random angle,
// as a pose estimator legitimately reports a symmetric object.
void Spin(ObjectTrack& track, uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (PoseSample& s : track.samples)
    if (s.known()) s.X_WO.linear() = s.X_WO.linear() * Eigen::AngleAxisd(angle(generator), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(SymmetryTest, ATwistAboutTheAxisIsNoRotationAndATiltIs) {
  const ObjectSymmetries z = AboutZ();
  const Eigen::Matrix3d R = PoseAt(0, 0, 0, 0.3, 0.7).linear();
  const Eigen::Matrix3d twisted = R * Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(SymmetricRotationAngle(z, R, twisted), 0.0, 1e-9);
  EXPECT_NEAR(SymmetricRotationAngle({}, R, twisted), 2.5, 1e-9);
  const Eigen::Matrix3d tilted = R * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(SymmetricRotationAngle(z, R, tilted * Eigen::AngleAxisd(-1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix()),
              0.4, 1e-9);
  // The canonical pose depends on the axis alone; the axis point stays put.
  Eigen::Isometry3d X_a = PoseAt(0.5, 0.2, 0.1, 0.3, 0.7), X_b = X_a;
  X_b.linear() = twisted;
  const Eigen::Isometry3d C_a = CanonicalPose(z, X_a), C_b = CanonicalPose(z, X_b);
  EXPECT_TRUE(C_a.isApprox(C_b, 1e-9));
  EXPECT_TRUE((C_a.linear() * Eigen::Vector3d::UnitZ()).isApprox(X_a.linear() * Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(C_a.translation().isApprox(X_a.translation(), 1e-12));
  EXPECT_TRUE(UprightDirection(z, X_b).isApprox(UprightDirection(z, X_a), 1e-9));
}

TEST(SymmetryTest, AnAxisOffTheOriginKeepsItsPointAndDiscreteMembersFollowTheTrack) {
  ObjectSymmetries off;
  off.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.02, 0.0, 0.0)});
  Eigen::Isometry3d X = PoseAt(0.5, 0.3);
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.translation() = Eigen::Vector3d(0.02, 0.0, 0.0);
  S.rotate(Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitZ()));
  S.translate(Eigen::Vector3d(-0.02, 0.0, 0.0));  // a turn about the axis through the offset
  EXPECT_TRUE(CanonicalPose(off, X).isApprox(CanonicalPose(off, X * S), 1e-9));

  // A box that looks the same after a half turn about z: a track whose
  // reports flip between the two members comes out as one.
  ObjectSymmetries half_turn;
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.discrete.push_back(flip);
  ObjectTrack track = test::TrackFromKeyframes(test::kCrackerBox, 40, {{0, PoseAt(0.5, 0.3, 0, 0, 0.2)}, {39, PoseAt(0.5, 0.3, 0, 0, 0.6)}});
  for (int f = 1; f < 40; f += 3) track.samples[static_cast<size_t>(f)].X_WO = track.samples[static_cast<size_t>(f)].X_WO * flip;
  EXPECT_GT(CanonicalizeTrack(half_turn, track), 0);
  for (int f = 1; f < 40; ++f)
    EXPECT_LT(SymmetricRotationAngle({}, track.samples[static_cast<size_t>(f - 1)].X_WO.linear(),
                                     track.samples[static_cast<size_t>(f)].X_WO.linear()),
              0.05)
        << "frame " << f;
}

TEST(TrackFilterTest, AnOutlierBurstIsRejectedAndKeptAsData) {
  const Domain domain = test::KitchenDomain();
  ObjectTrack box = test::CarryTrack(test::kCrackerBox, 240, PoseAt(0.40, 0.40), PoseAt(0.40, 0.70), 80, 140);
  test::AddNoise(box, 0.003, 0.01, 5);
  const Eigen::Vector3d jump(0.12, -0.08, 0.05);
  const std::vector<int> burst = {30, 31, 32, 110};  // at rest, and mid-carry
  for (int f : burst) box.samples[static_cast<size_t>(f)].X_WO.translation() += jump;
  box.samples[200].X_WO.translation().z() = -0.2;  // under the table
  // A tracker locked onto the wrong thing for a third of a second, at rest.
  for (int f = 170; f < 180; ++f) box.samples[static_cast<size_t>(f)].X_WO.translation() += Eigen::Vector3d(-0.1, -0.1, 0);
  const Eigen::Isometry3d reported = box.samples[31].X_WO;
  DemoTracks tracks = test::Tracks(240, {box});
  const auto summaries = FilterTracks(domain, tracks, TrackFilterParams());
  ASSERT_EQ(summaries.size(), 1u);
  const ObjectTrack& filtered = tracks.tracks[0];
  std::vector<int> rejected;
  for (const RejectedPose& r : filtered.rejected) {
    rejected.push_back(r.frame);
    EXPECT_FALSE(r.reason.empty());
    EXPECT_FALSE(filtered.samples[static_cast<size_t>(r.frame)].known());
  }
  EXPECT_EQ(rejected, (std::vector<int>{30, 31, 32, 110, 170, 171, 172, 173, 174, 175, 176, 177, 178, 179, 200}));
  EXPECT_EQ(summaries[0].rejected, 15);
  EXPECT_TRUE(filtered.rejected[1].X_WO.isApprox(reported));
  EXPECT_NE(filtered.rejected.back().reason.find("under the table"), std::string::npos);
  // The gaps are then interpolated over like dropouts.
  EXPECT_EQ(InterpolateShortGaps(tracks), 15);
  EXPECT_NEAR((tracks.tracks[0].samples[31].X_WO.translation() - PoseAt(0.40, 0.40).translation()).norm(), 0.0, 0.01);
}

TEST(TrackFilterTest, FastCarriesAndNoiseAreNotOutliers) {
  const Domain domain = test::KitchenDomain();
  for (double noise : {0.0, 0.003, 0.015}) {
    // 0.6 m in 30 frames: about 1 m/s at the peak.
    ObjectTrack box = test::CarryTrack(test::kCrackerBox, 200, PoseAt(0.35, 0.10), PoseAt(0.85, 0.70), 60, 90, 0.15);
    if (noise > 0) test::AddNoise(box, noise, noise * 3.0, 17);
    DemoTracks tracks = test::Tracks(200, {box});
    FilterTracks(domain, tracks, TrackFilterParams());
    EXPECT_TRUE(tracks.tracks[0].rejected.empty()) << noise << " m: " << tracks.tracks[0].rejected.size() << " rejected, first "
                                                   << tracks.tracks[0].rejected.front().reason;
  }
}

TEST(TrackFilterTest, NoiseIsMeasuredAtRestAndTheCarryDoesNotCount) {
  for (double sigma : {0.002, 0.010, 0.015}) {
    ObjectTrack box = test::CarryTrack(test::kCrackerBox, 400, PoseAt(0.40, 0.40), PoseAt(0.40, 0.70), 150, 210);
    test::AddNoise(box, sigma, 0.0, 23);
    const TrackNoise noise = EstimateTrackNoise(box, 30.0);
    ASSERT_TRUE(noise.measured);
    EXPECT_NEAR(noise.position_sigma, sigma, 0.2 * sigma) << sigma;
    EXPECT_LE(noise.rest_frames, 400 - 40);
    for (int f = 165; f < 195; ++f) EXPECT_FALSE(noise.at_rest[static_cast<size_t>(f)]) << f;
  }
  ObjectTrack exact = test::TrackFromKeyframes(test::kCrackerBox, 100, {{0, PoseAt(0.4, 0.4)}});
  const TrackNoise none = EstimateTrackNoise(exact, 30.0);
  EXPECT_TRUE(none.measured);
  EXPECT_EQ(none.position_sigma, 0.0);
}

TEST(TrackerSegmentationTest, ASymmetricSpinInPlaceIsNoMotion) {
  const Domain domain = SymmetricKitchen();
  ObjectTrack can = test::TrackFromKeyframes(test::kSoupCan, 300, {{0, PoseAt(0.6, 0.2)}});
  test::AddNoise(can, 0.002, 0.01, 3);
  Spin(can, 4);
  DemoTracks tracks = test::Tracks(300, {can});
  EXPECT_TRUE(SegmentDemo(domain, tracks, SegmentationParams()).empty());
  // The symmetry alone is what makes it so: with fixed thresholds (no noise
  // adaptation, which would also learn the spin as noise), the declared
  // symmetry keeps the can still and without it the reports read as turns.
  SegmentationParams fixed;
  fixed.adapt_to_noise = false;
  EXPECT_TRUE(SegmentDemo(domain, tracks, fixed).empty());
  EXPECT_FALSE(SegmentDemo(test::KitchenDomain(), tracks, fixed).empty());
  // Filtering brings the rotations to one member and rejects none.
  FilterTracks(domain, tracks, TrackFilterParams());
  EXPECT_TRUE(tracks.tracks[0].rejected.empty());
  EXPECT_TRUE(SegmentDemo(domain, tracks, SegmentationParams()).empty());
}

TEST(TrackerSegmentationTest, AResting15MillimetreTrackGetsNoSegmentAndACarryIsStillFound) {
  const Domain domain = test::KitchenDomain();
  for (uint64_t seed : {1u, 2u, 3u}) {
    ObjectTrack still = test::TrackFromKeyframes(test::kSugarBox, 600, {{0, PoseAt(0.6, 0.65)}});
    test::AddNoise(still, 0.015, 0.05, seed);
    ObjectTrack box = test::CarryTrack(test::kCrackerBox, 600, PoseAt(0.40, 0.40), PoseAt(0.40, 0.70), 200, 260);
    test::AddNoise(box, 0.015, 0.05, seed + 10);
    const std::vector<Segment> segments = SegmentDemo(domain, test::Tracks(600, {still, box}), SegmentationParams());
    ASSERT_EQ(segments.size(), 1u) << "seed " << seed;
    EXPECT_EQ(segments[0].obj_id, test::kCrackerBox);
    EXPECT_NEAR(segments[0].start_frame, 200, 15);
    EXPECT_NEAR(segments[0].end_frame, 260, 15);
  }
}

TEST(TrackerPredicatesTest, ASymmetricCanTiltedPast90DegreesOverTheBowlIsAPour) {
  const Domain domain = SymmetricKitchen();
  for (double tilt : {2.1, 1.2}) {
    test::CookingScene scene = test::Cooking(90);
    ObjectTrack& can = *scene.tracks.Find(test::kSoupCan);
    // The can's reported rotation is arbitrary about its axis at every frame.
    for (int f = 0; f < scene.tracks.num_frames; ++f) {
      Eigen::Isometry3d& X = can.samples[static_cast<size_t>(f)].X_WO;
      if (X.linear().col(2).z() < 0.99) {
        // Re-tilt to `tilt` about x, keeping position.
        const double actual = std::acos(std::clamp(X.linear().col(2).z(), -1.0, 1.0));
        X.linear() = Eigen::AngleAxisd(actual / 2.1 * tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
      }
    }
    Spin(can, 9);
    const PredicateTimeline timeline = EvaluatePredicates(domain, scene.tracks, scene.segments);
    const bool poured = SetContains(timeline.At(scene.tracks.num_frames - 1), "in(tomato_soup_can,bowl)");
    EXPECT_EQ(poured, tilt > M_PI / 2) << "tilt " << tilt;
  }
  // The spin turns the can's z axis only with the axis itself: without the
  // declared symmetry, a spin about x would have "tilted" it; here, about z, not.
  EXPECT_TRUE(IsPouringPose(domain.objects[3], PoseAt(0.5, 0.2), PoseAt(0.5, 0.2, 0.15, 2.0), AboutZ()));
  EXPECT_FALSE(IsPouringPose(domain.objects[3], PoseAt(0.5, 0.2), PoseAt(0.5, 0.2, 0.15, 1.4, 2.0), AboutZ()));
}

TEST(TrackerPredicatesTest, AFrameOrTwoInAPouringPoseIsNoPourAndThreeAre) {
  const Domain domain = test::KitchenDomain();
  for (int frames : {1, 2, 3}) {
    ObjectTrack can = test::TrackFromKeyframes(test::kSoupCan, 120, {{0, PoseAt(0.7, 0.65)}});
    ObjectTrack bowl = test::TrackFromKeyframes(test::kBowl, 120, {{0, PoseAt(0.5, 0.2)}});
    for (int f = 60; f < 60 + frames; ++f) can.samples[static_cast<size_t>(f)].X_WO = PoseAt(0.5, 0.2, 0.15, 2.1);
    const std::vector<Segment> segments = {test::MakeSegment(test::kSoupCan, 50, 70)};
    const PredicateTimeline timeline = EvaluatePredicates(domain, test::Tracks(120, {can, bowl}), segments);
    EXPECT_EQ(SetContains(timeline.At(119), "in(tomato_soup_can,bowl)"), frames >= kMinPouringFrames) << frames;
    if (frames >= kMinPouringFrames) {
      ASSERT_EQ(timeline.onsets.size(), 1u);
      EXPECT_EQ(timeline.onsets[0].frame, 60);
      EXPECT_TRUE(SetContains(timeline.At(60), "in(tomato_soup_can,bowl)"));
    }
  }
}

TEST(TrackerPredicatesTest, ANoisyRestNearARegionEdgeGivesTheAtomOfItsRobustPose) {
  const Domain domain = test::KitchenDomain();
  // The box rests 4 mm inside storage (which starts at y = 0.55) after its
  // carry; 10 mm of noise puts half the frames outside.
  for (uint64_t seed : {1u, 2u, 3u, 4u}) {
    ObjectTrack box = test::CarryTrack(test::kCrackerBox, 300, PoseAt(0.40, 0.20), PoseAt(0.40, 0.554), 40, 100);
    test::AddNoise(box, 0.010, 0.02, seed);
    const DemoTracks tracks = test::Tracks(300, {box});
    const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 40, 100)};
    int outside = 0;
    for (int f = 101; f < 300; ++f) outside += box.samples[static_cast<size_t>(f)].X_WO.translation().y() < 0.55 ? 1 : 0;
    ASSERT_GT(outside, 50) << "the test needs frames on both sides";
    const PredicateTimeline timeline = EvaluatePredicates(domain, tracks, segments);
    for (int f = 101; f < 300; ++f)
      ASSERT_TRUE(SetContains(timeline.At(f), "in_storage(cracker_box)")) << "seed " << seed << " frame " << f;
    EXPECT_EQ(SegmentTaskPredicates(domain, segments, timeline, 0), std::vector<std::string>{"in_storage(cracker_box)"});
    // The robust pose is within a few millimetres of the truth.
    Eigen::Isometry3d X;
    ASSERT_TRUE(RobustRestPose(box, 101, 299, {}, &X));
    EXPECT_NEAR(X.translation().y(), 0.554, 0.003);
  }
}

TEST(UncertaintyTest, ADecisionTheNoiseCouldFlipIsUncertainAndAClearOneIsNot) {
  DemoInfo info;
  info.id = "000001";
  ReasoningParams params;
  int calls = 0;
  const CostOracle oracle = test::ExactCostOracle{&calls};
  // Figure 1's hard case, clean: the margin stands.
  const test::FigureOneScene clean = test::FigureOneTask(0.0005, 3);
  const DemoReasoning sure = ReasonDemo(test::KitchenDomain(), info, clean.tracks, clean.segments, params, 1, oracle,
                                        test::AxisAlignedGeometry());
  ASSERT_EQ(sure.decisions.size(), 2u);
  EXPECT_FALSE(sure.decisions[0].uncertain) << sure.decisions[0].uncertainty;
  EXPECT_NE(sure.decisions[0].uncertainty.find("cannot flip"), std::string::npos);
  // The same box put down 3 mm inside storage under 10 mm of noise: the
  // atom's edge lies within the noise of q.
  test::FigureOneScene edge = test::FigureOne({0.40, 0.40}, {0.40, 0.553}, 0.010, 5);
  const DemoReasoning unsure = ReasonDemo(test::KitchenDomain(), info, edge.tracks, edge.segments, params, 1, oracle,
                                          test::AxisAlignedGeometry());
  ASSERT_EQ(unsure.decisions.size(), 2u);
  EXPECT_TRUE(unsure.decisions[0].uncertain) << unsure.decisions[0].uncertainty;
  EXPECT_NE(unsure.decisions[0].uncertainty.find("edge of storage"), std::string::npos) << unsure.decisions[0].uncertainty;
}

}  // namespace
}  // namespace motive
