// Overlay drawing on a tiny hand-built scene, against golden pictures.
//
// The goldens (tests/render/golden/*.png, 320×240) were rendered with Mesa's
// llvmpipe. A picture matches when at most kMaxDifferingFraction of its
// pixels differ from the golden by more than kPixelTolerance in any channel
// (antialiasing and rasterization details vary a little between Mesa
// versions and CPUs). To regenerate them after an intended change of the
// drawing, run
//   MOTIVE_UPDATE_GOLDEN=1 ./build/tests/test_render_all --gtest_filter='OverlayGolden*'
// and look at the new pictures before committing them. A failing comparison
// writes the actual picture to build/test-output/ for inspection.
#include "render/overlay.h"

#include "render/render_test_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kPixelTolerance = 40;
constexpr double kMaxDifferingFraction = 0.01;

// Origin at the bottom face's centre, as the kitchen's objects.
TriangleMesh Box(const Eigen::Vector3d& size) { return test::BoxMesh(size, 0.0); }

Eigen::Isometry3d At(double x, double y) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(x, y, 0.0);
  return X_WO;
}

// The box's sweep, given rather than computed, so the pictures do not depend on Qhull.
ConvexHull3 TheBoxsSweep() {
  ConvexHull3 sweep;
  const TriangleMesh sweep_mesh = Box({0.63, 0.10, 0.12});
  for (const auto& v : sweep_mesh.vertices) sweep.vertices.push_back(v + Eigen::Vector3d(0.535, 0.30, 0.0));
  sweep.triangles = sweep_mesh.triangles;
  return sweep;
}

// The demo with its evidence computed as ReadOverlayDemo computes it (the
// timeline, s and q), but for the swept hulls: the box's given sweep.
OverlayDemo WithEvidence(OverlayDemo demo) {
  demo.evidence = ComputeOverlayEvidence(demo.domain, demo.tracks, demo.segments, {});
  demo.evidence.swept_hulls = {ConvexHull3{}, TheBoxsSweep()};
  return demo;
}

// A table 1 m × 0.6 m with a workspace and a storage region; a bowl (1) is
// moved out of the way (frames 5-20) of a box (2) that then goes to storage
// (frames 26-36), seen from the front and above.
OverlayDemo TinyDemo() {
  OverlayDemo demo;
  demo.demo_id = "tiny";
  Domain& domain = demo.domain;
  domain.name = "tiny";
  domain.table_min = Eigen::Vector2d(0.0, 0.0);
  domain.table_max = Eigen::Vector2d(1.0, 0.6);
  domain.regions = {{"workspace", {{0.05, 0.05}, {0.55, 0.05}, {0.55, 0.55}, {0.05, 0.55}}},
                    {"storage", {{0.70, 0.05}, {0.95, 0.05}, {0.95, 0.55}, {0.70, 0.55}}}};
  domain.region_predicates = {{"in_workspace", {"workspace"}}, {"in_storage", {"storage"}}};
  ObjectModel bowl{"bowl", 1, false, true, "", Box({0.08, 0.08, 0.05}), {}, 0.0, {}};
  ObjectModel box{"box", 2, false, false, "", Box({0.06, 0.10, 0.12}), {}, 0.0, {}};
  domain.objects = {bowl, box};

  Eigen::Matrix3d K;
  K << 260.0, 0.0, 159.5, 0.0, 260.0, 119.5, 0.0, 0.0, 1.0;
  const CameraFrame camera = test::LookAt({0.5, -0.35, 0.6}, {0.5, 0.3, 0.0}, K);
  demo.camera.frames = {camera};
  demo.camera.width = kWidth;
  demo.camera.height = kHeight;

  const int frames = 40;
  demo.tracks.num_frames = frames;
  demo.tracks.fps = 10.0;
  ObjectTrack bowl_track{1, {}, {}}, box_track{2, {}, {}};
  for (int f = 0; f < frames; ++f) {
    const double t = std::clamp((f - 5) / 15.0, 0.0, 1.0);
    bowl_track.samples.push_back({At(0.45 - 0.25 * t, 0.30 + 0.15 * t), 1.0, PoseStatus::kObserved});
    const double u = std::clamp((f - 26) / 10.0, 0.0, 1.0);
    box_track.samples.push_back({At(0.25 + 0.57 * u, 0.30), 1.0, PoseStatus::kObserved});
  }
  demo.tracks.tracks = {bowl_track, box_track};
  demo.segments = {{0, 1, 5, 20, SegmentOrigin::kAutomatic, 0}, {0, 2, 26, 36, SegmentOrigin::kAutomatic, 0}};

  SegmentDecision moved;
  moved.segment_index = 0;
  moved.blocked = {1};
  moved.unblocks = {1};
  moved.observed_cost = 0.29;
  Hypothesis task;
  task.kind = HypothesisKind::kTask;
  task.atom = "in_workspace(bowl)";
  task.cost_from_start = 0.0;
  task.cost_from_end = 0.0;
  task.log_likelihood = -2.9;
  task.path_from_start = {{0.45, 0.30, 0.0}, {0.45, 0.30, 0.0}};
  Hypothesis motion;
  motion.kind = HypothesisKind::kMotion;
  motion.cost_from_start = 0.12;
  motion.cost_from_end = 0.0;
  motion.log_likelihood = -1.7;
  motion.path_from_start = {{0.45, 0.30, 0.0}, {0.45, 0.38, 0.0}, {0.40, 0.43, 0.0}};
  moved.hypotheses = {task, motion};
  moved.decision = "motion";
  moved.margin = 1.2;
  SegmentDecision stored;
  stored.segment_index = 1;
  stored.task_predicates = {"in_storage(box)"};
  stored.intended = {"in_storage(box)"};
  stored.decision = "task";
  stored.margin = std::numeric_limits<double>::infinity();
  demo.decisions = {moved, stored};
  demo.labels = {"unintended", ""};
  demo.run_text = "run 1";
  return WithEvidence(std::move(demo));
}

// Where the tracker put the bowl at frame 12, rejected by the track filter
// (the demo's sample there is interpolated over, at its true place).
constexpr int kRejectedFrame = 12;
const Eigen::Vector3d kRejectedAt(0.62, 0.50, 0.0);

