// Sequential decoding of a demo's video through libavformat and libavcodec
// directly: frame after frame in presentation order, converted to 8-bit BGR
// into the caller's buffer (no copy through an intermediate picture), with
// the decoder's own threads. Frame i out of Read() is frame i of the video:
// nothing seeks, so nothing drifts.
#pragma once

#include "render/overlay_layer.h"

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

/// How a stream's Y'CbCr is to be read, in libavutil's numbers
/// (AVColorSpace, AVColorPrimaries, AVColorTransferCharacteristic; 2 is
/// "unspecified" in each).
struct VideoColour {
  int matrix = 2;
  int primaries = 2;
  int transfer = 2;
};

/// The luma weights of a colour description's matrix, as libav reads an
/// untagged stream: BT.601.
YuvMatrix MatrixOf(const VideoColour& colour);

/// A decoded 8-bit Y'CbCr 4:2:0 frame in memory of its own: luma
/// width×height, Cb and Cr (width/2)×(height/2), each CV_8UC1.
struct Yuv420Frame {
  cv::Mat y, u, v;
  /// The planes as the overlay layer composites over them.
  Yuv420Planes View() {
    Yuv420Planes planes;
    planes.y = y.data;
    planes.u = u.data;
    planes.v = v.data;
    planes.y_stride = static_cast<int>(y.step[0]);
    planes.u_stride = static_cast<int>(u.step[0]);
    planes.v_stride = static_cast<int>(v.step[0]);
    planes.width = y.cols;
    planes.height = y.rows;
    return planes;
  }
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

  /// True when the stream decodes to 8-bit 4:2:0 in limited range at an
  /// even size: ReadYuv420 then gives its frames as decoded, with no colour
  /// conversion (an overlay composited on them keeps the video's own pixels).
  bool yuv420() const;
  /// The stream's matrix, primaries and transfer, as it is tagged.
  VideoColour colour() const;
  /// The next frame's planes, copied into `frame` (reallocated only when a
  /// size differs); false after the last. Throws std::runtime_error naming
  /// the file and the frame when it is damaged or is not limited-range
  /// yuv420p of the stream's size. Do not mix with Read on one reader.
  bool ReadYuv420(Yuv420Frame& frame);

  int width() const;
  int height() const;
  int frames_read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motive
