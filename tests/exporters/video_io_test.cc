// motive's own video and picture I/O (exporters/mp4_writer, video_reader,
// png_io), checked against OpenCV's readers and writers and, where
// installed, ffprobe: frame counts, rates, sizes, pixel levels, and a clear
// error naming the file for everything they cannot do.
#include "exporters/mp4_writer.h"
#include "exporters/png_io.h"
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
using ::testing::StartsWith;

bool HaveTool(const char* name) { return std::system((std::string("command -v ") + name + " > /dev/null 2>&1").c_str()) == 0; }

std::string Output(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (pipe != nullptr && fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  if (pipe != nullptr) pclose(pipe);
  return text;
}

nlohmann::json FfprobeStream(const fs::path& path) {
  return nlohmann::json::parse(Output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                      "stream=codec_name,pix_fmt,nb_read_frames,r_frame_rate,width,height -of json '" +
                                      path.string() + "'"))
      .at("streams")
      .at(0);
}

// Frame f is a flat colour whose levels encode f, far enough apart that a
// frame out of place is seen after lossy coding.
cv::Scalar ColourOfFrame(int f) { return cv::Scalar(20 + 9 * f, 200 - 7 * f, 60 + 5 * f); }

cv::Mat FrameOf(int f, int width, int height) { return cv::Mat(height, width, CV_8UC3, ColourOfFrame(f)); }

void ExpectColour(const cv::Mat& image, int f, const std::string& where) {
  const cv::Scalar mean = cv::mean(image);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], ColourOfFrame(f)[c], 4.0) << where << " frame " << f << " channel " << c;
}

void WriteFrames(const fs::path& path, Mp4WriterSettings settings, int frames) {
  Mp4Writer writer(path.string(), settings);
  for (int f = 0; f < frames; ++f) writer.Write(FrameOf(f, settings.width, settings.height));
  writer.Finish();
  EXPECT_EQ(writer.frames(), frames);
}

Mp4WriterSettings Settings(const std::string& codec, int width, int height, double fps) {
  Mp4WriterSettings settings;
  settings.codec = codec;
  settings.width = width;
  settings.height = height;
  settings.fps = fps;
  return settings;
}

TEST(Mp4Writer, EveryFrameInOrderAtAFractionalRate) {
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  const fs::path out = dir / "out.mp4";
  WriteFrames(out, Settings("auto", 64, 48, 30000.0 / 1001.0), 20);

  cv::VideoCapture capture(out.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 29.97, 0.01);
  cv::Mat frame;
  for (int f = 0; f < 20; ++f) {
    ASSERT_TRUE(capture.read(frame)) << f;
    EXPECT_EQ(frame.size(), cv::Size(64, 48));
    ExpectColour(frame, f, "OpenCV");
  }
  EXPECT_FALSE(capture.read(frame));
  if (!HaveTool("ffprobe")) GTEST_SKIP() << "ffprobe is not installed; checked with OpenCV only";
  const nlohmann::json stream = FfprobeStream(out);
  EXPECT_EQ(stream.at("r_frame_rate"), "30000/1001");
  EXPECT_EQ(stream.at("nb_read_frames"), "20");
  EXPECT_EQ(stream.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(stream.at("codec_name"), HaveMp4Encoder("avc1") ? "h264" : "mpeg4");
}

TEST(Mp4Writer, Mpeg4PartTwoOnRequest) {
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  const fs::path out = dir / "out.mp4";
  Mp4Writer writer(out.string(), Settings("mp4v", 32, 32, 10.0));
  EXPECT_EQ(writer.codec(), "mp4v");
  for (int f = 0; f < 12; ++f) writer.Write(FrameOf(f, 32, 32));
  writer.Finish();
  const VideoInfo info = ProbeVideo(out.string());
  EXPECT_EQ(info.codec, "mp4v");
  EXPECT_EQ(info.frame_count, 12);
  EXPECT_DOUBLE_EQ(info.fps, 10.0);
}

// x264 in 4:2:0 needs even sizes; an odd camera keeps its size in 4:4:4.
TEST(Mp4Writer, AnOddSizeKeepsItsSize) {
  if (!HaveMp4Encoder("avc1")) GTEST_SKIP() << "this libavcodec has no libx264";
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  const fs::path out = dir / "odd.mp4";
  WriteFrames(out, Settings("avc1", 65, 49, 25.0), 6);
  VideoReader reader(out.string());
  cv::Mat frame;
  for (int f = 0; f < 6; ++f) {
    ASSERT_TRUE(reader.Read(frame)) << f;
    EXPECT_EQ(frame.size(), cv::Size(65, 49));
    ExpectColour(frame, f, "odd size");
  }
  EXPECT_FALSE(reader.Read(frame));
}

// The samples rely on it: a fixed thread count gives the same bytes.
TEST(Mp4Writer, TheSameFramesGiveTheSameBytes) {
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  Mp4WriterSettings settings = Settings("auto", 64, 48, 30.0);
  settings.threads = 2;
  cv::Mat noise(48, 64, CV_8UC3);
  for (const char* name : {"a.mp4", "b.mp4"}) {
    cv::RNG rng(7);
    Mp4Writer writer((dir / name).string(), settings);
    for (int f = 0; f < 30; ++f) {
      rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
      writer.Write(noise);
    }
    writer.Finish();
  }
  EXPECT_EQ(testing::ReadFile(dir / "a.mp4"), testing::ReadFile(dir / "b.mp4"));
}

TEST(Mp4Writer, RefusesWhatItCannotWriteNamingTheFile) {
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  const std::string out = (dir / "out.mp4").string();
  const auto error_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "<no error>";
  };
  EXPECT_THAT(error_of([&] { Mp4Writer(out, Settings("mp4v", 33, 32, 10.0)); }), HasSubstr("even width and height"));
  EXPECT_THAT(error_of([&] { Mp4Writer(out, Settings("h265", 32, 32, 10.0)); }), HasSubstr("unknown codec \"h265\""));
  EXPECT_THAT(error_of([&] { Mp4Writer(out, Settings("auto", 32, 32, 0.0)); }), HasSubstr("frame rate"));
  EXPECT_THAT(error_of([&] { Mp4Writer(out, Settings("auto", 0, 32, 10.0)); }), HasSubstr("not positive"));
  Mp4WriterSettings bad_crf = Settings("avc1", 32, 32, 10.0);
  bad_crf.crf = 60;
  if (HaveMp4Encoder("avc1")) {
    EXPECT_THAT(error_of([&] { Mp4Writer(out, bad_crf); }), HasSubstr("CRF 60"));
  }
  const std::string nowhere = (dir / "missing" / "out.mp4").string();
  EXPECT_THAT(error_of([&] { Mp4Writer(nowhere, Settings("auto", 32, 32, 10.0)); }),
              StartsWith(nowhere + ": cannot open for writing"));
  EXPECT_THAT(error_of([&] {
                Mp4Writer writer(out, Settings("auto", 32, 32, 10.0));
                writer.Write(FrameOf(0, 32, 32));
                writer.Write(FrameOf(1, 16, 32));
              }),
              AllOf(StartsWith(out + ": frame 1 is 16x32"), HasSubstr("not 8-bit BGR 32x32")));
}

