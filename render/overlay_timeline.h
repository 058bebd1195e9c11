// The timeline strip along the bottom of an overlay (over the recognition's
// strip, when there is one): the segments in lanes,
// coloured by decision with their object's colour on top, the rejected
// observations as red ticks (drawn once); per frame the atoms that became
// true so far as white ticks, the frame's cursor, and the newest atoms
// written above the strip.
#pragma once

#include "reasoning/predicates.h"
#include "reasoning/types.h"
#include "render/overlay_layer.h"
#include "render/overlay_strokes.h"
#include "render/text_sprites.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace motive {

/// The strip of one demo, built once for the picture's size.
class OverlayTimeline {
 public:
  OverlayTimeline() = default;
  /// Builds the strip `width` wide at the bottom of a picture `height` high
  /// for a demo of `num_frames` frames: `decision_of` per segment (null
  /// without one), `rejected_frames` the frames with a rejected observation
  /// (empty: no ticks), `atoms` the predicate timeline; `below` rows under
  /// the strip are left to what is drawn under it (the recognition's strip).
  OverlayTimeline(int width, int height, const OverlayScale& scale, int num_frames,
                  const std::vector<Segment>& segments, const std::vector<const SegmentDecision*>& decision_of,
                  const std::vector<int>& rejected_frames, const PredicateTimeline& atoms, int below = 0);

  /// Draws the strip at frame `frame` over `layer`, the newest atoms with `text`.
  void Draw(int frame, OverlayLayer& layer, TextSprites& text) const;

  /// What Draw covers at frame `frame`: the strip and the boxes of the atoms
  /// written above it (other labels are kept off them).
  std::vector<cv::Rect> Areas(int frame) const;

 private:
  struct Onset {
    int frame;
    std::string atom;
  };
  int X(int frame) const;
  /// The newest (at most 3) atoms that became true by `frame`, newest first.
  std::vector<const Onset*> Recent(int frame) const;
  /// The text of an onset as written above the strip, its font scale and line height.
  static std::string OnsetText(const Onset& onset);
  double AtomFont() const;
  int AtomLine() const;

  int width_ = 0, height_ = 0, num_frames_ = 0;
  OverlayScale scale_;
  std::vector<Onset> onsets_;  ///< atoms becoming true, in frame order
  TranslucentStrip background_;  ///< the strip without the frame-dependent marks
  int strip_height_ = 0, top_ = 0, x0_ = 0, x1_ = 0, tick_y0_ = 0;  ///< top_: the strip's first row
};

}  // namespace motive
