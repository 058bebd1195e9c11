// Overlay videos and pictures of a stored demo: every source frame comes out
// once, in order, at the source's rate and size (OpenCV and, where
// installed, ffprobe agree); demos without video get the rendered scene; bad
// requests fail and leave nothing behind.
#include "exporters/overlay_video.h"

#include "exporters/mp4_writer.h"
#include "exporters/video_reader.h"

#include "common/mini_bundle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kFrames = 24;
constexpr double kFps = 10.0;

// Frame f of the source video is a flat grey whose level encodes f, 10
// levels apart, so a frame that comes out in the wrong place is seen (two
// lossy encodings move a level by up to about 4).
int GreyOfFrame(int frame) { return 15 + 10 * frame; }

void WriteSourceVideo(const fs::path& path, int frames) {
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), kFps,
                         cv::Size(kWidth, kHeight));
  ASSERT_TRUE(writer.isOpened());
  for (int f = 0; f < frames; ++f) writer.write(cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar::all(GreyOfFrame(f))));
}

struct Project {
  fs::path dir;
  std::unique_ptr<Database> db;
  DemoRecord with_video, without_video;
  RunRecord run;
};

Eigen::Isometry3d At(double x, double y) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(x, y, 0.0);
  return X_WO;
}

// Frame f of the source as PNG pictures rgb/000000.png, ... (the image
// sequences of FORMATS.md), written by OpenCV.
void WriteSourceImages(const fs::path& folder, int frames) {
  fs::create_directories(folder);
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    ASSERT_TRUE(cv::imwrite((folder / name).string(), cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar::all(GreyOfFrame(f)))));
  }
}

enum class Source { kVideo, kImages };

// Two demos of one bowl moved across a small table, one with a video (an
// MP4, or an image sequence).
Project MakeProject(int video_frames = kFrames, Source source = Source::kVideo) {
  Project p;
  p.dir = testing::MakeTempDir("overlay_video");
  p.db = Database::Open((p.dir / "project.db").string(), Database::Mode::kCreate);
  Domain domain;
  domain.name = "tiny";
  domain.table_min = Eigen::Vector2d(0.0, 0.0);
  domain.table_max = Eigen::Vector2d(1.0, 0.6);
  domain.regions = {{"workspace", {{0.05, 0.05}, {0.55, 0.05}, {0.55, 0.55}, {0.05, 0.55}}},
                    {"storage", {{0.70, 0.05}, {0.95, 0.05}, {0.95, 0.55}, {0.70, 0.55}}}};
  domain.region_predicates = {{"in_workspace", {"workspace"}}, {"in_storage", {"storage"}}};
  ObjectModel bowl;
  bowl.name = "bowl";
  bowl.obj_id = 1;
  bowl.mesh = testing::BoxMesh(0.08, 0.08, 0.05);
  domain.objects = {bowl};

  CameraFrame camera;
  camera.K << 140.0, 0.0, 79.5, 0.0, 140.0, 59.5, 0.0, 0.0, 1.0;
  const Eigen::Vector3d eye(0.5, -0.55, 0.75), target(0.5, 0.3, 0.0);
  const Eigen::Vector3d z_C = (target - eye).normalized();
  const Eigen::Vector3d x_C = z_C.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x_C, z_C.cross(x_C), z_C;
  X_WC.translation() = eye;
  camera.X_CW = X_WC.inverse();
  DemoCamera demo_camera;
  demo_camera.frames = {camera};
  demo_camera.width = kWidth;
  demo_camera.height = kHeight;

  DemoTracks tracks;
  tracks.num_frames = kFrames;
  tracks.fps = kFps;
  ObjectTrack track;
  track.obj_id = 1;
  for (int f = 0; f < kFrames; ++f)
    track.samples.push_back({At(0.2 + 0.6 * std::clamp((f - 4) / 14.0, 0.0, 1.0), 0.3), 1.0, PoseStatus::kObserved});
  tracks.tracks = {track};

  Transaction tx(*p.db);
  p.db->WriteDomain(domain, "{}", "0");
  for (int k = 0; k < 2; ++k) {
    DemoRecord demo;
    demo.info.id = k == 0 ? "000001" : "000002";
    demo.info.fps = kFps;
    demo.info.num_frames = kFrames;
    demo.width = kWidth;
    demo.height = kHeight;
    demo.pose_source = "gt";
    if (k == 0) demo.info.video = "rgb.mp4";
    demo.id = p.db->WriteDemo(demo);
    p.db->WriteCamera(demo.id, demo_camera);
    p.db->WriteTracks(demo.id, tracks);
    if (k == 0 && source == Source::kImages) {
      const fs::path images = p.dir / "rgb";
      WriteSourceImages(images, video_frames);
      p.db->WriteVideo(demo.id, {images.string(), "0", kFrames, kFps, kWidth, kHeight, "images"});
      p.with_video = demo;
    } else if (k == 0) {
      const fs::path video = p.dir / "rgb.mp4";
      WriteSourceVideo(video, video_frames);
      p.db->WriteVideo(demo.id, {video.string(), "0", kFrames, kFps, kWidth, kHeight, "mp4v"});
      p.with_video = demo;
    } else {
      p.without_video = demo;
    }
  }
  RunRecord run;
  run.method = "ours";
  run.status = "complete";
  run.id = p.db->WriteRun(run);
  p.run = run;
  for (const DemoRecord* demo : {&p.with_video, &p.without_video}) {
    Segment segment{0, 1, 4, 18, SegmentOrigin::kAutomatic, 0};
    const int64_t id = p.db->InsertSegment(demo->id, segment);
    SegmentDecision decision;
    decision.segment_index = 0;
    decision.task_predicates = {"in_storage(bowl)"};
    decision.intended = decision.task_predicates;
    decision.decision = "task";
    p.db->WriteDecision(run.id, id, 0, decision, {id});
  }
  tx.Commit();
  return p;
}