OverlayDemo TinyDemoWithARejection() {
  OverlayDemo demo = TinyDemo();
  ObjectTrack& bowl = demo.tracks.tracks[0];
  bowl.samples[kRejectedFrame].status = PoseStatus::kInterpolated;
  RejectedPose rejected;
  rejected.frame = kRejectedFrame;
  rejected.X_WO = At(kRejectedAt.x(), kRejectedAt.y());
  rejected.score = 0.4;
  rejected.reason = "0.27 m from the robust fit of its neighbours (allowed 0.05 m)";
  bowl.rejected = {rejected};
  return WithEvidence(std::move(demo));  // of the changed track
}

// The bowl's segment (0, frames 5-20, decided "motion") as recognized
// online: every third frame, the task hypothesis leads at first and the
// motion hypothesis from frame 11 on.
Recognition TheBowlsRecognition() {
  Recognition r;
  r.start_frame = 5;
  r.end_frame = 20;
  r.frames = {5, 8, 11, 14, 17, 20};
  r.observed_cost = {0.0, 0.06, 0.12, 0.18, 0.24, 0.29};
  r.cost_source = "exact planar optimum";
  RecognitionCurve task;
  task.hypothesis = 0;
  task.kind = HypothesisKind::kTask;
  task.atom = "in_workspace(bowl)";
  task.posterior = {0.70, 0.55, 0.40, 0.25, 0.15, 0.10};
  RecognitionCurve motion;
  motion.hypothesis = 1;
  motion.kind = HypothesisKind::kMotion;
  for (double p : task.posterior) motion.posterior.push_back(1.0 - p);
  for (RecognitionCurve* curve : {&task, &motion}) {
    curve->cost_to_go.assign(r.frames.size(), 0.1);
    curve->log_likelihood.assign(r.frames.size(), -1.0);
  }
  r.curves = {task, motion};
  r.recognized_frame = 11;
  r.recognized_fraction = 0.4;
  return r;
}

OverlayDemo WithTheBowlsRecognition(OverlayDemo demo) {
  demo.decisions[0].recognition = TheBowlsRecognition();
  return demo;
}

// A video frame stand-in: a smooth gradient, nothing like the overlay colours.
cv::Mat Background() {
  cv::Mat image(kHeight, kWidth, CV_8UC3);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(60 + u / 4), static_cast<uchar>(70 + v / 3), 90);
  return image;
}

double DifferingFraction(const cv::Mat& a, const cv::Mat& b, int tolerance) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat channel_max;
  cv::Mat channels[3];
  cv::split(diff, channels);
  cv::max(channels[0], channels[1], channel_max);
  cv::max(channel_max, channels[2], channel_max);
  return static_cast<double>(cv::countNonZero(channel_max > tolerance)) / static_cast<double>(a.total());
}

void ExpectMatchesGolden(const cv::Mat& actual, const std::string& name) {
  const fs::path golden = fs::path(MOTIVE_SOURCE_DIR) / "tests/render/golden" / name;
  const char* update = std::getenv("MOTIVE_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    fs::create_directories(golden.parent_path());
    ASSERT_TRUE(cv::imwrite(golden.string(), actual));
    GTEST_SKIP() << "wrote " << golden;
  }
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(expected.empty()) << golden << " is missing (MOTIVE_UPDATE_GOLDEN=1 writes it)";
  ASSERT_EQ(expected.size(), actual.size());
  const double differing = DifferingFraction(actual, expected, kPixelTolerance);
  if (differing > kMaxDifferingFraction) {
    const fs::path out = fs::path(MOTIVE_BINARY_DIR) / "test-output" / name;
    fs::create_directories(out.parent_path());
    cv::imwrite(out.string(), actual);
    ADD_FAILURE() << name << ": " << differing * 100 << "% of the pixels differ from the golden by more than "
                  << kPixelTolerance << " (allowed " << kMaxDifferingFraction * 100 << "%); actual picture: " << out;
  }
}

TEST(OverlayGolden, FrameOverRenderedScene) {
  OverlayPainter painter(TinyDemo());
  cv::Mat image;
  painter.DrawFrame(12, nullptr, image);
  ExpectMatchesGolden(image, "overlay_frame12.png");
}

TEST(OverlayGolden, ExplanationOverVideoFrame) {
  OverlayPainter painter(TinyDemo());
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawExplanation(0, &background, image);
  ExpectMatchesGolden(image, "overlay_explain0.png");
}

TEST(OverlayGolden, TrajectoriesAndTimelineOnly) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("trajectories,timeline");
  OverlayPainter painter(TinyDemo(), options);
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(33, &background, image);
  ExpectMatchesGolden(image, "overlay_frame33_trajectories_timeline.png");
}

// The golden comparison must be able to fail: a different frame differs.
TEST(Overlay, GoldenComparisonTellsFramesApart) {
  OverlayPainter painter(TinyDemo());
  cv::Mat early, late;
  painter.DrawFrame(2, nullptr, early);
  painter.DrawFrame(30, nullptr, late);
  EXPECT_GT(DifferingFraction(early, late, kPixelTolerance), kMaxDifferingFraction);
}

TEST(Overlay, NoLayersLeavesTheVideoFrameAsItIs) {
  OverlayOptions options;
  options.layers = OverlayLayers::None();
  OverlayPainter painter(TinyDemo(), options);
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(12, &background, image);
  EXPECT_LT(DifferingFraction(image, background, 2), 0.001);
}

// Each layer alone draws something over the video during the bowl's segment
// (the bowl's observation at frame 12 rejected, for the rejected layer).
TEST(Overlay, EveryLayerDrawsSomething) {
  const cv::Mat background = Background();
  for (const std::string& layer : OverlayLayers::Names()) {
    OverlayOptions options;
    options.layers = OverlayLayers::Parse(layer);
    OverlayPainter painter(WithTheBowlsRecognition(TinyDemoWithARejection()), options);
    cv::Mat image;
    painter.DrawFrame(12, &background, image);
    EXPECT_GT(DifferingFraction(image, background, 10), 0.001) << layer;
  }
}

TEST(Overlay, PathsAreDrawnWhereTheMotionHypothesisGoes) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("paths");
  OverlayPainter painter(TinyDemo(), options);
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(12, &background, image);
  const auto uv = ProjectToPixel(painter.demo().camera.At(12), Eigen::Vector3d(0.45, 0.34, 0.0));
  ASSERT_TRUE(uv);
  // The line is a few pixels wide: its colour is found right there.
  const cv::Scalar expected = HypothesisColor(HypothesisKind::kMotion);
  double nearest = 1e9;
  for (int dv = -2; dv <= 2; ++dv)
    for (int du = -2; du <= 2; ++du)
      nearest = std::min(nearest, cv::norm(cv::Vec3d(image.at<cv::Vec3b>(cvRound(uv->y()) + dv, cvRound(uv->x()) + du)) -
                                           cv::Vec3d(expected[0], expected[1], expected[2])));
  EXPECT_LT(nearest, 40.0);
  // Outside the segment no path is drawn.
  cv::Mat later;
  painter.DrawFrame(24, &background, later);
  EXPECT_LT(DifferingFraction(later, background, 10), 0.001);
}