TEST(VideoReader, ReadsWhatOpenCvWroteFrameByFrame) {
  const fs::path dir = testing::MakeTempDir("video_reader");
  const fs::path video = dir / "in.mp4";
  {
    cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 15.0,
                           cv::Size(80, 60));
    ASSERT_TRUE(writer.isOpened());
    for (int f = 0; f < 18; ++f) writer.write(FrameOf(f, 80, 60));
  }
  const VideoInfo info = ProbeVideo(video.string());
  EXPECT_EQ(info.frame_count, 18);
  EXPECT_DOUBLE_EQ(info.fps, 15.0);
  EXPECT_EQ(info.width, 80);
  EXPECT_EQ(info.height, 60);
  EXPECT_EQ(info.codec, "mp4v");

  VideoReader reader(video.string());
  EXPECT_EQ(reader.width(), 80);
  cv::Mat frame;
  const uchar* buffer = nullptr;
  for (int f = 0; f < 18; ++f) {
    ASSERT_TRUE(reader.Read(frame)) << f;
    ExpectColour(frame, f, "VideoReader");
    // Decoded into the caller's buffer: no new picture per frame.
    if (f == 0) buffer = frame.data;
    EXPECT_EQ(frame.data, buffer) << f;
  }
  EXPECT_FALSE(reader.Read(frame));
  EXPECT_FALSE(reader.Read(frame));
  EXPECT_EQ(reader.frames_read(), 18);
}