struct Probe {
  int frames = 0;
  double fps = 0;
  int width = 0, height = 0;
};

Probe ProbeWithOpenCv(const fs::path& path) {
  cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
  Probe probe;
  if (!capture.isOpened()) return probe;
  probe.fps = capture.get(cv::CAP_PROP_FPS);
  probe.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  probe.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  cv::Mat frame;
  while (capture.read(frame)) ++probe.frames;
  return probe;
}

bool HaveFfprobe() { return std::system("command -v ffprobe > /dev/null 2>&1") == 0; }

nlohmann::json Ffprobe(const fs::path& path) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,r_frame_rate,width,height -of json '" + path.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (pipe != nullptr && fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  if (pipe != nullptr) pclose(pipe);
  return nlohmann::json::parse(text);
}

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(OverlayVideo, EveryFrameAtTheSourceRateAndSize) {
  Project p = MakeProject();
  const fs::path out = p.dir / "overlay.mp4";
  int progress = 0;
  OverlayVideoOptions options;
  options.on_frame = [&] { ++progress; };
  const OverlayVideoResult result = ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
  EXPECT_EQ(result.frames, kFrames);
  EXPECT_EQ(progress, kFrames);
  EXPECT_TRUE(result.video_background);
  EXPECT_TRUE(result.codec == "avc1" || result.codec == "mp4v") << result.codec;

  const Probe probe = ProbeWithOpenCv(out);
  EXPECT_EQ(probe.frames, kFrames);
  EXPECT_NEAR(probe.fps, kFps, 1e-6);
  EXPECT_EQ(probe.width, kWidth);
  EXPECT_EQ(probe.height, kHeight);
  if (!HaveFfprobe()) GTEST_SKIP() << "ffprobe is not installed; checked with OpenCV only";
  const nlohmann::json stream = Ffprobe(out).at("streams").at(0);
  EXPECT_EQ(std::stoi(stream.at("nb_read_frames").get<std::string>()), kFrames);
  EXPECT_EQ(stream.at("r_frame_rate").get<std::string>(), "10/1");
  EXPECT_EQ(stream.at("width").get<int>(), kWidth);
  EXPECT_EQ(stream.at("height").get<int>(), kHeight);
}

// Frame f of the output is drawn over frame f of the source: no frame is
// dropped, doubled or shifted, from a video or from an image sequence.
class OverlaySources : public ::testing::TestWithParam<Source> {};

TEST_P(OverlaySources, FramesStayMatchedToTheirPoseFrames) {
  Project p = MakeProject(kFrames, GetParam());
  const fs::path out = p.dir / "plain.mp4";
  OverlayVideoOptions options;
  options.layers = OverlayLayers::None();
  ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
  cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
  cv::Mat frame;
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(capture.read(frame)) << f;
    EXPECT_NEAR(cv::mean(frame)[1], GreyOfFrame(f), 4.9) << "frame " << f;
  }
  EXPECT_FALSE(capture.read(frame));
}

