#include "reasoning/tracks.h"

#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

TEST(TracksTest, InterpolatesAShortGapWithSlerpAndLinearTranslation) {
  ObjectTrack track;
  track.samples.resize(3);
  track.samples[0].X_WO = test::PoseAt(0.0, 0.0, 0.0, 0.0, 0.0);
  track.samples[0].status = PoseStatus::kObserved;
  track.samples[2].X_WO = test::PoseAt(0.2, 0.4, 0.0, 0.0, M_PI / 2);
  track.samples[2].status = PoseStatus::kObserved;
  EXPECT_EQ(InterpolateShortGaps(track, 10), 1);
  const PoseSample& middle = track.samples[1];
  EXPECT_EQ(middle.status, PoseStatus::kInterpolated);
  EXPECT_TRUE(middle.X_WO.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.0), 1e-12));
  const Eigen::AngleAxisd rotation(middle.X_WO.rotation());
  EXPECT_NEAR(rotation.angle(), M_PI / 4, 1e-9);
  EXPECT_NEAR(std::abs(rotation.axis().z()), 1.0, 1e-9);
  EXPECT_EQ(track.samples[0].status, PoseStatus::kObserved);
}

TEST(TracksTest, LongLeadingAndTrailingGapsStayMissing) {
  ObjectTrack track = test::TrackFromKeyframes(1, 60, {{0, test::PoseAt(0.1, 0.1)}});
  test::Drop(track, 0, 2);    // leading
  test::Drop(track, 10, 19);  // 10 frames: filled
  test::Drop(track, 30, 40);  // 11 frames: too long
  test::Drop(track, 55, 59);  // trailing
  EXPECT_NEAR(MissingFraction(track), (3 + 10 + 11 + 5) / 60.0, 1e-12);
  EXPECT_EQ(InterpolateShortGaps(track, 10), 10);
  for (int f : {0, 2, 30, 40, 55, 59}) EXPECT_FALSE(track.samples[f].known()) << f;
  for (int f : {10, 19}) EXPECT_EQ(track.samples[f].status, PoseStatus::kInterpolated) << f;
  EXPECT_NEAR(MissingFraction(track), (3 + 11 + 5) / 60.0, 1e-12);
  DemoTracks demo = test::Tracks(60, {track, test::TrackFromKeyframes(2, 60, {{0, test::PoseAt(0, 0)}})});
  EXPECT_NEAR(MissingFraction(demo), 19.0 / 120.0, 1e-12);
}

TEST(TracksTest, SmoothingRecoversSpeedAndPathLengthUnderTrackerNoise) {
  // 0.3 m/s along x for 2 s, with 3 mm per-frame noise at 30 fps.
  ObjectTrack track = test::TrackFromKeyframes(1, 60, {{0, test::PoseAt(0.0, 0.0)}});
  for (int f = 0; f < 60; ++f) track.samples[f].X_WO.translation().x() = 0.3 * f / 30.0;
  test::AddNoise(track, 0.003, 0.0, 7);
  test::Drop(track, 25, 28);
  const SmoothedTrack smoothed = SmoothTrack(track, 30.0, 7);
  for (int f = 10; f < 50; ++f) {
    ASSERT_TRUE(smoothed.velocity_known[f]);
    EXPECT_NEAR(smoothed.velocity[f].x(), 0.3, 0.03) << f;
    EXPECT_NEAR(smoothed.velocity[f].y(), 0.0, 0.03) << f;
  }
  const double true_length = 0.3 * 59 / 30.0;
  const double smoothed_error = std::abs(SmoothedPathLength(smoothed, 0, 59, true) - true_length);
  EXPECT_LT(smoothed_error, 0.03 * true_length);
  // Raw noisy samples measure a longer path: smoothing matters for C(ξ).
  const SmoothedTrack raw = SmoothTrack(track, 30.0, 0);
  EXPECT_GT(SmoothedPathLength(raw, 0, 59, true) - true_length, 3 * smoothed_error);
}

TEST(TracksTest, NearestKnownSampleSkipsDropouts) {
  ObjectTrack track = test::TrackFromKeyframes(1, 10, {{0, test::PoseAt(0, 0)}, {9, test::PoseAt(0.9, 0)}});
  test::Drop(track, 3, 6);
  EXPECT_EQ(NearestKnownSample(track, 4), &track.samples[2]);
  EXPECT_EQ(NearestKnownSample(track, 6), &track.samples[7]);
  test::Drop(track, 0, 9);
  EXPECT_EQ(NearestKnownSample(track, 4), nullptr);
}

}  // namespace
}  // namespace motive
