// Hand-built scenes for the reasoning tests: box meshes, a small kitchen
// domain after FORMATS.md, synthetic pose tracks with seeded tracker noise
// and dropouts, and exact axis-aligned geometry to inject.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/motion_predicate.h"
#include "reasoning/planning.h"
#include "reasoning/types.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace motive::test {

/// A box of the given extents with its origin at the centre of its bottom face.
inline TriangleMesh BoxMesh(double size_x, double size_y, double size_z) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size_x, (i & 2 ? 0.5 : -0.5) * size_y,
                               (i & 4 ? 1.0 : 0.0) * size_z);
  }
  // Outward-facing triangles of the six faces.
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh.triangles.emplace_back(f[0], f[1], f[2]);
  return mesh;
}

inline ObjectModel BoxObject(const std::string& name, int obj_id, double sx, double sy, double sz,
                             bool ingredient = false, bool container = false) {
  ObjectModel model;
  model.name = name;
  model.obj_id = obj_id;
  model.ingredient = ingredient;
  model.container = container;
  model.mesh = BoxMesh(sx, sy, sz);
  model.size = Eigen::Vector3d(sx, sy, sz);
  model.diameter = model.size.norm();
  return model;
}

inline Polygon2 Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

inline constexpr int kCrackerBox = 2;
inline constexpr int kSugarBox = 3;
inline constexpr int kSoupCan = 4;
inline constexpr int kBowl = 13;

/// The layout of FORMATS.md's domain.json example with box-shaped objects.
inline Domain KitchenDomain(bool with_stove_predicate = true) {
  Domain domain;
  domain.name = "test_kitchen";
  domain.table_min = {0.0, 0.0};
  domain.table_max = {1.2, 0.8};
  domain.regions = {{"workspace", Rectangle(0.3, 0.0, 0.9, 0.35)},
                    {"storage", Rectangle(0.3, 0.55, 0.9, 0.8)},
                    {"stove_left", Rectangle(0.0, 0.3, 0.25, 0.6)},
                    {"stove_right", Rectangle(0.95, 0.3, 1.2, 0.6)}};
  domain.region_predicates = {{"in_workspace", {"workspace"}}, {"in_storage", {"storage"}}};
  if (with_stove_predicate) domain.region_predicates.push_back({"on_stove", {"stove_left", "stove_right"}});
  domain.objects = {BoxObject("cracker_box", kCrackerBox, 0.16, 0.06, 0.21),
                    BoxObject("sugar_box", kSugarBox, 0.09, 0.04, 0.18),
                    BoxObject("tomato_soup_can", kSoupCan, 0.07, 0.07, 0.10, true),
                    BoxObject("bowl", kBowl, 0.16, 0.16, 0.06, false, true)};
  domain.cook_seconds = 2.0;
  return domain;
}

inline Eigen::Isometry3d PoseAt(double x, double y, double z = 0.0, double tilt_about_x = 0.0,
                                double yaw = 0.0) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(tilt_about_x, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(x, y, z);
  return X_WO;
}

struct Keyframe {
  int frame;
  Eigen::Isometry3d X_WO;
};

/// A fully observed track through `keyframes` (sorted by frame): held before
/// the first and after the last, smooth (cosine-eased) in between.
inline ObjectTrack TrackFromKeyframes(int obj_id, int num_frames, const std::vector<Keyframe>& keyframes) {
  if (keyframes.empty()) throw std::invalid_argument("TrackFromKeyframes: no keyframes");
  ObjectTrack track;
  track.obj_id = obj_id;
  track.samples.resize(static_cast<size_t>(num_frames));
  for (int f = 0; f < num_frames; ++f) {
    Eigen::Isometry3d X_WO = keyframes.front().X_WO;
    if (f >= keyframes.back().frame) {
      X_WO = keyframes.back().X_WO;
    } else {
      for (size_t k = 0; k + 1 < keyframes.size(); ++k) {
        const Keyframe& a = keyframes[k];
        const Keyframe& b = keyframes[k + 1];
        if (f < a.frame || f >= b.frame) continue;
        const double u = static_cast<double>(f - a.frame) / (b.frame - a.frame);
        const double eased = 0.5 - 0.5 * std::cos(M_PI * u);
        const Eigen::Quaterniond qa(a.X_WO.rotation()), qb(b.X_WO.rotation());
        X_WO.linear() = qa.slerp(eased, qb).toRotationMatrix();
        X_WO.translation() = (1 - eased) * a.X_WO.translation() + eased * b.X_WO.translation();
      }
    }
    auto& s = track.samples[static_cast<size_t>(f)];
    s.X_WO = X_WO;
    s.status = PoseStatus::kObserved;
    s.score = 1.0;
  }
  return track;
}