TEST_P(OverlaySources, OnePictureIsTheSequentiallyDecodedFrame) {
  Project p = MakeProject(kFrames, GetParam());
  for (int f : {0, 7, kFrames - 1}) {
    const cv::Mat plain = RenderOverlayFrame(*p.db, p.with_video, &p.run, f, OverlayLayers::None());
    EXPECT_NEAR(cv::mean(plain)[1], GreyOfFrame(f), 4.9) << "frame " << f;
    const cv::Mat drawn = RenderOverlayFrame(*p.db, p.with_video, &p.run, f, OverlayLayers{});
    EXPECT_GT(cv::norm(drawn, plain, cv::NORM_L1), 0.0);
  }
}

// The video's frames are the pictures of the same frames (render), up to
// the codec: composited straight onto the decoded Y'CbCr planes from a
// video, through BGR from an image sequence.
TEST_P(OverlaySources, ExportedFramesAreTheRenderedPictures) {
  Project p = MakeProject(kFrames, GetParam());
  const fs::path out = p.dir / "drawn.mp4";
  OverlayVideoOptions options;
  options.crf = 12;  // fine enough to compare the drawing, not the codec
  const OverlayVideoResult result = ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
  EXPECT_EQ(result.yuv_passthrough, GetParam() == Source::kVideo);
  cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
  cv::Mat frame;
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(capture.read(frame)) << f;
    if (f != 0 && f != 6 && f != 12 && f != kFrames - 1) continue;
    const cv::Mat picture = RenderOverlayFrame(*p.db, p.with_video, &p.run, f, OverlayLayers{});
    ASSERT_EQ(picture.size(), frame.size());
    // A frame one off would be 10 grey levels off (28 dB); an overlay left
    // out or misplaced, lower still. (Through BGR the frames lose a little
    // more to the colour conversion: 33-35 dB, against 35-38 over planes.)
    EXPECT_GT(cv::PSNR(picture, frame), 32.0) << "frame " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(OverlayVideo, OverlaySources, ::testing::Values(Source::kVideo, Source::kImages),
                         [](const auto& info) { return info.param == Source::kVideo ? "Mp4" : "ImageSequence"; });

// The source's colour tags (here BT.709) go on the output, whose overlay
// was converted with that matrix; the video's own levels are kept.
TEST(OverlayVideo, KeepsTheSourcesColourTags) {
  Project p = MakeProject();
  const fs::path source = p.dir / "rgb.mp4";
  {
    Mp4WriterSettings settings;
    settings.codec = "avc1";
    settings.width = kWidth;
    settings.height = kHeight;
    settings.fps = kFps;
    settings.colour = VideoColour{1, 1, 1};
    Mp4Writer writer(source.string(), settings);
    for (int f = 0; f < kFrames; ++f) {
      Yuv420Frame frame;
      frame.y = cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(16 + GreyOfFrame(f) * 219 / 255));
      frame.u = cv::Mat(kHeight / 2, kWidth / 2, CV_8UC1, cv::Scalar(128));
      frame.v = cv::Mat(kHeight / 2, kWidth / 2, CV_8UC1, cv::Scalar(128));
      writer.WriteYuv420(frame);
    }
    writer.Finish();
  }
  const fs::path out = p.dir / "tagged.mp4";
  OverlayVideoOptions options;
  options.layers = OverlayLayers::Parse("timeline");
  const OverlayVideoResult result = ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
  EXPECT_TRUE(result.yuv_passthrough);
  VideoReader reader(out.string());
  EXPECT_EQ(reader.colour().matrix, 1);
  EXPECT_EQ(reader.colour().primaries, 1);
  EXPECT_EQ(reader.colour().transfer, 1);
  Yuv420Frame frame;
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(reader.ReadYuv420(frame)) << f;
    // Above the timeline strip the video is as it was.
    const cv::Mat top = frame.y(cv::Rect(0, 0, kWidth, kHeight / 2));
    EXPECT_NEAR(cv::mean(top)[0], 16 + GreyOfFrame(f) * 219 / 255, 2.0) << "frame " << f;
  }
}