TEST(Overlay, LayersParse) {
  EXPECT_EQ(OverlayLayers::Parse("all").ToString(),
            "regions,trajectories,hulls,paths,poses,rejected,labels,timeline,recognition");
  EXPECT_TRUE(OverlayLayers{}.recognition);
  EXPECT_FALSE(OverlayLayers::Parse("timeline").recognition);
  EXPECT_EQ(OverlayLayers{}.ToString(), OverlayLayers::Parse("all").ToString());
  EXPECT_FALSE(OverlayLayers::Parse("regions").rejected);
  EXPECT_TRUE(OverlayLayers::Parse("rejected").rejected);
  EXPECT_EQ(OverlayLayers::Parse("none").ToString(), "none");
  EXPECT_EQ(OverlayLayers::Parse(" paths , timeline").ToString(), "paths,timeline");
  try {
    OverlayLayers::Parse("regions,hull");
    FAIL() << "an unknown layer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"hull\""));
    EXPECT_THAT(e.what(), HasSubstr("hulls"));
  }
  EXPECT_THROW(OverlayLayers::Parse(","), std::invalid_argument);
}

TEST(Overlay, BadRequestsThrow) {
  OverlayPainter painter(TinyDemo());
  cv::Mat image;
  EXPECT_THROW(painter.DrawFrame(40, nullptr, image), std::out_of_range);
  EXPECT_THROW(painter.DrawFrame(-1, nullptr, image), std::out_of_range);
  EXPECT_THROW(painter.DrawExplanation(2, nullptr, image), std::out_of_range);
  OverlayDemo outside = TinyDemo();
  outside.segments[1].end_frame = 40;
  EXPECT_THROW(OverlayPainter{outside}, std::invalid_argument);
  OverlayDemo no_camera = TinyDemo();
  no_camera.camera.frames.clear();
  EXPECT_THROW(OverlayPainter{no_camera}, std::invalid_argument);
}