/// A carry from `from` to `to` over [start, end]: lifted by `lift` in the middle.
inline ObjectTrack CarryTrack(int obj_id, int num_frames, const Eigen::Isometry3d& from,
                              const Eigen::Isometry3d& to, int start, int end, double lift = 0.08) {
  Eigen::Isometry3d up_from = from, up_to = to;
  up_from.translation().z() += lift;
  up_to.translation().z() += lift;
  const int quarter = (end - start) / 4;
  return TrackFromKeyframes(obj_id, num_frames,
                            {{start, from}, {start + quarter, up_from}, {end - quarter, up_to}, {end, to}});
}

/// Adds Gaussian tracker noise: `sigma` metres per coordinate and
/// `sigma_angle` radians about a random axis, from a seeded generator.
inline void AddNoise(ObjectTrack& track, double sigma, double sigma_angle, uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto& s : track.samples) {
    if (!s.known()) continue;
    s.X_WO.translation() += sigma * Eigen::Vector3d(normal(generator), normal(generator), normal(generator));
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(generator), normal(generator), normal(generator)).normalized();
    s.X_WO.linear() = s.X_WO.linear() * Eigen::AngleAxisd(sigma_angle * normal(generator), axis).toRotationMatrix();
  }
}

inline void Drop(ObjectTrack& track, int first, int last) {
  for (int f = first; f <= last; ++f) track.samples[static_cast<size_t>(f)] = PoseSample{};
}

inline DemoTracks Tracks(int num_frames, std::vector<ObjectTrack> tracks, double fps = 30.0) {
  DemoTracks demo;
  demo.num_frames = num_frames;
  demo.fps = fps;
  demo.tracks = std::move(tracks);
  return demo;
}

inline Segment MakeSegment(int obj_id, int start, int end) {
  Segment s;
  s.obj_id = obj_id;
  s.start_frame = start;
  s.end_frame = end;
  return s;
}

/// The same, with a store id (for the edit and stale-decision rules, which name segments by id).
inline Segment MakeSegment(int64_t id, int obj_id, int start, int end) {
  Segment s = MakeSegment(obj_id, start, end);
  s.id = id;
  return s;
}

// ---- exact axis-aligned geometry (valid for unrotated boxes) ----

inline Eigen::AlignedBox3d PlacedBounds(const std::vector<Eigen::Vector3d>& vertices,
                                        const Eigen::Isometry3d& X_WO) {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(X_WO * v);
  return box;
}

inline ConvexHull3 BoxHull(const Eigen::AlignedBox3d& box) {
  ConvexHull3 hull;
  const TriangleMesh unit = BoxMesh(1, 1, 1);
  for (const auto& v : unit.vertices) {
    const Eigen::Vector3d u(v.x() + 0.5, v.y() + 0.5, v.z());
    hull.vertices.push_back(box.min() + u.cwiseProduct(box.sizes()));
  }
  hull.triangles = unit.triangles;
  return hull;
}

inline bool StrictlyOverlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (a.min().array() < b.max().array()).all() && (b.min().array() < a.max().array()).all();
}

/// Swept hull = bounding box of the swept mesh; intersection = box overlap.
inline MotionGeometry AxisAlignedGeometry() {
  MotionGeometry geometry;
  geometry.swept_hull = [](const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& poses) {
    Eigen::AlignedBox3d box;
    for (const auto& X_WO : poses) box.extend(PlacedBounds(mesh.vertices, X_WO));
    return BoxHull(box);
  };
  geometry.intersects = [](const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO, const ConvexHull3& hull) {
    return StrictlyOverlap(PlacedBounds(mesh.vertices, X_WO), PlacedBounds(hull.vertices, Eigen::Isometry3d::Identity()));
  };
  return geometry;
}

/// Exact planar optimum for boxes on an open table: the straight-line
/// distance to the nearest rectangle of the goal, or the smallest x-y shift
/// that separates the moved box from the (single) hull's bounding box.
/// Counts its calls.
struct ExactCostOracle {
  int* calls = nullptr;

