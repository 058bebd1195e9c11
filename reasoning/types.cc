#include "reasoning/types.h"

#include <algorithm>
#include <stdexcept>

namespace motive {

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

namespace {

/// The first item of `items` that `matches`, or nullptr.
template <class Items, class Matches>
auto FindIn(Items& items, const Matches& matches) -> decltype(&*items.begin()) {
  for (auto& item : items)
    if (matches(item)) return &item;
  return nullptr;
}

}  // namespace

const ObjectModel* Domain::FindObject(std::string_view object_name) const {
  return FindIn(objects, [&](const ObjectModel& o) { return o.name == object_name; });
}

const ObjectModel* Domain::FindObjectById(int obj_id) const {
  return FindIn(objects, [&](const ObjectModel& o) { return o.obj_id == obj_id; });
}

std::string Domain::ObjectName(int obj_id) const {
  const ObjectModel* o = FindObjectById(obj_id);
  return o ? o->name : "object " + std::to_string(obj_id);
}

const Region* Domain::FindRegion(std::string_view region_name) const {
  return FindIn(regions, [&](const Region& r) { return r.name == region_name; });
}

const RegionPredicate* Domain::FindRegionPredicate(std::string_view predicate_name) const {
  return FindIn(region_predicates, [&](const RegionPredicate& p) { return p.name == predicate_name; });
}

const ObjectTrack* DemoTracks::Find(int obj_id) const {
  return FindIn(tracks, [&](const ObjectTrack& t) { return t.obj_id == obj_id; });
}

ObjectTrack* DemoTracks::Find(int obj_id) {
  return FindIn(tracks, [&](const ObjectTrack& t) { return t.obj_id == obj_id; });
}

bool ObjectTrack::present() const {
  if (!rejected.empty()) return true;
  for (const auto& s : samples)
    if (s.known()) return true;
  return false;
}

const ObjectTrack* DemoTracks::FindPresent(int obj_id) const {
  const ObjectTrack* track = Find(obj_id);
  return track != nullptr && track->present() ? track : nullptr;
}

const CameraFrame& DemoCamera::At(int frame) const {
  if (frames.empty()) throw std::logic_error("DemoCamera::At: the demo has no camera");
  if (frames.size() == 1) return frames.front();
  if (frame < 0) frame = 0;
  if (frame >= static_cast<int>(frames.size())) frame = static_cast<int>(frames.size()) - 1;
  return frames[static_cast<size_t>(frame)];
}

std::vector<double> Recognition::KindPosterior(HypothesisKind kind) const {
  std::vector<double> sum(frames.size(), 0.0);
  for (const RecognitionCurve& curve : curves)
    if (curve.kind == kind)
      for (size_t k = 0; k < sum.size() && k < curve.posterior.size(); ++k) sum[k] += curve.posterior[k];
  return sum;
}

size_t Recognition::FrameIndexAtOrBefore(int frame) const {
  size_t k = 0;
  while (k + 1 < frames.size() && frames[k + 1] <= frame) ++k;
  return k;
}

HypothesisKind Recognition::LeadingKind(size_t k) const {
  double best_task = -1.0, motion = -1.0;
  for (const RecognitionCurve& curve : curves) {
    if (k >= curve.posterior.size()) continue;
    double& best = curve.kind == HypothesisKind::kTask ? best_task : motion;
    best = std::max(best, curve.posterior[k]);
  }
  return best_task >= motion ? HypothesisKind::kTask : HypothesisKind::kMotion;
}

}  // namespace motive
