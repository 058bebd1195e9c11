// render, explain --png and export video on a small generated sample with
// video (one demo at 160×120, reasoned with a short planner budget): the
// files come out with the source's size, frame count and rate; bad requests
// fail with one line and write nothing.
#include "common/mini_bundle.h"
#include "common/run_motive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::CommandResult;
using testing::RunExecutable;

// The reasoned one-demo sample with video, built once per motive binary.
struct VideoSample {
  fs::path db;
  fs::path video;
};

VideoSample CachedVideoSample() {
  const fs::path cache = testing::CachedCommands("kitchen_video1", "the video sample", [](const fs::path& folder) {
    const std::string data = (folder / "kitchen").string(), db = (folder / "kitchen.db").string();
    return std::vector<std::vector<std::string>>{
        {"samples", "kitchen", "--out", data, "--max-demos", "1", "--demos-per-task", "1", "--width", "160", "--height",
         "120"},
        {"import", data, "--db", db},
        {"reason", "--all", "--db", db, "--set", "planner_iterations=300"}};
  });
  return {cache / "kitchen.db", cache / "kitchen" / "demos" / "000001" / "rgb.mp4"};
}

class OverlayCli : public ::testing::Test {
 protected:
  void SetUp() override {
    sample_ = CachedVideoSample();
    dir_ = testing::MakeTempDir("overlay_cli");
  }
  CommandResult Run(std::vector<std::string> args) {
    args.push_back("--db");
    args.push_back(sample_.db.string());
    return RunExecutable(args, dir_);
  }
  std::vector<fs::path> Outputs() const {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name != "stdout.txt" && name != "stderr.txt") files.push_back(entry.path().filename());
    }
    std::sort(files.begin(), files.end());
    return files;
  }
  VideoSample sample_;
  fs::path dir_;
};

int CountFrames(const fs::path& path) {
  cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
  int frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++frames;
  return frames;
}