  PlanResult operator()(const PlanningQuery& query, const PlannerOptions&) const {
    if (calls) ++*calls;
    PlanResult result;
    const Eigen::Vector3d start = query.X_WO_start.translation();
    double cost = std::numeric_limits<double>::infinity();
    Eigen::Vector2d target = start.head<2>();
    if (query.goal.kind == GoalRegion::Kind::kInsidePolygons) {
      for (const Polygon2& polygon : query.goal.polygons) {
        Eigen::AlignedBox2d rect;
        for (const auto& p : polygon) rect.extend(p);
        const Eigen::Vector2d nearest = start.head<2>().cwiseMax(rect.min()).cwiseMin(rect.max());
        const double d = (nearest - start.head<2>()).norm();
        if (d < cost) cost = d, target = nearest;
      }
    } else {
      if (query.goal.hulls.size() != 1) throw std::logic_error("ExactCostOracle: one hull only");
      const Eigen::AlignedBox3d hull = PlacedBounds(query.goal.hulls[0].vertices, Eigen::Isometry3d::Identity());
      const Eigen::AlignedBox3d moved = PlacedBounds(query.moved_mesh->vertices, query.X_WO_start);
      if (!StrictlyOverlap(moved, hull)) {
        cost = 0.0;
      } else {
        for (int axis = 0; axis < 2; ++axis) {
          const double up = hull.max()[axis] - moved.min()[axis];
          const double down = moved.max()[axis] - hull.min()[axis];
          if (up < cost) cost = up, target = start.head<2>() + up * Eigen::Vector2d::Unit(axis);
          if (down < cost) cost = down, target = start.head<2>() - down * Eigen::Vector2d::Unit(axis);
        }
      }
    }
    result.status = cost == 0.0 ? PlanStatus::kAlreadySatisfied : PlanStatus::kExactSolution;
    result.cost = cost;
    result.path = {start, Eigen::Vector3d(target.x(), target.y(), start.z())};
    return result;
  }
};

// The cooking story: pour the can into the bowl in the workspace, put the
// bowl on the stove for `stove_frames`, bring it back.
struct CookingScene {
  DemoTracks tracks;
  std::vector<Segment> segments;  // pour, bowl to stove, bowl back
};

inline CookingScene Cooking(int stove_frames) {
  const int n = 200 + stove_frames;
  CookingScene scene;
  const Eigen::Isometry3d bowl_home = PoseAt(0.5, 0.2);
  const Eigen::Isometry3d stove = PoseAt(0.12, 0.45);
  const Eigen::Isometry3d over = PoseAt(0.5, 0.2, 0.15);
  const Eigen::Isometry3d tilted = PoseAt(0.5, 0.2, 0.15, 2.1);
  ObjectTrack can = TrackFromKeyframes(
      kSoupCan, n, {{10, PoseAt(0.7, 0.65)}, {30, over}, {40, tilted}, {50, tilted}, {60, over}, {80, PoseAt(0.7, 0.65)}});
  const int back = 130 + stove_frames;
  ObjectTrack bowl = TrackFromKeyframes(
      kBowl, n, {{90, bowl_home}, {120, stove}, {back, stove}, {back + 30, bowl_home}});
  scene.tracks = Tracks(n, {can, bowl});
  scene.segments = {MakeSegment(kSoupCan, 10, 80), MakeSegment(kBowl, 90, 120),
                    MakeSegment(kBowl, back, back + 30)};
  return scene;
}

}  // namespace motive::test

namespace motive::test {

/// The paper's Figure 1: a cracker box stands in the way of the bowl, which
/// is carried from (0.60, 0.48) onto the left stove over frames [110, 170];
/// the box is carried from `box_start` to `box_end` over [30, 80] first.
/// The bowl's swept volume covers y in [0.40, 0.56] over x in [0.04, 0.68].
struct FigureOneScene {
  DemoTracks tracks;
  std::vector<Segment> segments;  // box, bowl
};

inline FigureOneScene FigureOne(const Eigen::Vector2d& box_start, const Eigen::Vector2d& box_end,
                                double noise, uint64_t seed) {
  const int n = 200;
  FigureOneScene scene;
  ObjectTrack box = CarryTrack(kCrackerBox, n, PoseAt(box_start.x(), box_start.y()),
                               PoseAt(box_end.x(), box_end.y()), 30, 80);
  ObjectTrack bowl = CarryTrack(kBowl, n, PoseAt(0.60, 0.48), PoseAt(0.12, 0.48), 110, 170);
  if (noise > 0) {
    AddNoise(box, noise, 0.0, seed);
    AddNoise(bowl, noise, 0.0, seed + 1);
  }
  scene.tracks = Tracks(n, {box, bowl});
  scene.segments = {MakeSegment(kCrackerBox, 30, 80), MakeSegment(kBowl, 110, 170)};
  return scene;
}

/// Motion: the box stands at the storage edge of the bowl's way; the nearest
/// clear spot (y = 0.59) lies in storage (which starts at y = 0.55), and it
/// goes there: C*(s→storage) = 0.03, C*(s→clear) = 0.07, C(ξ) ≈ 0.08.
inline FigureOneScene FigureOneMotion(double noise = 0.003, uint64_t seed = 1) {
  return FigureOne({0.40, 0.52}, {0.40, 0.60}, noise, seed);
}

/// Task: the box stands at the workspace edge of the bowl's way; a 3 cm step
/// back would clear it, but it is carried deep into storage:
/// C*(s→storage) = 0.15, C*(s→clear) = 0.03, C(ξ) ≈ 0.30.
inline FigureOneScene FigureOneTask(double noise = 0.003, uint64_t seed = 1) {
  return FigureOne({0.40, 0.40}, {0.40, 0.70}, noise, seed);
}

}  // namespace motive::test
