// Pictures of the reasoning: a demo's frame with its evidence drawn in 3-D
// through the demo's camera (region outlines, observed trajectories, the
// swept hulls a segment blocked, the RRT* paths of both hypotheses of Eq. 2
// from s and from q, start and end poses) and in 2-D on the read-back image
// (labels, a timeline strip of segments and atoms). Takes plain data: the
// caller reads the demo from the store, computes the evidence (the predicate
// timeline, the swept hulls) and decodes the video; the painter only draws.
//
// Usage (one painter per demo; it owns one Renderer, so one thread):
//   motive::OverlayDemo demo;            // domain, camera, tracks, segments, decisions, ...
//   demo.evidence = ComputeOverlayEvidence(demo.domain, demo.tracks, demo.segments, demo.decisions);
//   motive::OverlayPainter painter(std::move(demo), {});
//   cv::Mat image;
//   painter.DrawFrame(frame_index, &video_frame, image);  // nullptr: the rendered scene
#pragma once

#include "reasoning/overlay_evidence.h"
#include "reasoning/planning.h"
#include "reasoning/predicates.h"
#include "reasoning/types.h"
#include "render/overlay_layer.h"
#include "render/scene_renderer.h"

#include <opencv2/core.hpp>

#include <future>
#include <memory>
#include <string>
#include <vector>

namespace motive {

/// Which layers an overlay shows (`--layers regions,trajectories,...`).
struct OverlayLayers {
  bool regions = true;       ///< region outlines and names on the table
  bool trajectories = true;  ///< each object's observed path so far, fading with age
  bool hulls = true;         ///< swept hulls of the later motions a moving segment blocked
  bool paths = true;         ///< RRT* paths of the task and motion hypotheses, from s and from q
  bool poses = true;         ///< ghosts and markers at the moving segment's s and q
  /// Observations the track filter rejected (ObjectTrack::rejected): a red ×
  /// at the reported position, joined by a dashed line to the pose used at
  /// that frame and named with the reason; fainter for recent frames; red
  /// ticks on the timeline strip at every rejected frame.
  bool rejected = true;
  bool labels = true;        ///< object names, the segment's decision, a header line
  bool timeline = true;      ///< the strip along the bottom: segments by decision, frame, atoms

  /// Every layer name, in drawing order.
  static const std::vector<std::string>& Names();
  static OverlayLayers None();
  /// Parses a comma-separated list of layer names, or "all" or "none";
  /// throws std::invalid_argument naming an unknown layer and the known ones.
  static OverlayLayers Parse(const std::string& comma_separated);
  /// The comma-separated names of the layers that are on.
  std::string ToString() const;
};

/// One demo as the overlay needs it, as plain data.
struct OverlayDemo {
  std::string demo_id;
  Domain domain;
  DemoCamera camera;
  DemoTracks tracks;
  std::vector<Segment> segments;
  /// A run's decisions (any order, matched by segment_index); may be empty.
  std::vector<SegmentDecision> decisions;
  /// Per segment, a person's judgement ("intended", "unintended", "unsure") or empty.
  std::vector<std::string> labels;
  /// What reasoning computed of the demo and the painter draws: the
  /// predicate timeline (one set of atoms per frame), s and q of every
  /// segment, the swept hulls of the segments a decision blocked. Required:
  /// fill it with ComputeOverlayEvidence (reasoning/overlay_evidence.h); the
  /// painter computes none of it.
  OverlayEvidence evidence;
  /// Shown in the header, e.g. "run 3 (ours, seed 1)"; may be empty.
  std::string run_text;
};

/// A Renderer being made on a thread of its own: loading the GL driver and
/// compiling shaders is the dearest step before an overlay's first frame,
/// and a caller can start it before reading and opening everything else.
class PendingRenderer {
 public:
  /// Starts the thread (the renderer is warmed up and its context released).
  explicit PendingRenderer(const RendererOptions& options);
  /// Waits for the renderer; rethrows its RenderError. Once only.
  std::unique_ptr<Renderer> Take();
  const RendererOptions& options() const { return options_; }