// The painter draws the evidence it is given and computes none: without
// the timeline, s and q, or the hull of a blocked segment it refuses,
// naming what is missing.
TEST(Overlay, MissingEvidenceThrowsNamingIt) {
  const auto refusal = [](const OverlayDemo& demo) {
    try {
      OverlayPainter painter(demo);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  OverlayDemo no_timeline = TinyDemo();
  no_timeline.evidence.timeline.atoms.clear();
  EXPECT_THAT(refusal(no_timeline), HasSubstr("predicate timeline"));
  OverlayDemo short_timeline = TinyDemo();
  short_timeline.evidence.timeline.atoms.pop_back();
  EXPECT_THAT(refusal(short_timeline), HasSubstr("predicate timeline"));
  OverlayDemo no_poses = TinyDemo();
  no_poses.evidence.start_poses.clear();
  EXPECT_THAT(refusal(no_poses), HasSubstr("start and end poses"));
  OverlayDemo no_hulls = TinyDemo();
  no_hulls.evidence.swept_hulls.clear();
  EXPECT_THAT(refusal(no_hulls), HasSubstr("swept hull of segment 1"));
  // Without a blocked segment no hull is needed.
  no_hulls.decisions[0].blocked.clear();
  EXPECT_EQ(refusal(no_hulls), "accepted");
}

// The evidence as ReadOverlayDemo computes it sweeps the blocked segment's
// hull (Qhull), and the painter draws it.
TEST(Overlay, DrawsTheComputedBlockedHull) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("hulls");
  OverlayDemo demo = TinyDemo();
  demo.evidence = ComputeOverlayEvidence(demo.domain, demo.tracks, demo.segments, demo.decisions);
  ASSERT_EQ(demo.evidence.swept_hulls.size(), 2u);
  EXPECT_FALSE(demo.evidence.swept_hulls[1].empty());
  OverlayPainter painter(demo, options);
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(12, &background, image);
  const auto uv = ProjectToPixel(painter.demo().camera.At(12), Eigen::Vector3d(0.6, 0.30, 0.06));
  ASSERT_TRUE(uv);
  const cv::Vec3b drawn = image.at<cv::Vec3b>(cvRound(uv->y()), cvRound(uv->x()));
  const cv::Vec3b plain = background.at<cv::Vec3b>(cvRound(uv->y()), cvRound(uv->x()));
  EXPECT_GT(cv::norm(cv::Vec3d(drawn) - cv::Vec3d(plain)), 20.0);
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// DrawLayer is what DrawFrame lays over a video frame: composited over the
// same frame it gives the same picture, on every frame, and nothing is drawn
// outside the layer's spans (which is all that compositing visits).
TEST(Overlay, TheLayerIsWhatDrawFrameLaysOverTheVideo) {
  OverlayPainter painter(TinyDemo());
  const cv::Mat background = Background();
  OverlayLayer layer;
  for (int f = 0; f < painter.num_frames(); ++f) {
    painter.DrawLayer(f, layer);
    ASSERT_TRUE(layer.TransparentOutsideSpans()) << "frame " << f;
    EXPECT_LT(layer.SpanFraction(), 1.0) << "frame " << f;
    cv::Mat composited = background.clone();
    layer.CompositeOver(composited);
    cv::Mat drawn;
    painter.DrawFrame(f, &background, drawn);
    ASSERT_EQ(cv::norm(composited, drawn, cv::NORM_INF), 0.0) << "frame " << f;
  }
}

// A renderer started by the caller is used when it fits; one of another
// size is left alone, and the pictures are the same either way.
TEST(Overlay, ARendererStartedEarlyDrawsTheSamePictures) {
  const OverlayDemo demo = TinyDemo();
  ASSERT_TRUE(OverlayNeedsGlOverVideo(demo, OverlayLayers{}));
  EXPECT_FALSE(OverlayNeedsGlOverVideo(demo, OverlayLayers::Parse("trajectories,labels,timeline")));
  OverlayOptions plain;
  OverlayOptions early;
  early.renderer = std::make_shared<PendingRenderer>(OverlayRendererOptions(demo, early));
  OverlayOptions other_size;
  RendererOptions small = OverlayRendererOptions(demo, other_size);
  small.width /= 2;
  other_size.renderer = std::make_shared<PendingRenderer>(small);
  const cv::Mat background = Background();
  cv::Mat expected, image;
  OverlayPainter(demo, plain).DrawFrame(12, &background, expected);
  OverlayPainter(demo, early).DrawFrame(12, &background, image);
  EXPECT_EQ(cv::norm(expected, image, cv::NORM_INF), 0.0);
  OverlayPainter(demo, other_size).DrawFrame(12, &background, image);
  EXPECT_EQ(cv::norm(expected, image, cv::NORM_INF), 0.0);
  EXPECT_EQ(image.cols, kWidth);
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// Pixels within `radius` of `uv` close to `color` (BGR), in `image`.
int PixelsNear(const cv::Mat& image, const Eigen::Vector2d& uv, int radius, const cv::Scalar& color, double within) {
  int found = 0;
  for (int dv = -radius; dv <= radius; ++dv)
    for (int du = -radius; du <= radius; ++du) {
      const int u = cvRound(uv.x()) + du, v = cvRound(uv.y()) + dv;
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
      if (cv::norm(cv::Vec3d(image.at<cv::Vec3b>(v, u)) - cv::Vec3d(color[0], color[1], color[2])) < within) ++found;
    }
  return found;
}

Eigen::Vector2d Pixel(const OverlayPainter& painter, int frame, const Eigen::Vector3d& p_W) {
  const auto uv = ProjectToPixel(painter.demo().camera.At(frame), p_W);
  EXPECT_TRUE(uv);
  return uv.value_or(Eigen::Vector2d(-100, -100));
}

// The rejected observation is drawn as a red × where the tracker put the
// bowl, in its frame only (with a dashed line to where the track is
// instead), and the timeline gets a red tick at its frame.
TEST(OverlayRejected, AMarkerAtTheRejectedPositionInItsFrame) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("rejected");
  // Nothing faint after the frame: only the frame itself shows a marker.
  options.trajectory_fade_seconds = 0.0;
  OverlayPainter painter(TinyDemoWithARejection(), options);
  const cv::Mat background = Background();
  const cv::Scalar red = RejectedColor();
  const Eigen::Vector2d at = Pixel(painter, kRejectedFrame, kRejectedAt);
  cv::Mat image;
  painter.DrawFrame(kRejectedFrame, &background, image);
  EXPECT_GE(PixelsNear(image, at, 2, red, 40.0), 4) << "no red at the rejected position (" << at.transpose() << ")";
  EXPECT_EQ(PixelsNear(background, at, 6, red, 80.0), 0);
  // The dashed line runs towards the bowl's used (interpolated) pose,
  // which gets a dot in the bowl's colour.
  const Eigen::Vector3d used_W = painter.demo().tracks.tracks[0].samples[kRejectedFrame].X_WO.translation();
  const Eigen::Vector2d used = Pixel(painter, kRejectedFrame, used_W);
  EXPECT_GE(PixelsNear(image, used, 1, ObjectColor(1), 40.0), 1);
  int red_between = 0;
  for (double t = 0.25; t <= 0.75; t += 0.05) red_between += PixelsNear(image, at + t * (used - at), 1, red, 60.0);
  EXPECT_GE(red_between, 3) << "no dashed line from the rejected position to the used one";
  // Elsewhere and at other frames the layer draws nothing.
  for (int f : {0, kRejectedFrame - 1, kRejectedFrame + 1, 30}) {
    cv::Mat other;
    painter.DrawFrame(f, &background, other);
    EXPECT_EQ(cv::norm(other, background, cv::NORM_INF), 0.0) << "frame " << f;
  }
}

// Within the trajectories' fade the frames after show it faintly: some red
// at the position, fainter than in its own frame; after the fade, nothing.
TEST(OverlayRejected, FaintInTheFramesAfter) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("rejected");
  options.trajectory_fade_seconds = 2.0;  // 20 frames at 10 fps
  OverlayPainter painter(TinyDemoWithARejection(), options);
  const cv::Mat background = Background();
  const Eigen::Vector2d at = Pixel(painter, kRejectedFrame, kRejectedAt);
  const cv::Rect around(cvRound(at.x()) - 8, cvRound(at.y()) - 8, 17, 17);
  cv::Mat own, soon, late;
  painter.DrawFrame(kRejectedFrame, &background, own);
  painter.DrawFrame(kRejectedFrame + 3, &background, soon);
  painter.DrawFrame(kRejectedFrame + 20, &background, late);
  const double own_change = cv::norm(own(around), background(around), cv::NORM_L1);
  const double soon_change = cv::norm(soon(around), background(around), cv::NORM_L1);
  EXPECT_GT(soon_change, 0.0);
  EXPECT_LT(soon_change, 0.6 * own_change);
  EXPECT_EQ(cv::norm(late, background, cv::NORM_INF), 0.0);
}

// Turned off, the picture is that of the track without its rejection, on
// every frame; on, it differs only at the frames that show the rejection.
TEST(OverlayRejected, TheLayerTurnsOff) {
  OverlayDemo without = TinyDemoWithARejection();
  without.tracks.tracks[0].rejected.clear();
  without = WithEvidence(std::move(without));
  OverlayOptions off;
  off.layers = OverlayLayers::Parse("regions,trajectories,hulls,paths,poses,labels,timeline");
  ASSERT_FALSE(off.layers.rejected);
  OverlayPainter with_off(TinyDemoWithARejection(), off);
  OverlayPainter plain(without, off);
  OverlayPainter with_on(TinyDemoWithARejection());
  OverlayPainter plain_on(without);
  const cv::Mat background = Background();
  for (int f : {0, kRejectedFrame - 1, kRejectedFrame, kRejectedFrame + 5, 30}) {
    cv::Mat a, b;
    with_off.DrawFrame(f, &background, a);
    plain.DrawFrame(f, &background, b);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << f;
  }
  cv::Mat a, b;
  with_on.DrawFrame(kRejectedFrame, &background, a);
  plain_on.DrawFrame(kRejectedFrame, &background, b);
  EXPECT_GT(DifferingFraction(a, b, 10), 0.001);
  // Before the rejection only the timeline's tick tells the two apart.
  with_on.DrawFrame(kRejectedFrame - 1, &background, a);
  plain_on.DrawFrame(kRejectedFrame - 1, &background, b);
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat any;
  cv::cvtColor(diff, any, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point> changed;
  cv::findNonZero(any > 10, changed);
  ASSERT_FALSE(changed.empty()) << "no tick on the timeline";
  const cv::Rect bounds = cv::boundingRect(changed);
  EXPECT_GE(bounds.y, kHeight * 3 / 4) << "something but the timeline changed before the rejection";
  EXPECT_LE(bounds.width, 3);
  // The explanation of the bowl's segment shows it (within the segment).
  with_on.DrawExplanation(0, &background, a);
  plain_on.DrawExplanation(0, &background, b);
  const Eigen::Vector2d at = Pixel(with_on, 5, kRejectedAt);
  const cv::Rect around(cvRound(at.x()) - 6, cvRound(at.y()) - 6, 13, 13);
  EXPECT_GT(cv::norm(a(around), b(around), cv::NORM_INF), 20.0);
}

// The layer drawn over the picture is what DrawFrame lays over it there too.
TEST(OverlayRejected, TheLayerIsWhatDrawFrameLaysOverTheVideo) {
  OverlayPainter painter(TinyDemoWithARejection());
  const cv::Mat background = Background();
  OverlayLayer layer;
  for (int f = kRejectedFrame - 1; f <= kRejectedFrame + 4; ++f) {
    painter.DrawLayer(f, layer);
    ASSERT_TRUE(layer.TransparentOutsideSpans()) << "frame " << f;
    cv::Mat composited = background.clone();
    layer.CompositeOver(composited);
    cv::Mat drawn;
    painter.DrawFrame(f, &background, drawn);
    ASSERT_EQ(cv::norm(composited, drawn, cv::NORM_INF), 0.0) << "frame " << f;
  }
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// Labels never overlap each other, the header or the timeline and its atoms,
// in any frame (the box reaches storage, under the region's name, at the end).
TEST(OverlayLabels, NoLabelOverlapsAnotherOrTheTimelineInAnyFrame) {
  const cv::Mat background = Background();
  for (const bool recognized : {false, true}) {
    SCOPED_TRACE(recognized ? "with the recognition's strip" : "without a recognition");
    OverlayPainter painter(recognized ? WithTheBowlsRecognition(TinyDemoWithARejection()) : TinyDemoWithARejection());
    ASSERT_EQ(painter.recognition_strip().empty(), !recognized);
    for (int f = 0; f < painter.num_frames(); ++f) {
      cv::Mat image;
      painter.DrawFrame(f, &background, image);
      const LabelPlacer& labels = painter.labels();
      ASSERT_GE(labels.reserved().size(), recognized ? 3u : 2u)
          << "frame " << f << ": the header, the timeline (and the recognition's strip)";
      // Region names and the two objects' names, at least, find a place.
      EXPECT_GE(labels.placed().size(), 4u) << "frame " << f;
      const auto& placed = labels.placed();
      for (size_t i = 0; i < placed.size(); ++i) {
        for (const cv::Rect& r : labels.reserved())
          EXPECT_EQ((placed[i] & r).area(), 0) << "frame " << f << ": label " << placed[i] << " over " << r;
        for (size_t j = i + 1; j < placed.size(); ++j)
          EXPECT_EQ((placed[i] & placed[j]).area(), 0) << "frame " << f << ": " << placed[i] << " and " << placed[j];
      }
    }
  }
}

// The explanation's numbers are beside the picture: the scene is drawn whole,
// as wide as the video, and the panel to its right holds the text.
TEST(OverlayExplanation, TheNumbersAreBesideThePictureNotOverIt) {
  OverlayPainter painter(TinyDemo());
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawExplanation(0, &background, image);
  ASSERT_GT(image.cols, kWidth + 100);
  ASSERT_GE(image.rows, kHeight);
  cv::Mat panel_grey;
  cv::cvtColor(image(cv::Rect(kWidth, 0, image.cols - kWidth, image.rows)), panel_grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(panel_grey > 120), 200) << "no text in the panel";
  // Where the panel used to be (top left, under the header) the explanation
  // now shows what the frame's own overlay shows there, not a text panel.
  cv::Mat frame;
  painter.DrawFrame(painter.KeyFrame(0), &background, frame);
  const cv::Rect under_header(0, 24, 120, 60);
  cv::Mat a, b;
  cv::cvtColor(image(under_header), a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame(under_header), b, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::norm(a, b, cv::NORM_L1) / under_header.area(), 40.0);
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// Pixels of `rect` in `image` within `within` of `color` (BGR).
int PixelsOfColor(const cv::Mat& image, const cv::Rect& rect, const cv::Scalar& color, double within = 12.0) {
  int found = 0;
  const cv::Rect inside = rect & cv::Rect(0, 0, image.cols, image.rows);
  for (int v = inside.y; v < inside.y + inside.height; ++v)
    for (int u = inside.x; u < inside.x + inside.width; ++u)
      if (cv::norm(cv::Vec3d(image.at<cv::Vec3b>(v, u)) - cv::Vec3d(color[0], color[1], color[2])) < within) ++found;
  return found;
}

const cv::Scalar kTaskColor = DecisionColor("task");
const cv::Scalar kMotionColor = DecisionColor("motion");

// Frame 12 of the bowl's motion: the last recognized frame at or before it
// is 11, where the task hypothesis has 0.40 and the motion hypothesis 0.60.
// Each gets a bar that long in its decision's colour, named, in the strip at
// the very bottom, under the timeline.
TEST(OverlayRecognition, TheStripShowsEachHypothesisPosteriorAtTheFrameInItsColour) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("timeline,recognition");
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()), options);
  const RecognitionStrip& strip = painter.recognition_strip();
  ASSERT_FALSE(strip.empty());
  EXPECT_EQ(strip.Area().y + strip.Area().height, kHeight);
  EXPECT_LT(strip.Area().height, kHeight / 10);
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(12, &background, image);
  // The timeline sits right over the strip.
  bool timeline_over_strip = false;
  for (const cv::Rect& r : painter.labels().reserved())
    timeline_over_strip = timeline_over_strip || (r.width == kWidth && r.y + r.height == strip.Area().y);
  EXPECT_TRUE(timeline_over_strip) << "the timeline is not right over the recognition's strip";

  const std::vector<RecognitionStrip::Bar> bars = strip.Bars(12, {0});
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_EQ(bars[0].kind, HypothesisKind::kTask);
  EXPECT_EQ(bars[1].kind, HypothesisKind::kMotion);
  EXPECT_DOUBLE_EQ(bars[0].posterior, 0.40);
  EXPECT_DOUBLE_EQ(bars[1].posterior, 0.60);
  EXPECT_EQ(bars[0].label, "in_workspace(bowl)");
  EXPECT_EQ(bars[1].label, "clear the way");
  EXPECT_EQ(bars[0].value, "0.40");
  EXPECT_EQ(bars[1].value, "0.60");
  EXPECT_EQ((bars[0].cell & bars[1].cell).area(), 0);
  for (size_t b = 0; b < bars.size(); ++b) {
    const RecognitionStrip::Bar& bar = bars[b];
    const cv::Scalar color = b == 0 ? kTaskColor : kMotionColor;
    const cv::Scalar other = b == 0 ? kMotionColor : kTaskColor;
    EXPECT_TRUE((bar.cell & strip.Area()) == bar.cell);
    EXPECT_NEAR(bar.filled.width, bar.posterior * bar.cell.width, 1.0);
    // The filled part is the kind's colour (the name is written over it, but not over the whole of any column) ...
    int coloured_columns = 0;
    for (int u = bar.filled.x; u < bar.filled.br().x; ++u)
      if (PixelsOfColor(image, cv::Rect(u, bar.filled.y, 1, bar.filled.height), color) > 0) ++coloured_columns;
    EXPECT_EQ(coloured_columns, bar.filled.width) << b;
    EXPECT_EQ(PixelsOfColor(image, bar.filled, other), 0) << b;
    // ... and the rest of the bar is not.
    const cv::Rect rest(bar.filled.br().x + 1, bar.cell.y, bar.cell.br().x - bar.filled.br().x - 1, bar.cell.height);
    EXPECT_EQ(PixelsOfColor(image, rest, color), 0) << b;
  }
  // The motion leads: its bar is longer.
  EXPECT_GT(PixelsOfColor(image, strip.Area(), kMotionColor), PixelsOfColor(image, strip.Area(), kTaskColor));
  // Frame 5 (the start) has the task ahead instead, frame 20 (the end) the final values.
  EXPECT_DOUBLE_EQ(strip.Bars(5, {0})[0].posterior, 0.70);
  EXPECT_DOUBLE_EQ(strip.Bars(20, {0})[1].posterior, 0.90);
  cv::Mat start;
  painter.DrawFrame(5, &background, start);
  EXPECT_GT(PixelsOfColor(start, strip.Area(), kTaskColor), PixelsOfColor(start, strip.Area(), kMotionColor));
}

// Frames outside the recognized segment (before it, between the segments,
// in the box's segment, whose decision has no recognition) leave the strip
// empty: its background only, no bar in either colour.
TEST(OverlayRecognition, FramesOutsideARecognizedSegmentDrawNoBars) {
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("recognition");
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()), options);
  const RecognitionStrip& strip = painter.recognition_strip();
  ASSERT_FALSE(strip.empty());
  const cv::Mat background = Background();
  cv::Mat empty_strip;
  for (int f : {0, 4, 21, 24, 30, 39}) {
    cv::Mat image;
    painter.DrawFrame(f, &background, image);
    EXPECT_EQ(PixelsOfColor(image, strip.Area(), kTaskColor, 40.0), 0) << "frame " << f;
    EXPECT_EQ(PixelsOfColor(image, strip.Area(), kMotionColor, 40.0), 0) << "frame " << f;
    // Above the strip nothing is drawn; the strip itself is the same on every such frame.
    EXPECT_EQ(cv::norm(image(cv::Rect(0, 0, kWidth, strip.Area().y)), background(cv::Rect(0, 0, kWidth, strip.Area().y)),
                       cv::NORM_INF),
              0.0)
        << "frame " << f;
    if (empty_strip.empty())
      empty_strip = image(strip.Area()).clone();
    else
      EXPECT_EQ(cv::norm(image(strip.Area()), empty_strip, cv::NORM_INF), 0.0) << "frame " << f;
  }
  EXPECT_TRUE(strip.Bars(30, {1}).empty());
  EXPECT_EQ(strip.Bars(12, {0, 1}).size(), 2u);
}

