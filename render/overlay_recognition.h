// Online intent recognition in the overlay (SegmentDecision::recognition):
// the posterior strip under the timeline of `render` and `export video` (per
// hypothesis a bar as long as its posterior P(g | ξ_{s→t}) at the current
// frame) and the plot of the task and motion posteriors over the segment's
// frames in the explanation's panel. Both draw only what a recognition holds:
// a decision without one (an easy case, an unreliable one) draws nothing.
#pragma once

#include "reasoning/types.h"
#include "render/overlay_layer.h"
#include "render/overlay_strokes.h"
#include "render/text_sprites.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace motive {

/// The colour of a hypothesis kind in the recognition's strip and plot: its
/// decision's colour (DecisionColor "task" or "motion", BGR).
cv::Scalar RecognitionColor(HypothesisKind kind);

/// The short name of a recognition curve: its atom, or "clear the way" for the motion predicate.
std::string RecognitionCurveName(const RecognitionCurve& curve);

/// The posterior strip along the bottom of a picture, under the timeline.
/// It takes room only when some segment of the demo has a recognition (so a
/// demo without any is drawn as before); per frame it shows, for each segment
/// the frame lies in that has one, a bar per compared hypothesis whose length
/// is the hypothesis's posterior at the frame, in its kind's colour, with its
/// name and value (and, when several segments share the strip, their
/// objects' colours along the top). Other frames show the empty strip.
class RecognitionStrip {
 public:
  /// One hypothesis's bar at a frame.
  struct Bar {
    int segment = 0;       ///< the segment's index
    size_t curve = 0;      ///< index into its Recognition::curves
    HypothesisKind kind = HypothesisKind::kTask;
    double posterior = 0;  ///< P(g | ξ_{s→t}) at the frame (at or before it)
    cv::Rect cell;         ///< the bar's whole length (posterior 1), in the picture
    cv::Rect filled;       ///< the part drawn in the kind's colour (empty at 0)
    std::string label;     ///< the name as written (shortened to fit the cell; empty when nothing fits)
    std::string value;     ///< the posterior as written after the name ("0.83"; empty when it does not fit)
  };

  RecognitionStrip() = default;
  /// The strip `width` wide at the bottom of a picture `height` high, for
  /// `segments` with `decision_of` per segment (null without a decision).
  RecognitionStrip(int width, int height, const OverlayScale& scale, const std::vector<Segment>& segments,
                   const std::vector<const SegmentDecision*>& decision_of);

  /// Whether the strip takes no room: no decision of the demo has a recognition.
  bool empty() const { return strip_height_ == 0; }
  /// Its height in pixels (0 when empty).
  int strip_height() const { return strip_height_; }
  /// What the strip covers (other labels are kept off it); empty when empty.
  cv::Rect Area() const;

  /// The bars at frame `frame` of the segments in `focus` that have a
  /// recognition, in their order, each segment's in the order of its curves.
  /// With `final_values`, each segment's bars show its last frame's posterior
  /// (an explanation: the decision the whole motion led to).
  std::vector<Bar> Bars(int frame, const std::vector<int>& focus, bool final_values = false) const;

  /// Draws the strip and the bars of Bars(frame, focus, final_values) over `layer`, the text with `text`.
  void Draw(int frame, const std::vector<int>& focus, bool final_values, OverlayLayer& layer, TextSprites& text) const;

 private:
  double Font() const { return scale_.FontScale(0.34); }

  int width_ = 0, height_ = 0, strip_height_ = 0;
  OverlayScale scale_;
  std::vector<int> object_of_;  ///< per segment, its object
  std::vector<const Recognition*> recognition_of_;  ///< per segment; null without one
  TranslucentStrip background_;  ///< the empty strip
};

/// The plot of a recognition in an explanation's panel: x the segment's
/// frames, y the posterior 0..1; the task and motion posteriors
/// (Recognition::KindPosterior) as lines in their colours, each named at its
/// end; a vertical mark at the recognized frame; the frames of the start,
/// the end and the recognized frame under the axis and "P(g | xi_s->t)"
/// above it, every label placed clear of the others (LabelPlacer).
class RecognitionPlot {
 public:
  /// The plot of `recognition` (kept by reference: it must outlive the plot) laid out in `area` of the picture.
  RecognitionPlot(const Recognition& recognition, cv::Rect area, const OverlayScale& scale);

  /// The size a plot wants `width` pixels wide, at `scale`.
  static cv::Size PreferredSize(int width, int picture_height, const OverlayScale& scale);

  /// The axes' box: x from the start frame (left edge) to the end frame
  /// (right edge), y from posterior 1 (top edge) to 0 (bottom edge).
  const cv::Rect& axes() const { return axes_; }
  int X(int frame) const;
  int Y(double posterior) const;

  /// Draws the plot on `image` (8-bit BGR, containing the area).
  void Draw(cv::Mat& image) const;

  /// Where the last Draw put its labels (none overlaps another).
  const std::vector<cv::Rect>& label_boxes() const { return label_boxes_; }

 private:
  const Recognition& recognition_;
  cv::Rect area_, axes_;
  OverlayScale scale_;
  mutable std::vector<cv::Rect> label_boxes_;
};

}  // namespace motive