// Matroska keeps no frame count: the packets are counted.
TEST(VideoReader, CountsTheFramesOfAContainerWithoutACount) {
  if (!HaveTool("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path dir = testing::MakeTempDir("video_reader");
  WriteFrames(dir / "in.mp4", Settings("auto", 64, 48, 30.0), 27);
  ASSERT_EQ(std::system(("ffmpeg -nostdin -v error -y -i '" + (dir / "in.mp4").string() + "' -c copy '" +
                         (dir / "in.mkv").string() + "'")
                            .c_str()),
            0);
  const VideoInfo info = ProbeVideo((dir / "in.mkv").string());
  EXPECT_EQ(info.frame_count, 27);
  EXPECT_DOUBLE_EQ(info.fps, 30.0);
  VideoReader reader((dir / "in.mkv").string());
  cv::Mat frame;
  int frames = 0;
  while (reader.Read(frame)) ExpectColour(frame, frames++, "mkv");
  EXPECT_EQ(frames, 27);
}

// Flat planes whose levels encode the frame.
Yuv420Frame PlanesOf(int f, int width, int height) {
  Yuv420Frame frame;
  frame.y = cv::Mat(height, width, CV_8UC1, cv::Scalar(30 + 8 * f));
  frame.u = cv::Mat(height / 2, width / 2, CV_8UC1, cv::Scalar(100 + 5 * f));
  frame.v = cv::Mat(height / 2, width / 2, CV_8UC1, cv::Scalar(170 - 6 * f));
  return frame;
}

void ExpectPlanes(const Yuv420Frame& frame, int f, int width, int height) {
  ASSERT_EQ(frame.y.size(), cv::Size(width, height));
  ASSERT_EQ(frame.u.size(), cv::Size(width / 2, height / 2));
  ASSERT_EQ(frame.v.size(), cv::Size(width / 2, height / 2));
  const Yuv420Frame expected = PlanesOf(f, width, height);
  EXPECT_NEAR(cv::mean(frame.y)[0], cv::mean(expected.y)[0], 2.0) << "frame " << f;
  EXPECT_NEAR(cv::mean(frame.u)[0], cv::mean(expected.u)[0], 2.0) << "frame " << f;
  EXPECT_NEAR(cv::mean(frame.v)[0], cv::mean(expected.v)[0], 2.0) << "frame " << f;
}

// Planes in, planes out: no colour conversion on either side, and the
// stream keeps the colour tags it was given (BT.709 here).
TEST(VideoReader, Yuv420PlanesRoundTripWithTheirColourTags) {
  const fs::path dir = testing::MakeTempDir("video_yuv");
  const fs::path out = dir / "planes.mp4";
  Mp4WriterSettings settings = Settings("avc1", 64, 48, 25.0);
  settings.colour = VideoColour{1, 1, 1};  // BT.709 matrix, primaries and transfer
  {
    Mp4Writer writer(out.string(), settings);
    // One frame object, refilled after each write, as the overlay export
    // recycles its frames: what was written stays written.
    Yuv420Frame frame = PlanesOf(0, 64, 48);
    for (int f = 0; f < 12; ++f) {
      const Yuv420Frame next = PlanesOf(f, 64, 48);
      frame.y.setTo(cv::mean(next.y));
      frame.u.setTo(cv::mean(next.u));
      frame.v.setTo(cv::mean(next.v));
      writer.WriteYuv420(frame);
    }
    writer.Finish();
    EXPECT_EQ(writer.frames(), 12);
  }
  VideoReader reader(out.string());
  EXPECT_TRUE(reader.yuv420());
  const VideoColour colour = reader.colour();
  EXPECT_EQ(colour.matrix, 1);
  EXPECT_EQ(colour.primaries, 1);
  EXPECT_EQ(colour.transfer, 1);
  Yuv420Frame frame;
  for (int f = 0; f < 12; ++f) {
    ASSERT_TRUE(reader.ReadYuv420(frame)) << f;
    ExpectPlanes(frame, f, 64, 48);
  }
  EXPECT_FALSE(reader.ReadYuv420(frame));
  if (HaveTool("ffprobe")) {
    EXPECT_THAT(Output("ffprobe -v error -select_streams v:0 -show_entries stream=color_space,color_range -of csv=p=0 '" +
                       out.string() + "'"),
                HasSubstr("tv,bt709"));
  }
}

// BGR frames are tagged BT.601 (what they are converted with) unless told.
TEST(Mp4Writer, TagsBgrFramesAsBt601) {
  const fs::path dir = testing::MakeTempDir("mp4_writer");
  WriteFrames(dir / "bgr.mp4", Settings("avc1", 32, 32, 10.0), 3);
  EXPECT_EQ(VideoReader((dir / "bgr.mp4").string()).colour().matrix, 6);  // AVCOL_SPC_SMPTE170M
}

// 4:4:4 (what an odd size is written as) is not 4:2:0: planes are refused
// on both sides, naming the file and the frame.
TEST(VideoReader, OtherChromaIsNotReadAsYuv420) {
  const fs::path dir = testing::MakeTempDir("video_yuv");
  const std::string odd = (dir / "odd.mp4").string();
  WriteFrames(odd, Settings("avc1", 63, 47, 10.0), 2);
  VideoReader reader(odd);
  EXPECT_FALSE(reader.yuv420());
  Yuv420Frame frame;
  try {
    reader.ReadYuv420(frame);
    ADD_FAILURE() << "a 4:4:4 frame was read as 4:2:0";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith(odd + ": frame 0 is 63x47 yuv444p"));
  }
  Mp4Writer writer((dir / "odd_out.mp4").string(), Settings("avc1", 63, 47, 10.0));
  try {
    writer.WriteYuv420(PlanesOf(0, 62, 46));
    ADD_FAILURE() << "4:2:0 planes went into a 4:4:4 stream";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith((dir / "odd_out.mp4").string() + ": frame 0 has planes 62x46"));
  }
  Mp4Writer even((dir / "even.mp4").string(), Settings("avc1", 64, 48, 10.0));
  EXPECT_THROW(even.WriteYuv420(PlanesOf(0, 32, 48)), std::runtime_error);
}