// Without any recognition in the demo the strip takes no room: every picture
// is the one drawn without the layer. With one, turning the layer off gives
// the pictures of the demo without it.
TEST(OverlayRecognition, TheLayerTakesNoRoomWithoutARecognitionAndTurnsOff) {
  OverlayOptions off;
  off.layers = OverlayLayers::Parse("regions,trajectories,hulls,paths,poses,rejected,labels,timeline");
  OverlayPainter plain(TinyDemo());
  OverlayPainter plain_off(TinyDemo(), off);
  OverlayPainter recognized_off(WithTheBowlsRecognition(TinyDemo()), off);
  OverlayPainter recognized(WithTheBowlsRecognition(TinyDemo()));
  EXPECT_TRUE(plain.recognition_strip().empty());
  EXPECT_TRUE(recognized_off.recognition_strip().empty());
  const cv::Mat background = Background();
  for (int f : {2, 12, 30}) {
    cv::Mat a, b, c;
    plain.DrawFrame(f, &background, a);
    plain_off.DrawFrame(f, &background, b);
    recognized_off.DrawFrame(f, &background, c);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << f;
    EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0) << "frame " << f;
  }
  cv::Mat a, c;
  plain.DrawExplanation(0, &background, a);
  EXPECT_FALSE(plain.recognition_plot());
  recognized_off.DrawExplanation(0, &background, c);
  EXPECT_FALSE(recognized_off.recognition_plot());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  // On, the recognized demo's pictures differ (the strip at least).
  cv::Mat d;
  recognized.DrawFrame(12, &background, d);
  plain.DrawFrame(12, &background, a);
  EXPECT_GT(DifferingFraction(a, d, 10), 0.01);
}

