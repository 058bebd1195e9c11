#include "reasoning/predicates.h"

#include "reasoning/atoms.h"
#include "reasoning/rest_poses.h"
#include "reasoning/symmetry.h"
#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace motive {

const std::vector<std::string>& PredicateTimeline::At(int frame) const {
  static const std::vector<std::string> kEmpty;
  if (atoms.empty()) return kEmpty;
  return atoms[static_cast<size_t>(std::clamp(frame, 0, num_frames() - 1))];
}

namespace {

double ContainerRadius(const ObjectModel& container) {
  Eigen::Vector3d size = container.size;
  if (size.head<2>().maxCoeff() <= 0.0 && !container.mesh.empty()) size = container.mesh.Bounds().sizes();
  return 0.5 * std::max(size.x(), size.y());
}

}  // namespace

bool IsPouringPose(const ObjectModel& container, const Eigen::Isometry3d& X_WC,
                   const Eigen::Isometry3d& X_WX, const ObjectSymmetries& ingredient_symmetries) {
  const Eigen::Vector3d offset = X_WX.translation() - X_WC.translation();
  const bool over = offset.head<2>().norm() < ContainerRadius(container) && offset.z() > 0.0;
  // Tilted more than 90° from upright: X's upright axis (its symmetry axis
  // where it has one, else its z axis) points below the horizon.
  const bool tilted = UprightDirection(ingredient_symmetries, X_WX).z() < 0.0;
  return over && tilted;
}

namespace {

// Whether frame `frame` lies inside one of the segments of `obj_id`.
std::vector<std::vector<bool>> MovingMasks(const std::vector<Segment>& segments,
                                           const std::vector<int>& obj_ids, int num_frames) {
  std::vector<std::vector<bool>> moving(obj_ids.size(), std::vector<bool>(static_cast<size_t>(num_frames), false));
  for (const Segment& s : segments) {
    const auto it = std::find(obj_ids.begin(), obj_ids.end(), s.obj_id);
    if (it == obj_ids.end()) continue;
    auto& mask = moving[static_cast<size_t>(it - obj_ids.begin())];
    for (int f = std::max(0, s.start_frame); f <= std::min(num_frames - 1, s.end_frame); ++f)
      mask[static_cast<size_t>(f)] = true;
  }
  return moving;
}

}  // namespace

PredicateTimeline EvaluatePredicates(const Domain& domain, const DemoTracks& input_tracks,
                                     const std::vector<Segment>& segments) {
  // Atoms of resting objects are read off one robust pose per rest, not off
  // single noisy frames.
  const DemoTracks tracks = RestRobustTracks(domain, input_tracks, segments);
  const int n = tracks.num_frames;
  if (n < 0) throw std::invalid_argument("EvaluatePredicates: negative frame count");
  PredicateTimeline timeline;
  timeline.atoms.assign(static_cast<size_t>(n), {});

  std::vector<int> obj_ids;
  std::vector<const ObjectModel*> models;
  std::vector<const ObjectTrack*> object_tracks;
  for (const ObjectModel& model : domain.objects) {
    obj_ids.push_back(model.obj_id);
    models.push_back(&model);
    object_tracks.push_back(tracks.Find(model.obj_id));
  }
  const auto moving = MovingMasks(segments, obj_ids, n);

  // Polygons of each region predicate, resolved once.
  std::vector<std::vector<const Polygon2*>> predicate_polygons;
  for (const RegionPredicate& predicate : domain.region_predicates) {
    std::vector<const Polygon2*> polygons;
    for (const std::string& region_name : predicate.regions) {
      const Region* region = domain.FindRegion(region_name);
      if (!region) {
        throw std::invalid_argument("region predicate " + predicate.name +
                                    " names unknown region " + region_name);
      }
      polygons.push_back(&region->polygon);
    }
    predicate_polygons.push_back(std::move(polygons));
  }
  const RegionPredicate* on_stove = domain.FindRegionPredicate(kOnStovePredicate);
  const int cook_frames =
      static_cast<int>(std::ceil(std::max(0.0, domain.cook_seconds) * tracks.fps - 1e-9));

  std::vector<std::string> latched;
  std::map<std::pair<size_t, size_t>, int> cooking_frames;  // (ingredient, container) → frames
  std::map<std::pair<size_t, size_t>, int> pouring_run;     // consecutive known pouring frames
  for (int frame = 0; frame < n; ++frame) {
    std::vector<std::string> state;
    for (size_t o = 0; o < models.size(); ++o) {
      const ObjectTrack* track = object_tracks[o];
      if (!track || moving[o][static_cast<size_t>(frame)]) continue;
      // A resting object keeps its pose through a dropout.
      const PoseSample* sample = NearestKnownSample(*track, frame);
      if (!sample) continue;
      const Eigen::Vector2d footprint_centre = sample->X_WO.translation().head<2>();
      for (size_t p = 0; p < domain.region_predicates.size(); ++p) {
        for (const Polygon2* polygon : predicate_polygons[p]) {
          if (PointInPolygon(*polygon, footprint_centre)) {
            state.push_back(MakeAtom(domain.region_predicates[p].name, models[o]->name));
            break;
          }
        }
      }
    }
    std::sort(state.begin(), state.end());

    for (size_t x = 0; x < models.size(); ++x) {
      if (!models[x]->ingredient || !object_tracks[x]) continue;
      for (size_t c = 0; c < models.size(); ++c) {
        if (!models[c]->container || c == x || !object_tracks[c]) continue;
        const std::string in_atom = MakeAtom(kInPredicate, models[x]->name, models[c]->name);
        const auto& sample_x = object_tracks[x]->samples;
        const auto& sample_c = object_tracks[c]->samples;
        const size_t f = static_cast<size_t>(frame);
        if (!SetContains(latched, in_atom) && f < sample_x.size() && f < sample_c.size() &&
            sample_x[f].known() && sample_c[f].known()) {
          // A pour holds for a few frames; one frame of a tracker's error does not pour.
          int& run = pouring_run[{x, c}];
          run = IsPouringPose(*models[c], sample_c[f].X_WO, sample_x[f].X_WO, models[x]->symmetries) ? run + 1 : 0;
          if (run >= kMinPouringFrames) {
            const int onset = frame - run + 1;
            latched = SetUnion(latched, {in_atom});
            for (int g = onset; g < frame; ++g)
              timeline.atoms[static_cast<size_t>(g)] = SetUnion(timeline.atoms[static_cast<size_t>(g)], {in_atom});
            timeline.onsets.push_back({in_atom, onset, models[c]->obj_id, models[x]->obj_id});
          }
        }
        if (!on_stove || !SetContains(latched, in_atom)) continue;
        const std::string cooked_atom = MakeAtom(kCookedPredicate, models[x]->name);
        int& count = cooking_frames[{x, c}];
        if (SetContains(state, MakeAtom(kOnStovePredicate, models[c]->name))) {
          ++count;
        } else {
          count = 0;
        }
        if (count >= std::max(1, cook_frames) && !SetContains(latched, cooked_atom)) {
          latched = SetUnion(latched, {cooked_atom});
          timeline.onsets.push_back({cooked_atom, frame, models[c]->obj_id, models[x]->obj_id});
        }
      }
    }
    timeline.atoms[static_cast<size_t>(frame)] = SetUnion(state, latched);
  }
  return timeline;
}

