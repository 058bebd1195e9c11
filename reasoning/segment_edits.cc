#include "reasoning/segment_edits.h"

#include "reasoning/motion_predicate.h"
#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace motive {
namespace {

// Below both, the object is taken to be standing still: tracker noise on the
// smoothed positions stays well under a centimetre.
constexpr double kStillDisplacementMetres = 0.01;
constexpr double kStillRotationDegrees = 5.0;

/// A segment's evidence recomputed on the demo's segments now, by id.
struct FreshEvidence {
  bool ok = false;
  std::map<int64_t, std::tuple<std::vector<std::string>, std::vector<int64_t>, std::vector<int64_t>>> by_segment;
};

FreshEvidence RecomputeEvidence(const Domain& domain, const DemoTracks& tracks, const std::vector<Segment>& segments,
                                const ReasoningParams& params) {
  FreshEvidence fresh;
  try {
    const MotionGeometry geometry = MotionGeometry::Default(params.swept_hull_max_poses);
    const DemoEvidence evidence = PrepareDemo(domain, tracks, segments, params, geometry);
    for (size_t i = 0; i < segments.size(); ++i) {
      const BlockingRelation blocking =
          FindBlocking(domain, *evidence.tracks, segments, evidence.swept_hulls, static_cast<int>(i), geometry);
      fresh.by_segment[segments[i].id] = {evidence.task_predicates[i], SortedSegmentIds(blocking.blocked, segments),
                                          SortedSegmentIds(blocking.unblocks, segments)};
    }
    fresh.ok = true;
  } catch (const std::exception&) {
    // Whatever cannot be recomputed cheaply is recomputed by the next reason.
    fresh.ok = false;
  }
  return fresh;
}

std::string Frames(int start, int end) { return std::to_string(start) + "–" + std::to_string(end); }

}  // namespace

std::vector<int64_t> SortedSegmentIds(const std::vector<int>& indices, const std::vector<Segment>& segments) {
  std::vector<int64_t> ids;
  for (int i : indices)
    if (i >= 0 && i < static_cast<int>(segments.size())) ids.push_back(segments[static_cast<size_t>(i)].id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int64_t> StaleSegments(const Domain& domain, const DemoTracks& tracks,
                                   const std::vector<Segment>& segments, const std::vector<PriorRun>& before,
                                   const std::vector<int64_t>& changed) {
  const std::set<int64_t> changed_set(changed.begin(), changed.end());
  std::set<int64_t> present;
  for (const auto& s : segments) present.insert(s.id);
  // The evidence depends on the run's parameters only through the hulls.
  std::map<std::pair<int, int>, FreshEvidence> fresh_by_params;
  auto fresh_for = [&](const ReasoningParams& params) -> const FreshEvidence& {
    const auto key = std::make_pair(params.smoothing_half_window, params.swept_hull_max_poses);
    auto it = fresh_by_params.find(key);
    if (it == fresh_by_params.end())
      it = fresh_by_params.emplace(key, RecomputeEvidence(domain, tracks, segments, params)).first;
    return it->second;
  };

  std::set<int64_t> stale;
  for (const PriorRun& run : before) {
    for (const PriorDecision& stored : run.decisions) {
      const int64_t id = stored.segment_id;
      if (!present.count(id)) continue;  // deleted: its decisions went with it
      if (changed_set.count(id) ||
          std::any_of(stored.blocked_ids.begin(), stored.blocked_ids.end(),
                      [&](int64_t b) { return changed_set.count(b) > 0; })) {
        stale.insert(id);
        continue;
      }
      const FreshEvidence& fresh = fresh_for(run.params);
      const auto it = fresh.by_segment.find(id);
      if (!fresh.ok || it == fresh.by_segment.end()) {
        stale.insert(id);
        continue;
      }
      std::vector<std::string> predicates = stored.task_predicates;
      std::sort(predicates.begin(), predicates.end());
      std::vector<std::string> fresh_predicates = std::get<0>(it->second);
      std::sort(fresh_predicates.begin(), fresh_predicates.end());
      if (predicates != fresh_predicates || stored.blocked_ids != std::get<1>(it->second) ||
          stored.unblocks_ids != std::get<2>(it->second))
        stale.insert(id);
    }
  }
  return {stale.begin(), stale.end()};
}

int IndexOfSegment(const std::vector<Segment>& segments, int64_t segment_id) {
  for (size_t i = 0; i < segments.size(); ++i)
    if (segments[i].id == segment_id) return static_cast<int>(i);
  return -1;
}

std::optional<std::string> StillObjectWarning(const Domain& domain, const DemoTracks& tracks, const Segment& s) {
  const std::string name = domain.ObjectName(s.obj_id);
  const ObjectTrack* track = tracks.Find(s.obj_id);
  const std::string range = "frames " + Frames(s.start_frame, s.end_frame);
  if (!track) return name + " has no poses in this demo";
  const SmoothedTrack smoothed = SmoothTrack(*track, tracks.fps > 0 ? tracks.fps : 30.0,
                                             ReasoningParams().smoothing_half_window);
  const int last = std::min(s.end_frame, static_cast<int>(track->samples.size()) - 1);
  std::optional<Eigen::Vector3d> first_position;
  std::optional<Eigen::Matrix3d> first_rotation;
  double displacement = 0.0, rotation_degrees = 0.0;
  for (int f = std::max(0, s.start_frame); f <= last; ++f) {
    if (f < smoothed.size() && smoothed.known[static_cast<size_t>(f)]) {
      const Eigen::Vector3d& p = smoothed.position[static_cast<size_t>(f)];
      if (!first_position) first_position = p;
      displacement = std::max(displacement, (p - *first_position).norm());
    }
    const PoseSample& sample = track->samples[static_cast<size_t>(f)];
    if (sample.known()) {
      const Eigen::Matrix3d R = sample.X_WO.rotation();
      if (!first_rotation) first_rotation = R;
      const double angle = Eigen::AngleAxisd(first_rotation->transpose() * R).angle();
      rotation_degrees = std::max(rotation_degrees, angle * 180.0 / M_PI);
    }
  }
  if (!first_position && !first_rotation) return name + " has no known pose over " + range;
  if (displacement >= kStillDisplacementMetres || rotation_degrees >= kStillRotationDegrees) return std::nullopt;
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << name << " does not move over " << range << " (at most "
       << displacement * 100.0 << " cm and " << rotation_degrees << "°)";
  return text.str();
}

}  // namespace motive