// The explanation of the recognized segment has the plot under its numbers:
// the task and motion posteriors as lines in their colours where the
// recognition puts them, the recognized frame marked, the labels apart.
TEST(OverlayRecognition, TheExplanationPlotsThePosteriorsOverTheSegmentsFrames) {
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()));
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawExplanation(0, &background, image);
  const std::optional<cv::Rect> area = painter.recognition_plot();
  ASSERT_TRUE(area);
  EXPECT_GE(area->x, kWidth) << "the plot is not in the panel beside the picture";
  EXPECT_TRUE((*area & cv::Rect(0, 0, image.cols, image.rows)) == *area);
  const Recognition recognition = TheBowlsRecognition();
  OverlayScale scale;
  scale.scale = kHeight / 480.0;
  const RecognitionPlot plot(recognition, *area, scale);
  EXPECT_TRUE((plot.axes() & *area) == plot.axes());
  EXPECT_GE(plot.axes().width, 100);
  EXPECT_GE(plot.axes().height, 40);
  EXPECT_EQ(plot.X(5), plot.axes().x);
  EXPECT_EQ(plot.X(20), plot.axes().x + plot.axes().width - 1);
  // Between the recognized frames the lines pass midway: at frame 9.5 (8 and 11) task is 0.475, motion 0.525.
  for (const auto& [frame, task] : std::vector<std::pair<int, double>>{{5, 0.70}, {14, 0.25}, {17, 0.15}}) {
    const int x = plot.X(frame);
    const cv::Rect at_task(x - 2, plot.Y(task) - 2, 5, 5), at_motion(x - 2, plot.Y(1.0 - task) - 2, 5, 5);
    EXPECT_GE(PixelsOfColor(image, at_task, kTaskColor, 40.0), 2) << "no task line at frame " << frame;
    EXPECT_GE(PixelsOfColor(image, at_motion, kMotionColor, 40.0), 2) << "no motion line at frame " << frame;
    EXPECT_EQ(PixelsOfColor(image, at_task, kMotionColor, 40.0), 0) << frame;
  }
  // The recognized frame's mark: a dashed light line through the axes' height.
  const int mark_x = plot.X(11);
  int light = 0;
  for (int y = plot.axes().y + 2; y < plot.axes().y + plot.axes().height - 2; ++y) {
    const cv::Vec3b px = image.at<cv::Vec3b>(y, mark_x);
    if (px[0] > 200 && px[1] > 200 && px[2] > 200) ++light;
  }
  EXPECT_GE(light, plot.axes().height / 4) << "no mark at the recognized frame";
  // The labels (y ticks, the axis's name, the frames, "frame", "recognized", the kinds) and none over another.
  cv::Mat again = image.clone();
  again(*area).setTo(image.at<cv::Vec3b>(area->y, area->x));  // the panel's background
  plot.Draw(again);
  EXPECT_EQ(cv::norm(again, image, cv::NORM_INF), 0.0) << "the plot is not drawn where recognition_plot says";
  const std::vector<cv::Rect>& boxes = plot.label_boxes();
  EXPECT_EQ(boxes.size(), 11u);
  for (size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_TRUE((boxes[i] & *area) == boxes[i]) << boxes[i];
    EXPECT_EQ((boxes[i] & plot.axes()).area(), 0) << boxes[i];
    for (size_t j = i + 1; j < boxes.size(); ++j) EXPECT_EQ((boxes[i] & boxes[j]).area(), 0) << boxes[i] << boxes[j];
  }
  // The explanation's strip shows the decision's final posteriors.
  const std::vector<RecognitionStrip::Bar> bars = painter.recognition_strip().Bars(5, {0}, true);
  ASSERT_EQ(bars.size(), 2u);
  EXPECT_DOUBLE_EQ(bars[1].posterior, 0.90);
  EXPECT_GT(PixelsOfColor(image, bars[1].filled, kMotionColor), bars[1].filled.area() / 3);
}

