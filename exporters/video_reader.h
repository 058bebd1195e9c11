// Sequential decoding of a demo's video through libavformat and libavcodec
// directly: frame after frame in presentation order, converted to 8-bit BGR
// into the caller's buffer (no copy through an intermediate picture), with
// the decoder's own threads. Frame i out of Read() is frame i of the video:
// nothing seeks, so nothing drifts.
#pragma once

#include <opencv2/core.hpp>

#include <memory>
#include <string>

namespace motive {

struct VideoInfo {
  int frame_count = 0;  ///< from the container's index, else by counting packets
  double fps = 0.0;     ///< the stream's average frame rate
  int width = 0;
  int height = 0;
  std::string codec;  ///< the stream's FourCC ("avc1", "mp4v"), else libavcodec's codec name
};

/// The video's frame count, rate, size and codec, without decoding. Throws
/// std::runtime_error naming the file when it does not open or has no video.
VideoInfo ProbeVideo(const std::string& path);

class VideoReader {
 public:
  /// Opens the file and its best video stream's decoder; throws
  /// std::runtime_error naming the file and what is wrong.
  explicit VideoReader(const std::string& path);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  /// The next frame as 8-bit BGR in `bgr` (reallocated only when its size
  /// or type differ); false after the last frame. Throws std::runtime_error
  /// naming the file and the frame when the video is damaged or a frame's
  /// size differs from the first.
  bool Read(cv::Mat& bgr);

  int width() const;
  int height() const;
  int frames_read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motive
