// Poses back to BOP: what the export writes, the bundle reader reads back as
// the same world poses (within 1e-6 m), for a static and a moving camera,
// with interpolated poses included or left out.
#include "exporters/bop_export.h"

#include "exporters/bundle_reader.h"

#include "common/three_objects.h"

#include <gtest/gtest.h>

#include <random>

namespace motive {
namespace {

using testing::ThreeObjects;

Eigen::Isometry3d RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.6 + 0.5 * unit(rng), 0.4 + 0.4 * unit(rng), 0.1 + 0.1 * unit(rng));
  return X;
}

CameraFrame Camera(std::mt19937_64& rng) {
  CameraFrame camera;
  camera.K << 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0;
  // Looking down at the table from about a metre and a half away.
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::AngleAxisd(M_PI * 0.8, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                  Eigen::AngleAxisd(0.1 * std::uniform_real_distribution<double>(-1, 1)(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(0.6, -0.6, 1.2);
  camera.X_CW = X_WC.inverse();
  return camera;
}

/// Five frames: the box observed throughout, the can with an interpolated
/// frame and a missing one, the bowl with tracker scores.
DemoTracks Tracks(std::mt19937_64& rng) {
  DemoTracks tracks;
  tracks.num_frames = 5;
  tracks.fps = 30.0;
  for (int id : {2, 4, 13}) {
    ObjectTrack track;
    track.obj_id = id;
    for (int f = 0; f < 5; ++f) {
      PoseSample sample;
      sample.X_WO = RandomPose(rng);
      sample.status = PoseStatus::kObserved;
      sample.score = id == 13 ? 0.25 + 0.1 * f : 1.0;
      track.samples.push_back(sample);
    }
    tracks.tracks.push_back(track);
  }
  tracks.Find(4)->samples[2].status = PoseStatus::kInterpolated;
  tracks.Find(4)->samples[2].score = 0.0;
  tracks.Find(4)->samples[4] = PoseSample{};
  return tracks;
}

void ExpectSameWorldPoses(const DemoTracks& read, const DemoTracks& written, bool observed_only) {
  ASSERT_EQ(read.num_frames, written.num_frames);
  for (const auto& track : written.tracks) {
    const ObjectTrack* back = read.Find(track.obj_id);
    ASSERT_NE(back, nullptr);
    for (int f = 0; f < written.num_frames; ++f) {
      const PoseSample& w = track.samples[static_cast<size_t>(f)];
      const PoseSample& r = back->samples[static_cast<size_t>(f)];
      const bool exported = observed_only ? w.status == PoseStatus::kObserved : w.known();
      ASSERT_EQ(r.known(), exported) << "obj " << track.obj_id << " frame " << f;
      if (!exported) continue;
      EXPECT_LT((r.X_WO.translation() - w.X_WO.translation()).norm(), 1e-6) << "obj " << track.obj_id << " frame " << f;
      EXPECT_LT((r.X_WO.linear() - w.X_WO.linear()).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(BopExport, SceneGtReadsBackAsTheSameWorldPoses) {
  std::mt19937_64 rng(7);
  const Domain domain = ThreeObjects();
  const DemoTracks tracks = Tracks(rng);
  DemoCamera camera;
  camera.frames.push_back(Camera(rng));
  for (bool observed_only : {false, true}) {
    const std::string gt = SceneGtJson(tracks, camera, {observed_only});
    const std::string cam = SceneCameraJson(camera);
    const DemoCamera camera_back = ParseSceneCamera(cam, "scene_camera.json", tracks.num_frames);
    ASSERT_EQ(camera_back.frames.size(), 1u);  // a static camera stays static
    EXPECT_LT((camera_back.frames[0].K - camera.frames[0].K).cwiseAbs().maxCoeff(), 1e-9);
    const CameraFramePoses poses = ParseSceneGt(gt, "scene_gt.json", tracks.num_frames, domain);
    const DemoTracks back = ToWorldTracks(poses, nullptr, camera_back, domain, tracks.fps);
    ExpectSameWorldPoses(back, tracks, observed_only);
  }
}

TEST(BopExport, MovingCameraReadsBackPerFrame) {
  std::mt19937_64 rng(11);
  const Domain domain = ThreeObjects();
  const DemoTracks tracks = Tracks(rng);
  DemoCamera camera;
  for (int f = 0; f < tracks.num_frames; ++f) camera.frames.push_back(Camera(rng));
  const DemoCamera camera_back = ParseSceneCamera(SceneCameraJson(camera), "scene_camera.json", tracks.num_frames);
  ASSERT_EQ(camera_back.frames.size(), 5u);
  const CameraFramePoses poses =
      ParseSceneGt(SceneGtJson(tracks, camera, {}), "scene_gt.json", tracks.num_frames, domain);
  ExpectSameWorldPoses(ToWorldTracks(poses, nullptr, camera_back, domain, tracks.fps), tracks, false);
}

TEST(BopExport, ResultsCsvReadsBackWithScores) {
  std::mt19937_64 rng(3);
  const Domain domain = ThreeObjects();
  const DemoTracks tracks = Tracks(rng);
  DemoCamera camera;
  camera.frames.push_back(Camera(rng));
  const std::string csv = BopResultsHeader() + BopResultsRows(12, tracks, camera, {});
  FrameScores scores;
  const CameraFramePoses poses = ParsePosesCsv(csv, "poses.csv", tracks.num_frames, domain, 12, &scores);
  const DemoTracks back = ToWorldTracks(poses, &scores, camera, domain, tracks.fps);
  ExpectSameWorldPoses(back, tracks, false);
  EXPECT_NEAR(back.Find(13)->samples[3].score, 0.55, 1e-12);
  EXPECT_EQ(back.Find(4)->samples[2].score, 0.0);  // interpolated: no detection behind it
  // 3 objects × 5 frames, less the missing one; a header and the time column of BOP19.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 14);
  EXPECT_EQ(csv.substr(csv.size() - 4), ",-1\n");
  EXPECT_THROW(ParsePosesCsv(csv, "poses.csv", tracks.num_frames, domain, 13, nullptr), BundleError);
}

TEST(BopExport, SceneIdIsTheDemoNumber) {
  EXPECT_EQ(SceneIdOfDemo("000042"), 42);
  EXPECT_THROW(SceneIdOfDemo("demo_a"), std::invalid_argument);
  EXPECT_THROW(SceneIdOfDemo(""), std::invalid_argument);
}

}  // namespace
}  // namespace motive