const std::vector<std::string>& StateBefore(const PredicateTimeline& timeline, const Segment& segment) {
  return timeline.At(segment.start_frame - 1);
}

const std::vector<std::string>& StateAfter(const PredicateTimeline& timeline, const Segment& segment) {
  return timeline.At(segment.end_frame + 1);
}

namespace {

// The segment of `obj_id` containing `frame`, else the last one ending before it; -1 if none.
int SegmentAtOrBefore(const std::vector<Segment>& segments, int obj_id, int frame,
                      bool allow_containing) {
  int best = -1;
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    if (s.obj_id != obj_id) continue;
    if (allow_containing && s.start_frame <= frame && frame <= s.end_frame) return static_cast<int>(i);
    if (s.end_frame <= frame && (best < 0 || s.end_frame > segments[static_cast<size_t>(best)].end_frame))
      best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

std::vector<std::string> SegmentTaskPredicates(const Domain& domain,
                                               const std::vector<Segment>& segments,
                                               const PredicateTimeline& timeline, int index) {
  if (index < 0 || index >= static_cast<int>(segments.size()))
    throw std::out_of_range("SegmentTaskPredicates: no segment " + std::to_string(index));
  const Segment& segment = segments[static_cast<size_t>(index)];
  const ObjectModel* object = domain.FindObjectById(segment.obj_id);
  if (!object) return {};
  std::vector<std::string> achieved;
  const auto& before = StateBefore(timeline, segment);
  for (const std::string& atom : SetDifference(StateAfter(timeline, segment), before)) {
    if (IsRegionAtom(domain, atom) && AtomInvolves(atom, object->name)) achieved.push_back(atom);
  }
  for (const LatchedOnset& onset : timeline.onsets) {
    const Atom parsed = ParseAtom(onset.atom);
    int owner = -1;
    if (parsed.name == kInPredicate) {
      owner = SegmentAtOrBefore(segments, onset.ingredient_obj_id, onset.frame, true);
    } else if (parsed.name == kCookedPredicate) {
      owner = SegmentAtOrBefore(segments, onset.container_obj_id, onset.frame, false);
      // A container that stood on the stove all along: the pour did the cooking.
      if (owner < 0) owner = SegmentAtOrBefore(segments, onset.ingredient_obj_id, onset.frame, true);
    }
    if (owner == index) achieved.push_back(onset.atom);
  }
  return SortedUnique(std::move(achieved));
}

std::vector<std::vector<std::string>> AllTaskPredicates(const Domain& domain,
                                                        const std::vector<Segment>& segments,
                                                        const PredicateTimeline& timeline) {
  std::vector<std::vector<std::string>> all;
  for (int i = 0; i < static_cast<int>(segments.size()); ++i)
    all.push_back(SegmentTaskPredicates(domain, segments, timeline, i));
  return all;
}

}  // namespace motive