// Videos that are not limited-range 4:2:0 (4:4:4, full range) go through
// BGR: the frames are the same, only not composited on their planes.
TEST(OverlayVideo, OtherPixelFormatsGoThroughBgr) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg is not installed";
  for (const std::string format : {"yuv444p", "yuvj420p"}) {
    Project p = MakeProject();
    const fs::path source = p.dir / "rgb.mp4";
    const fs::path converted = p.dir / "converted.mp4";
    ASSERT_EQ(std::system(("ffmpeg -nostdin -v error -y -i '" + source.string() + "' -c:v libx264 -crf 10 -pix_fmt " +
                           format + " '" + converted.string() + "'")
                              .c_str()),
              0);
    fs::rename(converted, source);
    const fs::path out = p.dir / "overlay.mp4";
    OverlayVideoOptions options;
    options.layers = OverlayLayers::None();
    const OverlayVideoResult result = ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
    EXPECT_FALSE(result.yuv_passthrough) << format;
    EXPECT_EQ(result.frames, kFrames) << format;
    cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
    cv::Mat frame;
    for (int f = 0; f < kFrames; ++f) {
      ASSERT_TRUE(capture.read(frame)) << format << " frame " << f;
      EXPECT_NEAR(cv::mean(frame)[1], GreyOfFrame(f), 4.9) << format << " frame " << f;
    }
  }
}

TEST(OverlayVideo, DemoWithoutVideoGetsTheRenderedScene) {
  Project p = MakeProject();
  const fs::path out = p.dir / "rendered.mp4";
  const OverlayVideoResult result = ExportOverlayVideo(*p.db, p.without_video, nullptr, out.string(), {});
  EXPECT_FALSE(result.video_background);
  const Probe probe = ProbeWithOpenCv(out);
  EXPECT_EQ(probe.frames, kFrames);
  EXPECT_NEAR(probe.fps, kFps, 1e-6);
  EXPECT_EQ(probe.width, kWidth);
  // The table is drawn: the middle of the picture is not the clear colour.
  cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
  cv::Mat frame;
  ASSERT_TRUE(capture.read(frame));
  const cv::Vec3b centre = frame.at<cv::Vec3b>(kHeight / 2, kWidth / 2);
  EXPECT_GT(cv::norm(cv::Vec3d(centre) - cv::Vec3d(235, 235, 235)), 20.0);
}

TEST(OverlayVideo, BadRequestsWriteNothing) {
  Project p = MakeProject();
  const auto before = FilesIn(p.dir);
  const fs::path existing = p.dir / "taken.mp4";
  testing::WriteFile(existing, "not a video");
  try {
    ExportOverlayVideo(*p.db, p.with_video, &p.run, existing.string(), {});
    FAIL() << "an existing file was overwritten";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("--force"));
  }
  EXPECT_EQ(testing::ReadFile(existing), "not a video");
  EXPECT_THROW(ExportOverlayVideo(*p.db, p.with_video, &p.run, (p.dir / "overlay.avi").string(), {}),
               std::runtime_error);
  EXPECT_THROW(RenderOverlayFrame(*p.db, p.with_video, &p.run, kFrames, {}), std::out_of_range);
  fs::remove(existing);
  EXPECT_EQ(FilesIn(p.dir), before);

  // --force replaces it.
  testing::WriteFile(existing, "not a video");
  OverlayVideoOptions force;
  force.force = true;
  ExportOverlayVideo(*p.db, p.with_video, &p.run, existing.string(), force);
  EXPECT_EQ(ProbeWithOpenCv(existing).frames, kFrames);
}

TEST(OverlayVideo, AShortImageSequenceFailsToo) {
  Project p = MakeProject(kFrames - 3, Source::kImages);
  try {
    ExportOverlayVideo(*p.db, p.with_video, &p.run, (p.dir / "overlay.mp4").string(), {});
    FAIL() << "an image sequence shorter than its poses was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ended after 21 frames"));
  }
  EXPECT_FALSE(fs::exists(p.dir / "overlay.mp4"));
}

TEST(OverlayVideo, AShortVideoFailsAndLeavesNoPartialFile) {
  Project p = MakeProject(kFrames - 4);
  const auto before = FilesIn(p.dir);
  try {
    ExportOverlayVideo(*p.db, p.with_video, &p.run, (p.dir / "overlay.mp4").string(), {});
    FAIL() << "a video shorter than its poses was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ended after 20 frames"));
  }
  EXPECT_EQ(FilesIn(p.dir), before);
}

// Red, by a margin no lossy encoding of a grey frame reaches.
bool IsRed(const cv::Vec3b& bgr) { return bgr[2] > 150 && bgr[2] > bgr[1] + 80 && bgr[2] > bgr[0] + 80; }