TEST(VideoReader, BadFilesFailNamingTheFile) {
  const fs::path dir = testing::MakeTempDir("video_reader");
  const std::string text = (dir / "text.mp4").string();
  testing::WriteFile(text, "not a video at all");
  EXPECT_THROW(
      {
        try {
          ProbeVideo(text);
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), StartsWith(text + ": video does not open"));
          throw;
        }
      },
      std::runtime_error);
  EXPECT_THROW(VideoReader{text}, std::runtime_error);
  const std::string missing = (dir / "missing.mp4").string();
  EXPECT_THROW(ProbeVideo(missing), std::runtime_error);

  // The first half of a real video: the MP4 index at its end is gone.
  WriteFrames(dir / "whole.mp4", Settings("auto", 64, 48, 30.0), 30);
  const std::string whole = testing::ReadFile(dir / "whole.mp4");
  const std::string half = (dir / "half.mp4").string();
  testing::WriteFile(half, whole.substr(0, whole.size() / 2));
  try {
    ProbeVideo(half);
    ADD_FAILURE() << "half a video was read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith(half + ": "));
  }
  // One line: no newline from libav's log in the message.
  try {
    ProbeVideo(half);
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(Png, RoundTripsGreyBgrAndBgra) {
  const fs::path dir = testing::MakeTempDir("png");
  cv::Mat bgr(17, 23, CV_8UC3);
  cv::randu(bgr, 0, 256);
  WritePng((dir / "bgr.png").string(), bgr);
  EXPECT_EQ(cv::norm(ReadPng((dir / "bgr.png").string()), bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(cv::imread((dir / "bgr.png").string(), cv::IMREAD_UNCHANGED), bgr, cv::NORM_INF), 0.0);

  cv::Mat grey(9, 11, CV_8UC1);
  cv::randu(grey, 0, 256);
  WritePng((dir / "grey.png").string(), grey);
  cv::Mat grey_as_bgr;
  cv::cvtColor(grey, grey_as_bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(cv::norm(ReadPng((dir / "grey.png").string()), grey_as_bgr, cv::NORM_INF), 0.0);

  cv::Mat bgra(5, 7, CV_8UC4, cv::Scalar(10, 20, 30, 255));
  WritePng((dir / "bgra.png").string(), bgra);
  const cv::Mat read_back = cv::imread((dir / "bgra.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(read_back.channels(), 4);
  EXPECT_EQ(cv::norm(read_back, bgra, cv::NORM_INF), 0.0);

  const std::string bytes = EncodePng(bgr);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes, testing::ReadFile(dir / "bgr.png"));
}

// Frames saved by other tools: 16-bit pictures come in at their top 8 bits
// (as OpenCV reads them), not through a gamma curve.
TEST(Png, ReadsSixteenBitPicturesAsOpenCvDoes) {
  const fs::path dir = testing::MakeTempDir("png");
  cv::Mat deep(6, 8, CV_16UC3);
  cv::randu(deep, 0, 65536);
  ASSERT_TRUE(cv::imwrite((dir / "deep.png").string(), deep));
  const cv::Mat ours = ReadPng((dir / "deep.png").string());
  const cv::Mat theirs = cv::imread((dir / "deep.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(ours.type(), CV_8UC3);
  EXPECT_LE(cv::norm(ours, theirs, cv::NORM_INF), 1.0);
}

TEST(Png, DamagedFilesFailNamingTheFile) {
  const fs::path dir = testing::MakeTempDir("png");
  const std::string text = (dir / "text.png").string();
  testing::WriteFile(text, "not a picture");
  try {
    ReadPng(text);
    ADD_FAILURE() << "text was read as a picture";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith(text + ": "));
  }
  cv::Mat bgr(40, 40, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const std::string bytes = EncodePng(bgr);
  const std::string cut = (dir / "cut.png").string();
  testing::WriteFile(cut, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadPng(cut), std::runtime_error);
  EXPECT_THROW(WritePng((dir / "missing" / "x.png").string(), bgr), std::runtime_error);
  EXPECT_THROW(WritePng((dir / "float.png").string(), cv::Mat(4, 4, CV_32FC3)), std::runtime_error);
}

}  // namespace
}  // namespace motive