 private:
  RendererOptions options_;
  std::future<std::unique_ptr<Renderer>> future_;
};

struct OverlayOptions {
  OverlayLayers layers;
  int width = 0;   ///< image size; 0: the camera's
  int height = 0;
  int msaa_samples = 4;
  /// Trajectory points older than this fade to `trajectory_min_alpha`;
  /// rejected observations of the frames before are drawn faintly within it.
  double trajectory_fade_seconds = 3.0;
  double trajectory_min_alpha = 0.45;
  /// A renderer the caller started early (PendingRenderer); used when its
  /// size and samples match, else the painter starts its own.
  std::shared_ptr<PendingRenderer> renderer;
};

/// Whether frames drawn over video can need GL: the ghosts at s and q and
/// the hulls a decision blocked are rendered in 3-D; the rest is drawn on
/// the CPU. (A demo without video always needs it, for the scene.)
bool OverlayNeedsGlOverVideo(const OverlayDemo& demo, const OverlayLayers& layers);

/// The renderer options of a painter for `demo` with `options`.
RendererOptions OverlayRendererOptions(const OverlayDemo& demo, const OverlayOptions& options);

/// Colours shared by the pictures, the timeline and the README legend (BGR).
cv::Scalar DecisionColor(const std::string& decision);  ///< "task", "motion", "none", "" (no decision)
cv::Scalar HypothesisColor(HypothesisKind kind);
cv::Scalar RejectedColor();  ///< the × of a rejected observation and its timeline ticks

class OverlayPainter {
 public:
  /// Precomputes everything that does not change per frame (trajectories,
  /// hulls, start and end poses, the timeline strip) and starts creating
  /// the Renderer on a thread of its own; the first frame that needs GL
  /// waits for it, and frames that do not (over video, before any segment
  /// with hulls or poses) are drawn meanwhile. Throws std::invalid_argument
  /// for a demo without frames or camera, or whose segments lie outside its
  /// frames, or without the evidence it draws (a timeline of every frame,
  /// s and q of every segment, the swept hulls of blocked segments), naming
  /// what is missing; the
  /// drawing calls throw RenderError when GL could not start.
  OverlayPainter(OverlayDemo demo, const OverlayOptions& options = {});
  ~OverlayPainter();
  OverlayPainter(const OverlayPainter&) = delete;
  OverlayPainter& operator=(const OverlayPainter&) = delete;

  /// Draws frame `frame` over `background` (a decoded video frame, 8-bit,
  /// stretched to the image size; it may be `image_bgr` itself, drawn in
  /// place) into `image_bgr`; without a background the table, regions and
  /// objects are rendered at that frame's poses. Throws std::out_of_range
  /// for a frame outside the demo.
  void DrawFrame(int frame, const cv::Mat* background, cv::Mat& image_bgr);

  /// What DrawFrame draws over a video frame, on `layer` alone (made the
  /// image's size and cleared first), to composite over the frame yourself:
  /// over its BGR picture, or over its decoded Y'CbCr planes without any
  /// colour conversion. The overlay does not depend on the frame's pixels.
  void DrawLayer(int frame, OverlayLayer& layer);

  /// The explanation picture of segment `segment_index` at its key frame
  /// (KeyFrame): its whole observed trajectory, the hulls it blocked, both
  /// hypotheses' paths, s and q, and its numbers (C(ξ), C*(s→g), C*(q→g),
  /// log P(ξ|g) of Eq. 2, decision, margin) written on it. Throws
  /// std::out_of_range for an unknown segment.
  void DrawExplanation(int segment_index, const cv::Mat* background, cv::Mat& image_bgr);

  /// The frame an explanation is drawn at: the segment's start frame.
  int KeyFrame(int segment_index) const;
  int num_frames() const;
  int width() const;
  int height() const;
  const OverlayDemo& demo() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace motive
