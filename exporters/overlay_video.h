// Overlay pictures and videos of a stored demo: reads the demo and a run's
// decisions from the store, decodes its video sequentially (frame i of the
// video is pose frame i: no seeking, no drift), draws render/overlay over
// each frame and writes PNG or MP4 (H.264 'avc1', else MPEG-4 'mp4v',
// encoded by exporters/mp4_writer with ffmpeg's default settings).
#pragma once

#include "render/overlay.h"
#include "store/database.h"

#include <opencv2/core.hpp>

#include <functional>
#include <string>

namespace motive {

/// The demo's overlay data: domain, camera, tracks, segments, labels and,
/// with a run, its decisions; with its evidence computed as the run computed
/// it (ComputeOverlayEvidence, the hull parameters from the run's parameters).
OverlayDemo ReadOverlayDemo(Database& db, const Domain& domain, const DemoRecord& demo, const RunRecord* run);

/// Frame `frame` of the demo with overlays, over its video frame (decoded
/// sequentially from the start) or, without video, over the rendered scene.
/// Throws std::out_of_range for a frame outside the demo.
cv::Mat RenderOverlayFrame(Database& db, const DemoRecord& demo, const RunRecord* run, int frame,
                           const OverlayLayers& layers);

/// The explanation picture of segment `segment_index` (OverlayPainter::DrawExplanation).
cv::Mat RenderExplanationPicture(Database& db, const DemoRecord& demo, const RunRecord* run, int segment_index,
                                 const OverlayLayers& layers);

/// Writes `image` as PNG at `path`; refuses an existing file unless `force`
/// and a name not ending in .png. Throws std::runtime_error naming the file.
void WritePngFile(const std::string& path, const cv::Mat& image, bool force);

struct OverlayVideoOptions {
  OverlayLayers layers;
  bool force = false;      ///< overwrite an existing output
  std::string codec = "auto";  ///< "avc1", "mp4v", or "auto": avc1 where libavcodec has libx264, else mp4v
  int crf = 23;                ///< H.264's constant rate factor (0-51; lower is better and bigger)
  std::function<void()> on_frame;  ///< called after each frame is written (a progress bar), on the encoder's thread
  /// Leave the finished video under its temporary name (result.partial_path)
  /// for the caller to rename into place, e.g. once every video of a batch is
  /// written, or to remove.
  bool leave_partial = false;
};

struct OverlayVideoResult {
  std::string path;
  int frames = 0;
  double fps = 0.0;
  int width = 0;
  int height = 0;
  std::string codec;            ///< the FourCC used
  bool video_background = false;  ///< false: the rendered scene (the demo has no video)
  /// True when the overlay went straight onto the decoded 4:2:0 planes (a
  /// limited-range yuv420p video of the camera's size): no colour
  /// conversion, and the output keeps the source's colour tags. Otherwise
  /// frames are converted to BGR, drawn on and converted back.
  bool yuv_passthrough = false;
  /// With options.leave_partial: where the finished video lies (out_path
  /// + ".partial.mp4"); otherwise empty, the video being at `path`.
  std::string partial_path;
};

/// Every frame of the demo with overlays as an MP4 at `out_path` (which must
/// end in .mp4), with the source's frame count and frame rate. Written to a
/// temporary file beside it and renamed at the end (unless
/// options.leave_partial), so a failure leaves nothing behind. Decoding,
/// drawing and encoding run on three threads. Several videos may be made at
/// once on other threads, each with a Database connection of its own; the
/// bytes do not depend on it.
OverlayVideoResult ExportOverlayVideo(Database& db, const DemoRecord& demo, const RunRecord* run,
                                      const std::string& out_path, const OverlayVideoOptions& options);

}  // namespace motive