// A decision without a recognition (the box's: an easy case) gets no plot
// and its panel is the one drawn without any recognition in the demo.
TEST(OverlayRecognition, ADecisionWithoutARecognitionGetsNoPlot) {
  OverlayPainter recognized(WithTheBowlsRecognition(TinyDemo()));
  OverlayPainter plain(TinyDemo());
  const cv::Mat background = Background();
  cv::Mat a, b;
  recognized.DrawExplanation(1, &background, a);
  EXPECT_FALSE(recognized.recognition_plot());
  plain.DrawExplanation(1, &background, b);
  ASSERT_EQ(a.size(), b.size());
  const cv::Rect panel(kWidth, 0, a.cols - kWidth, a.rows);
  EXPECT_EQ(cv::norm(a(panel), b(panel), cv::NORM_INF), 0.0);
  // Its strip is empty.
  EXPECT_TRUE(recognized.recognition_strip().Bars(30, {1}, true).empty());
  EXPECT_EQ(PixelsOfColor(a, recognized.recognition_strip().Area(), kTaskColor, 40.0), 0);
  // The plot went with the explanation that had it.
  recognized.DrawExplanation(0, &background, a);
  EXPECT_TRUE(recognized.recognition_plot());
  recognized.DrawExplanation(1, &background, a);
  EXPECT_FALSE(recognized.recognition_plot());
}