TEST_F(OverlayCli, RenderWritesAPictureOfTheVideoSize) {
  const fs::path png = dir_ / "frame.png";
  const CommandResult r = Run({"render", "000001", "--frame", "40", "-o", png.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat image = cv::imread(png.string());
  EXPECT_EQ(image.cols, 160);
  EXPECT_EQ(image.rows, 120);
  const CommandResult plain = Run({"render", "000001", "--frame", "40", "--layers", "none", "-o", (dir_ / "plain.png").string()});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_GT(cv::norm(image, cv::imread((dir_ / "plain.png").string()), cv::NORM_L1), 0.0);
  // The rejected observations are a layer of their own, named like the others.
  const CommandResult rejected =
      Run({"render", "000001", "--frame", "40", "--layers", "rejected,timeline", "-o", (dir_ / "rejected.png").string()});
  ASSERT_EQ(rejected.code, 0) << rejected.err;
  const CommandResult unknown =
      Run({"render", "000001", "--frame", "40", "--layers", "rejects", "-o", (dir_ / "unknown.png").string()});
  EXPECT_NE(unknown.code, 0);
  EXPECT_THAT(unknown.err, HasSubstr("poses, rejected, labels"));
}

TEST_F(OverlayCli, ExplainPngDrawsTheSegment) {
  const fs::path png = dir_ / "explain.png";
  const CommandResult r = Run({"explain", "000001", "0", "--png", png.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Decision:"));
  EXPECT_THAT(r.err, HasSubstr("wrote " + png.string()));
  // The sample's 160×120 picture, with the numbers in a panel beside it.
  const cv::Mat picture = cv::imread(png.string());
  EXPECT_GT(picture.cols, 160 + 100);
  EXPECT_GE(picture.rows, 120);
}

TEST_F(OverlayCli, ExportVideoHasTheSourceFramesAndRate) {
  const fs::path out = dir_ / "overlay.mp4";
  const CommandResult r = Run({"export", "video", "000001", "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  cv::VideoCapture source(sample_.video.string(), cv::CAP_FFMPEG);
  const int source_frames = CountFrames(sample_.video);
  EXPECT_GT(source_frames, 0);
  EXPECT_EQ(CountFrames(out), source_frames);
  cv::VideoCapture written(out.string(), cv::CAP_FFMPEG);
  EXPECT_NEAR(written.get(cv::CAP_PROP_FPS), source.get(cv::CAP_PROP_FPS), 1e-6);
  EXPECT_EQ(written.get(cv::CAP_PROP_FRAME_WIDTH), 160);
  EXPECT_EQ(written.get(cv::CAP_PROP_FRAME_HEIGHT), 120);

  const fs::path folder = dir_ / "videos";
  const CommandResult all = Run({"export", "video", "--all", "--out-dir", folder.string(), "--layers", "timeline"});
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(CountFrames(folder / "000001.mp4"), source_frames);
}

// --crf is H.264's quality: a lower value keeps more detail in more bytes.
TEST_F(OverlayCli, ExportVideoCrfTradesSizeForDetail) {
  const fs::path fine = dir_ / "fine.mp4", coarse = dir_ / "coarse.mp4";
  const CommandResult a = Run({"export", "video", "000001", "-o", fine.string(), "--codec", "avc1", "--crf", "12"});
  ASSERT_EQ(a.code, 0) << a.err;
  const CommandResult b = Run({"export", "video", "000001", "-o", coarse.string(), "--codec", "avc1", "--crf", "40"});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_GT(fs::file_size(fine), 2 * fs::file_size(coarse));
  EXPECT_EQ(CountFrames(fine), CountFrames(coarse));
  const CommandResult bad = Run({"export", "video", "000001", "-o", (dir_ / "bad.mp4").string(), "--crf", "52"});
  EXPECT_NE(bad.code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "bad.mp4"));
}

TEST_F(OverlayCli, BadRequestsFailWithOneLineAndWriteNothing) {
  const fs::path png = dir_ / "out.png";
  const struct {
    std::vector<std::string> args;
    std::string says;
  } cases[] = {
      {{"render", "999999", "--frame", "1", "-o", png.string()}, "no demo \"999999\""},
      {{"render", "000001", "--frame", "100000", "-o", png.string()}, "frame 100000 is outside demo 000001"},
      {{"explain", "000001", "999", "--png", png.string()}, "segments"},
      {{"export", "video", "999999", "-o", (dir_ / "out.mp4").string()}, "no demo \"999999\""},
  };
  for (const auto& c : cases) {
    const CommandResult r = Run(c.args);
    EXPECT_EQ(r.code, 1) << c.args[0] << " " << c.args[1];
    EXPECT_THAT(r.err, HasSubstr(c.says));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // What the request itself gets wrong is a usage error (exit 2), found before the project is read.
  const struct {
    std::vector<std::string> args;
    std::string says;
  } usage_errors[] = {
      {{"render", "000001", "--frame", "1", "--layers", "paths,hull", "-o", png.string()},
       "render: unknown overlay layer \"hull\""},
      {{"render", "000001", "--frame", "1", "-o", (dir_ / "out.jpg").string()},
       "render: " + (dir_ / "out.jpg").string() + ": the picture's name must end in .png"},
      {{"explain", "000001", "0", "--png", (dir_ / "out.jpg").string()},
       "explain: " + (dir_ / "out.jpg").string() + ": the picture's name must end in .png"},
      {{"export", "video", "000001", "-o", (dir_ / "out.avi").string()},
       "export video: " + (dir_ / "out.avi").string() + ": the video's name must end in .mp4"},
  };
  for (const auto& c : usage_errors) {
    const CommandResult r = Run(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0] << " " << c.args[1];
    EXPECT_EQ(r.err.rfind("motive: " + c.says, 0), 0u) << r.err;
  }
  EXPECT_TRUE(Outputs().empty());

  // An existing output is kept unless --force.
  testing::WriteFile(png, "mine");
  testing::WriteFile(dir_ / "out.mp4", "mine");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"render", "000001", "--frame", "1", "-o", png.string()},
           {"explain", "000001", "0", "--png", png.string()},
           {"export", "video", "000001", "-o", (dir_ / "out.mp4").string()}}) {
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 1) << args[0];
    EXPECT_THAT(r.err, HasSubstr("--force"));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(testing::ReadFile(png), "mine");
  EXPECT_EQ(testing::ReadFile(dir_ / "out.mp4"), "mine");
  EXPECT_EQ(Outputs(), (std::vector<fs::path>{"out.mp4", "out.png"}));
  const CommandResult forced = Run({"render", "000001", "--frame", "1", "-o", png.string(), "--force"});
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(cv::imread(png.string()).cols, 160);
}

}  // namespace
}  // namespace motive
