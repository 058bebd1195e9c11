// What an overlay draws of a demo that does not change from frame to frame,
// prepared once from its domain and tracks: the region outlines just above
// the table and the observations the track filter rejected, with the names
// they are labelled with.
#pragma once

#include "reasoning/types.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace motive {

/// An object's name in the domain, or "object N" for one it does not know.
std::string OverlayObjectName(const Domain& domain, int obj_id);

/// A region's outline, closed, a few millimetres above the table.
struct RegionOutline {
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d centroid_W;  ///< where its name is written
  std::string name;
  cv::Scalar color;  ///< darker than the region's fill, which the video itself may show
};

/// The outlines of the domain's regions (those with at least two corners).
std::vector<RegionOutline> RegionOutlines(const Domain& domain);

/// An observation the track filter rejected (ObjectTrack::rejected).
struct RejectedMark {
  int obj_id = 0;
  int frame = 0;
  Eigen::Vector3d p_W;                    ///< the origin where the tracker put the object
  std::optional<Eigen::Vector3d> used_W;  ///< the origin of the pose used at that frame, when known
  std::string text;                       ///< "bowl rejected: <reason>", the reason without its threshold
};

/// Every track's rejected observations within the demo's `num_frames`
/// frames, in frame order.
std::vector<RejectedMark> RejectedMarks(const Domain& domain, const DemoTracks& tracks, int num_frames);

}  // namespace motive