// Many hypotheses with long names: every bar keeps to its cell, names are
// shortened to fit (or left out), never written over another's bar.
TEST(OverlayRecognition, LongNamesAreShortenedToTheirBars) {
  OverlayDemo demo = WithTheBowlsRecognition(TinyDemo());
  Recognition& r = *demo.decisions[0].recognition;
  RecognitionCurve task = r.curves[0];
  r.curves.clear();
  for (int k = 0; k < 4; ++k) {
    task.atom = "on_top_of_the_shelf_" + std::to_string(k) + "(bowl)";
    for (double& p : task.posterior) p = 0.1;
    r.curves.push_back(task);
  }
  RecognitionCurve motion = TheBowlsRecognition().curves[1];
  for (double& p : motion.posterior) p = 0.6;
  r.curves.push_back(motion);
  OverlayPainter painter(demo);
  const std::vector<RecognitionStrip::Bar> bars = painter.recognition_strip().Bars(12, {0});
  ASSERT_EQ(bars.size(), 5u);
  const double font = OverlayScale{kHeight / 480.0}.FontScale(0.34);
  for (size_t i = 0; i < bars.size(); ++i) {
    int baseline = 0;
    const std::string written = bars[i].value.empty() ? bars[i].label : bars[i].label + " " + bars[i].value;
    EXPECT_LE(cv::getTextSize(written, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width, bars[i].cell.width)
        << written;
    for (size_t j = i + 1; j < bars.size(); ++j) EXPECT_EQ((bars[i].cell & bars[j].cell).area(), 0);
  }
  EXPECT_THAT(bars[0].label, ::testing::EndsWith(".."));
  // A kind's colour stays its own: the plot sums the four task curves (0.4).
  EXPECT_NEAR(r.KindPosterior(HypothesisKind::kTask)[2], 0.4, 1e-12);
  cv::Mat image;
  const cv::Mat background = Background();
  painter.DrawExplanation(0, &background, image);
  ASSERT_TRUE(painter.recognition_plot());
}

// Two recognized segments at once share the strip: each its half, its
// object's colour along the top of its bars.
TEST(OverlayRecognition, OverlappingSegmentsShareTheStrip) {
  OverlayDemo demo = WithTheBowlsRecognition(TinyDemo());
  demo.segments[1].start_frame = 15;
  Recognition box = TheBowlsRecognition();
  box.start_frame = 15;
  box.end_frame = 36;
  box.frames = {15, 18, 24, 30, 33, 36};
  box.curves[0].atom = "in_storage(box)";
  box.recognized_frame.reset();
  box.recognized_fraction.reset();
  demo.decisions[1].recognition = box;
  demo = WithEvidence(std::move(demo));
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("recognition");
  OverlayPainter painter(demo, options);
  const RecognitionStrip& strip = painter.recognition_strip();
  const std::vector<RecognitionStrip::Bar> bars = strip.Bars(18, {0, 1});
  ASSERT_EQ(bars.size(), 4u);
  EXPECT_EQ(bars[0].segment, 0);
  EXPECT_EQ(bars[2].segment, 1);
  EXPECT_LT(bars[1].cell.br().x, kWidth / 2);
  EXPECT_GT(bars[2].cell.x, kWidth / 2);
  EXPECT_DOUBLE_EQ(bars[0].posterior, 0.15);  // the bowl's at frame 17
  EXPECT_DOUBLE_EQ(bars[2].posterior, 0.55);  // the box's at frame 18
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(18, &background, image);
  const cv::Rect top_row(0, strip.Area().y + 1, kWidth, 1);
  EXPECT_GT(PixelsOfColor(image, top_row & cv::Rect(0, 0, kWidth / 2, kHeight), ObjectColor(1)), kWidth / 4);
  EXPECT_GT(PixelsOfColor(image, top_row & cv::Rect(kWidth / 2, 0, kWidth / 2, kHeight), ObjectColor(2)), kWidth / 4);
  // Alone (frame 12), a segment has the whole strip and no edge.
  painter.DrawFrame(12, &background, image);
  EXPECT_GT(strip.Bars(12, {0})[1].cell.br().x, kWidth * 3 / 4);
  EXPECT_EQ(PixelsOfColor(image, top_row, ObjectColor(1)), 0);
}

// The strip is drawn within the layer's spans, as the rest of the overlay.
TEST(OverlayRecognition, TheLayerIsWhatDrawFrameLaysOverTheVideo) {
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()));
  const cv::Mat background = Background();
  OverlayLayer layer;
  for (int f : {0, 5, 12, 20, 21, 30}) {
    painter.DrawLayer(f, layer);
    ASSERT_TRUE(layer.TransparentOutsideSpans()) << "frame " << f;
    cv::Mat composited = background.clone();
    layer.CompositeOver(composited);
    cv::Mat drawn;
    painter.DrawFrame(f, &background, drawn);
    ASSERT_EQ(cv::norm(composited, drawn, cv::NORM_INF), 0.0) << "frame " << f;
  }
}

TEST(OverlayGolden, RecognizedFrameOverVideoFrame) {
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()));
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawFrame(12, &background, image);
  ExpectMatchesGolden(image, "overlay_frame12_recognition.png");
}

TEST(OverlayGolden, RecognizedExplanation) {
  OverlayPainter painter(WithTheBowlsRecognition(TinyDemo()));
  const cv::Mat background = Background();
  cv::Mat image;
  painter.DrawExplanation(0, &background, image);
  ExpectMatchesGolden(image, "overlay_explain0_recognition.png");
}

// A pose corrected by hand (`motive pose set`) gets a yellow dot in a dark
// ring on its object's trajectory, from its frame on; the frames before, and
// a demo without corrections, are drawn as without them (so the goldens,
// which have none, stay as they are).
TEST(OverlayCorrected, AYellowDotAtTheCorrectedPoseFromItsFrameOn) {
  constexpr int kCorrectedFrame = 12;
  OverlayOptions options;
  options.layers = OverlayLayers::Parse("trajectories");
  OverlayDemo corrected = TinyDemo();
  PoseSample& sample = corrected.tracks.tracks[0].samples[kCorrectedFrame];
  sample.X_WO = At(0.30, 0.22);  // off the bowl's observed path
  sample.corrected = true;
  corrected = WithEvidence(std::move(corrected));
  OverlayDemo plain = corrected;
  plain.tracks.tracks[0].samples[kCorrectedFrame].corrected = false;
  OverlayPainter with(std::move(corrected), options), without(std::move(plain), options);
  const cv::Mat background = Background();
  const Eigen::Vector2d at = Pixel(with, kCorrectedFrame, Eigen::Vector3d(0.30, 0.22, 0.0));
  const cv::Scalar yellow = CorrectedColor();
  for (int f : {kCorrectedFrame, kCorrectedFrame + 5, 39}) {
    cv::Mat image, reference;
    with.DrawFrame(f, &background, image);
    without.DrawFrame(f, &background, reference);
    EXPECT_GE(PixelsNear(image, at, 2, yellow, 40.0), 4) << "no yellow dot at the corrected pose in frame " << f;
    EXPECT_EQ(PixelsNear(reference, at, 6, yellow, 80.0), 0) << "frame " << f;
  }
  for (int f : {0, kCorrectedFrame - 1}) {
    cv::Mat image, reference;
    with.DrawFrame(f, &background, image);
    without.DrawFrame(f, &background, reference);
    EXPECT_EQ(cv::norm(image, reference, cv::NORM_INF), 0.0) << "frame " << f << " differs before the correction";
  }
  // Without the trajectories layer there is no dot.
  OverlayOptions off;
  off.layers = OverlayLayers::Parse("regions");
  OverlayPainter hidden(with.demo(), off);
  cv::Mat image;
  hidden.DrawFrame(kCorrectedFrame, &background, image);
  EXPECT_EQ(PixelsNear(image, at, 6, yellow, 80.0), 0);
  // The colour is none of an object's or a decision's.
  for (int obj_id = 0; obj_id < 10; ++obj_id) EXPECT_GT(cv::norm(ObjectColor(obj_id) - yellow), 80.0) << obj_id;
  for (const char* d : {"task", "motion", "none", ""}) EXPECT_GT(cv::norm(DecisionColor(d) - yellow), 80.0) << d;
}

}  // namespace
}  // namespace motive