int RedPixelsNear(const cv::Mat& image, const Eigen::Vector2d& uv, int radius) {
  int red = 0;
  for (int v = std::max(0, cvRound(uv.y()) - radius); v <= std::min(image.rows - 1, cvRound(uv.y()) + radius); ++v)
    for (int u = std::max(0, cvRound(uv.x()) - radius); u <= std::min(image.cols - 1, cvRound(uv.x()) + radius); ++u)
      red += IsRed(image.at<cv::Vec3b>(v, u)) ? 1 : 0;
  return red;
}

// An observation the track filter rejected, stored with the poses, is drawn
// (the rejected layer) in the picture and the video of its frame, where the
// tracker put it, and not in the other frames.
TEST(OverlayVideo, StoredRejectionsAreDrawnInTheirFrame) {
  Project p = MakeProject();
  constexpr int kRejectedFrame = 10;
  DemoTracks tracks = p.db->ReadTracks(p.with_video.id);
  ObjectTrack& bowl = tracks.tracks.at(0);
  ASSERT_EQ(bowl.obj_id, 1);
  bowl.samples[kRejectedFrame].status = PoseStatus::kInterpolated;
  RejectedPose rejected;
  rejected.frame = kRejectedFrame;
  rejected.X_WO = At(0.5, 0.5);
  rejected.score = 0.3;
  rejected.reason = "0.20 m from the robust fit of its neighbours (allowed 0.04 m)";
  bowl.rejected = {rejected};
  p.db->WriteTracks(p.with_video.id, tracks);
  ASSERT_EQ(p.db->ReadTracks(p.with_video.id).tracks.at(0).rejected.size(), 1u);

  const auto uv = ProjectToPixel(p.db->ReadCamera(p.with_video.id).At(kRejectedFrame), Eigen::Vector3d(0.5, 0.5, 0.0));
  ASSERT_TRUE(uv);
  const OverlayLayers only = OverlayLayers::Parse("rejected");
  const cv::Mat drawn = RenderOverlayFrame(*p.db, p.with_video, &p.run, kRejectedFrame, only);
  EXPECT_GE(RedPixelsNear(drawn, *uv, 2), 3);
  EXPECT_EQ(RedPixelsNear(RenderOverlayFrame(*p.db, p.with_video, &p.run, kRejectedFrame, OverlayLayers::None()), *uv, 6), 0);
  const cv::Mat before = RenderOverlayFrame(*p.db, p.with_video, &p.run, kRejectedFrame - 1, only);
  EXPECT_EQ(cv::norm(before, RenderOverlayFrame(*p.db, p.with_video, &p.run, kRejectedFrame - 1, OverlayLayers::None()),
                     cv::NORM_INF),
            0.0);

  OverlayVideoOptions options;
  options.layers = only;
  const fs::path out = p.dir / "rejected.mp4";
  ExportOverlayVideo(*p.db, p.with_video, &p.run, out.string(), options);
  cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  cv::Mat frame;
  int frames = 0;
  for (int f = 0; f < kFrames && capture.read(frame); ++f, ++frames) {
    if (f == kRejectedFrame) {
      EXPECT_GE(RedPixelsNear(frame, *uv, 2), 2) << "frame " << f;
    } else if (f < kRejectedFrame) {
      EXPECT_EQ(RedPixelsNear(frame, *uv, 8), 0) << "frame " << f;
    }
  }
  EXPECT_EQ(frames, kFrames);
}

TEST(OverlayPng, RefusesToOverwriteWithoutForce) {
  const fs::path dir = testing::MakeTempDir("overlay_png");
  const fs::path png = dir / "frame.png";
  const cv::Mat image(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  WritePngFile(png.string(), image, false);
  EXPECT_EQ(cv::imread(png.string()).at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  EXPECT_THROW(WritePngFile(png.string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(9)), false), std::runtime_error);
  EXPECT_EQ(cv::imread(png.string()).at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  WritePngFile(png.string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(9)), true);
  EXPECT_EQ(cv::imread(png.string()).at<cv::Vec3b>(0, 0), cv::Vec3b(9, 9, 9));
  EXPECT_THROW(WritePngFile((dir / "frame.jpg").string(), image, false), std::runtime_error);
  EXPECT_EQ(FilesIn(dir), std::vector<fs::path>{"frame.png"});
}

}  // namespace
}  // namespace motive
