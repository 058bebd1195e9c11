// Which layers an overlay shows (`--layers regions,trajectories,...`): the
// names, their drawing order and their parsing. (render/overlay_layer.h is
// the picture the layers are drawn on.)
#pragma once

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
  /// Online intent recognition (SegmentDecision::recognition): under the
  /// timeline, per hypothesis of the frame's segment a bar as long as its
  /// posterior at the frame; in an explanation's panel, the plot of the task
  /// and motion posteriors over the segment's frames. Takes no room in a
  /// demo none of whose decisions has a recognition.
  bool recognition = true;

  /// Every layer name, in drawing order.
  static const std::vector<std::string>& Names();
  static OverlayLayers None();
  /// Parses a comma-separated list of layer names, or "all" or "none";
  /// throws std::invalid_argument naming an unknown layer and the known ones.
  static OverlayLayers Parse(const std::string& comma_separated);
  /// The comma-separated names of the layers that are on.
  std::string ToString() const;
};

}  // namespace motive
