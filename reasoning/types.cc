#include "reasoning/types.h"

#include <stdexcept>

namespace motive {

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

const ObjectModel* Domain::FindObject(std::string_view object_name) const {
  for (const auto& o : objects)
    if (o.name == object_name) return &o;
  return nullptr;
}

const ObjectModel* Domain::FindObjectById(int obj_id) const {
  for (const auto& o : objects)
    if (o.obj_id == obj_id) return &o;
  return nullptr;
}

std::string Domain::ObjectName(int obj_id) const {
  const ObjectModel* o = FindObjectById(obj_id);
  return o ? o->name : "object " + std::to_string(obj_id);
}

const Region* Domain::FindRegion(std::string_view region_name) const {
  for (const auto& r : regions)
    if (r.name == region_name) return &r;
  return nullptr;
}

const RegionPredicate* Domain::FindRegionPredicate(std::string_view predicate_name) const {
  for (const auto& p : region_predicates)
    if (p.name == predicate_name) return &p;
  return nullptr;
}

const ObjectTrack* DemoTracks::Find(int obj_id) const {
  for (const auto& t : tracks)
    if (t.obj_id == obj_id) return &t;
  return nullptr;
}

ObjectTrack* DemoTracks::Find(int obj_id) {
  for (auto& t : tracks)
    if (t.obj_id == obj_id) return &t;
  return nullptr;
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

}  // namespace motive
