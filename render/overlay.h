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
#include "render/label_placer.h"
#include "render/layer_selection.h"
#include "render/overlay_gl.h"
#include "render/overlay_layer.h"
#include "render/overlay_recognition.h"
#include "render/scene_renderer.h"

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace motive {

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

/// How a painter draws: its layers, the image size, the trajectories' fade.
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
/// The dot, on its object's trajectory, of a pose corrected by hand (`motive pose set`, `pose interpolate`).
cv::Scalar CorrectedColor();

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
  /// log P(ξ|g) of Eq. 2, decision, margin) in a panel beside it, to its
  /// right, so that the panel hides nothing of the scene: `image_bgr` is the
  /// picture's height (or the panel's, when taller) and wider than the
  /// picture by the panel. With the recognition layer, a decision that has a
  /// recognition gets its plot (RecognitionPlot) in the panel under the
  /// numbers, and the strip under the timeline shows its final posteriors.
  /// Throws std::out_of_range for an unknown segment.
  void DrawExplanation(int segment_index, const cv::Mat* background, cv::Mat& image_bgr);

  /// Where the text of the last frame drawn went, and the areas it was kept
  /// off (the header, the timeline and its atoms): no label overlaps another
  /// or a reserved area.
  const LabelPlacer& labels() const;
  /// The recognition's strip under the timeline (empty when the layer is off
  /// or no decision of the demo has a recognition): where its bars go.
  const RecognitionStrip& recognition_strip() const;
  /// Where the last DrawExplanation drew the recognition's plot in its
  /// picture; nullopt when it drew none (no recognition, or the layer off).
  std::optional<cv::Rect> recognition_plot() const;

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
