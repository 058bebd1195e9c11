// An MP4 writer that encodes through libavcodec and muxes through
// libavformat directly, with the settings a plain `ffmpeg -c:v libx264`
// transcode uses: x264's default preset (medium) at CRF 23, frame threads,
// 4:2:0 chroma. (cv::VideoWriter cannot be told a CRF: it asks x264 for an
// average bitrate of width x height x fps, which costs about a third more
// CPU for no visible gain on overlay pictures.)
//
// libav's log lines do not reach the terminal: the first writer installs a
// process-wide av_log callback that keeps the last error-level line, which
// the writer's exceptions quote, and drops the rest.
#pragma once

#include "exporters/video_reader.h"

#include <opencv2/core.hpp>

#include <memory>
#include <string>

namespace motive {

struct Mp4WriterSettings {
  /// "avc1" (H.264 through libx264), "mp4v" (MPEG-4 part 2), or "auto":
  /// avc1 where libavcodec has libx264, else mp4v.
  std::string codec = "auto";
  int width = 0;
  int height = 0;
  double fps = 30.0;
  /// H.264's constant rate factor (0 lossless .. 51; ffmpeg's default 23).
  int crf = 23;
  /// MPEG-4 part 2's fixed quantiser (1 best .. 31).
  int mpeg4_quantiser = 3;
  /// Encoder threads: 0 for as many as suit the machine's cores (ffmpeg's
  /// default). x264's output depends on its thread count, so a fixed count
  /// gives the same bytes on every machine.
  int threads = 0;
  /// The stream's colour tags, always limited range. BGR frames are
  /// converted with this matrix (BT.601 where it is unspecified, and then
  /// tagged so); Y'CbCr frames are taken to be in it already.
  VideoColour colour{6, 2, 2};  // AVCOL_SPC_SMPTE170M (BT.601), unspecified primaries and transfer
};

/// True when libavcodec has an encoder for the codec ("avc1" or "mp4v").
bool HaveMp4Encoder(const std::string& codec);

class Mp4Writer {
 public:
  /// Opens `path` for writing (created or truncated) and the encoder. The
  /// chroma is 4:2:0 where width and height are even; H.264 of an odd size
  /// is 4:4:4 so that the size is kept (MPEG-4 part 2 refuses odd sizes).
  /// Throws std::runtime_error naming the file and what is wrong.
  Mp4Writer(const std::string& path, const Mp4WriterSettings& settings);
  /// Without Finish(), closes the file as it is (an unplayable MP4: callers
  /// write to a temporary name and remove it).
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  /// Encodes the next frame: 8-bit BGR (CV_8UC3) of the settings' size; its
  /// time stamp is the number of frames written before it over the fps.
  void Write(const cv::Mat& bgr);
  /// Encodes the next frame from its Y'CbCr 4:2:0 planes, as they are (the
  /// settings' size, even; not for the 4:4:4 of an odd size).
  void WriteYuv420(const Yuv420Frame& frame);
  /// Drains the encoder, writes the MP4 index and closes the file.
  void Finish();

  const std::string& codec() const;  ///< "avc1" or "mp4v"
  int frames() const;                ///< frames written so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motive
