// The per-demo marks of an overlay (render/overlay_marks.h).
#include "render/overlay_marks.h"

#include "render/overlay_strokes.h"
#include "render/scene_renderer.h"

#include <algorithm>

namespace motive {
namespace {

constexpr double kOutlineHeight = 0.003;  // metres above the table: clear of the region fills

// A reason as the track filter wrote it, without its threshold: "0.21 m
// from the robust fit of its neighbours (allowed 0.05 m)" loses "(allowed ...)".
std::string ShortReason(const std::string& reason) {
  const size_t open = reason.find(" (");
  return open == std::string::npos || open == 0 ? reason : reason.substr(0, open);
}

}  // namespace

std::string OverlayObjectName(const Domain& domain, int obj_id) {
  const ObjectModel* model = domain.FindObjectById(obj_id);
  return model ? model->name : "object " + std::to_string(obj_id);
}

std::vector<RegionOutline> RegionOutlines(const Domain& domain) {
  std::vector<RegionOutline> outlines;
  for (const Region& region : domain.regions) {
    if (region.polygon.size() < 2) continue;
    RegionOutline outline;
    outline.centroid_W = Eigen::Vector3d::Zero();
    for (const auto& p : region.polygon) {
      outline.points_W.emplace_back(p.x(), p.y(), kOutlineHeight);
      outline.centroid_W += outline.points_W.back();
    }
    outline.centroid_W /= static_cast<double>(region.polygon.size());
    outline.points_W.push_back(outline.points_W.front());
    outline.name = region.name;
    outline.color = Darker(RegionColor(region.name), 0.55);
    outlines.push_back(std::move(outline));
  }
  return outlines;
}

std::vector<RejectedMark> RejectedMarks(const Domain& domain, const DemoTracks& tracks, int num_frames) {
  std::vector<RejectedMark> marks;
  for (const ObjectTrack& track : tracks.tracks)
    for (const RejectedPose& rejected : track.rejected) {
      if (rejected.frame < 0 || rejected.frame >= num_frames) continue;
      RejectedMark mark;
      mark.obj_id = track.obj_id;
      mark.frame = rejected.frame;
      mark.p_W = rejected.X_WO.translation();
      if (rejected.frame < static_cast<int>(track.samples.size()) &&
          track.samples[static_cast<size_t>(rejected.frame)].known())
        mark.used_W = track.samples[static_cast<size_t>(rejected.frame)].X_WO.translation();
      mark.text = OverlayObjectName(domain, track.obj_id) + " rejected" +
                  (rejected.reason.empty() ? std::string() : ": " + ShortReason(rejected.reason));
      marks.push_back(std::move(mark));
    }
  std::stable_sort(marks.begin(), marks.end(),
                   [](const RejectedMark& a, const RejectedMark& b) { return a.frame < b.frame; });
  return marks;
}

}  // namespace motive
