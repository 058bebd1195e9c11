#include "samples/kitchen.h"

#include "reasoning/atoms.h"
#include "reasoning/numeric.h"
#include "reasoning/polygon2.h"
#include "reasoning/predicates.h"
#include "samples/demonstrator.h"
#include "samples/procedural_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace motive {
namespace {

constexpr double kFps = 30.0;

// Spacing kept between resting objects, and between an object moved out of
// the way and the swept volume it unblocks.
constexpr double kRestGap = 0.015;
constexpr double kClearGap = 0.01;
constexpr double kCarryClearance = 0.01;

// The example layout of FORMATS.md, which KitchenDomain() writes; the
// layouts below are designed against these numbers.
constexpr double kStorageFrontY = 0.55;
constexpr double kStorageBackY = 0.80;

const char* const kIngredients[] = {"tomato_soup_can", "potted_meat_can"};
const char* const kSteps[] = {"pour", "cook"};
const char* const kBlockers[] = {"cracker_box", "mustard_bottle", "sugar_box"};

// A layout or motion that does not satisfy the design: the demonstrator
// draws another one.
struct Rejected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Uniform(std::mt19937_64& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}

double Normal(std::mt19937_64& rng, double sigma) {
  return std::normal_distribution<double>(0.0, sigma)(rng);
}

Polygon2 RegionPolygon(const Domain& domain, const std::string& name) {
  const Region* region = domain.FindRegion(name);
  if (!region) throw std::logic_error("kitchen domain has no region " + name);
  return region->polygon;
}

// How far `point` lies inside `polygon` (negative outside).
double Depth(const Polygon2& polygon, const Eigen::Vector2d& point) {
  const double d = planar::DistanceToBoundary(polygon, point);
  return PointInPolygon(polygon, point) ? d : -d;
}

Polygon2 HullOfMotion(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO_start,
                      const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Vector2d> points = FootprintOf(mesh, X_WO_start);
  for (const auto& X_WO : poses)
    for (const auto& p : FootprintOf(mesh, X_WO)) points.push_back(p);
  return planar::ConvexHull(std::move(points));
}

// Half the extent of an object's outline along unit direction `n`.
double Reach(const TriangleMesh& mesh, double yaw, const Eigen::Vector2d& n) {
  double reach = 0.0;
  for (const auto& p : FootprintOf(mesh, RestingPose(0.0, 0.0, yaw))) reach = std::max(reach, p.dot(n));
  return reach;
}

// One demonstration being put together: the objects' current poses and the
// frames recorded so far.
class Recording {
 public:
  explicit Recording(std::vector<Eigen::Isometry3d> start) : current_(std::move(start)) {}
  void Rest(int frames) {
    for (int i = 0; i < frames; ++i) frames_.push_back(current_);
  }
  void Move(size_t object, const std::vector<Eigen::Isometry3d>& poses) {
    for (const auto& X_WO : poses) {
      current_[object] = X_WO;
      frames_.push_back(current_);
    }
  }
  const std::vector<Eigen::Isometry3d>& current() const { return current_; }
  std::vector<std::vector<Eigen::Isometry3d>>& frames() { return frames_; }

 private:
  std::vector<Eigen::Isometry3d> current_;
  std::vector<std::vector<Eigen::Isometry3d>> frames_;
};

class KitchenDemonstrator {
 public:
  KitchenDemonstrator(const Domain& domain, const KitchenTask& task, int index_in_task, bool mirrored,
                      std::mt19937_64& rng)
      : domain_(domain), task_(task), index_in_task_(index_in_task), mirrored_(mirrored), rng_(rng) {
    for (size_t i = 0; i < domain.objects.size(); ++i) {
      const std::string& name = domain.objects[i].name;
      if (name == task.ingredient) f_ = i;
      else if (name == task.blocker) b_ = i;
      else if (domain.objects[i].container) bowl_ = i;
      else idle_.push_back(i);
    }
    if (f_ == kNone || b_ == kNone || bowl_ == kNone || idle_.size() != 3)
      throw std::logic_error("kitchen domain does not have the task's objects");
    bounds_min_ = domain.table_min;
    bounds_max_ = domain.table_max;
  }

  std::vector<std::vector<Eigen::Isometry3d>> Demonstrate();

 private:
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();

  const TriangleMesh& Mesh(size_t i) const { return domain_.objects[i].mesh; }
  double Height(size_t i) const { return Mesh(i).Bounds().max().z(); }
  double MirrorX(double x) const { return mirrored_ ? domain_.table_min.x() + domain_.table_max.x() - x : x; }
  // A resting pose given in the layout's own (unmirrored) coordinates.
  Eigen::Isometry3d Place(double x, double y, double yaw) const {
    return RestingPose(MirrorX(x), y, mirrored_ ? -yaw : yaw);
  }
  std::vector<TableObstacle> Obstacles(const std::vector<Eigen::Isometry3d>& poses,
                                       const std::vector<size_t>& objects) const {
    std::vector<TableObstacle> obstacles;
    for (size_t i : objects) obstacles.push_back({FootprintOf(Mesh(i), poses[i]), Height(i)});
    return obstacles;
  }
  std::vector<Eigen::Isometry3d> Carry(size_t object, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to,
                                       double transit_height, const std::vector<TableObstacle>& obstacles) {
    MotionStyle style = style_;
    style.speed *= Uniform(rng_, 0.9, 1.1);
    return CarryMotion(Mesh(object), from, to, transit_height, obstacles, kCarryClearance, bounds_min_,
                       bounds_max_, style, rng_);
  }
  int Frames(double seconds) const { return static_cast<int>(std::lround(seconds * kFps)); }
  int Pause() { return Frames(Uniform(rng_, 0.3, 1.0)); }

  void LayOut();
  Eigen::Isometry3d ChooseBlockerDestination(const std::vector<Polygon2>& later_hulls,
                                             const std::vector<Polygon2>& resting);
  void CheckCollisionFree(const std::vector<std::vector<Eigen::Isometry3d>>& frames) const;

  const Domain& domain_;
  const KitchenTask& task_;
  const int index_in_task_;
  const bool mirrored_;
  std::mt19937_64& rng_;
  size_t f_ = kNone, b_ = kNone, bowl_ = kNone;
  std::vector<size_t> idle_;
  Eigen::Vector2d bounds_min_, bounds_max_;
  MotionStyle style_;
  bool hard_layout_ = false;

  // The layout: start poses, where the bowl goes, where F is set down.
  std::vector<Eigen::Isometry3d> start_;
  Eigen::Isometry3d X_W_bowl_stove_, X_W_bowl_end_, X_W_f_end_;
};

void KitchenDemonstrator::LayOut() {
  const bool pour_blocked = task_.blocked_step == "pour";
  start_.assign(domain_.objects.size(), Eigen::Isometry3d::Identity());
  const double bowl_radius = 0.5 * domain_.objects[bowl_].size.head<2>().maxCoeff();
  const Eigen::Vector2d across(0.0, 1.0);

  // Every layout is drawn for its left-hand version (in the unmirrored
  // frame); mirroring swaps the stoves. The blocked path runs along x, except
  // in the cook layout near the workspace where it heads diagonally to the
  // stove. In the "hard" layouts it runs just in front of storage, so that
  // the nearest place clear of it lies just inside storage.
  double yaw_f = Uniform(rng_, 0.0, 2.0 * kPi);
  if (domain_.objects[f_].size.x() < domain_.objects[f_].size.y() - 1e-3)
    yaw_f = kPi / 2.0 + Uniform(rng_, -0.1, 0.1);  // the narrow side across the path
  double yaw_b = Uniform(rng_, -0.12, 0.12);
  const double reach_b = Reach(Mesh(b_), yaw_b, across);
  const double reach_f = Reach(Mesh(f_), yaw_f, across);
  const double inside_storage = Uniform(rng_, 0.03, 0.045);
  const double sway_allowance = 0.006;
  // In the layouts by storage, a blocker that is only cleared away stands on
  // the storage side of the blocked path, so the nearest place clear of it is
  // just inside storage (the hard case); one that belongs in storage stands
  // on the far side, so that storing it is a longer errand than clearing the
  // way, which is what makes the intent visible in the motion (with both
  // predicates true at the end pose, Eq. 2 compares C*(s→g) alone).
  const double hard_side = task_.blocker_to_storage ? -1.0 : 1.0;
  // How far off the path's middle the blocker stands in those layouts: one
  // that belongs in storage stands well off it on the far side, so storing
  // it is clearly the longer errand (by 3-6 cm of path, several times the
  // planner's error) rather than a near tie decided by sampling noise.
  const double hard_offset =
      hard_side * (task_.blocker_to_storage ? Uniform(rng_, 0.03, 0.045) : Uniform(rng_, 0.012, 0.025));
  Eigen::Vector2d p_f, p_b, p_bowl, p_stove, p_bowl_end;
  if (pour_blocked) {
    const double y_path = hard_layout_
                              ? kStorageFrontY + inside_storage - reach_b - kClearGap - reach_f - sway_allowance
                              : Uniform(rng_, 0.17, 0.22);
    p_f = {Uniform(rng_, 0.39, 0.43), y_path + Uniform(rng_, -0.004, 0.004)};
    p_bowl = {p_f.x() + Uniform(rng_, 0.28, 0.32), y_path + Uniform(rng_, -0.004, 0.004)};
    p_b = {0.5 * (p_f.x() + p_bowl.x()) + Uniform(rng_, -0.01, 0.01),
           y_path + (hard_layout_ ? hard_offset : Uniform(rng_, -0.015, 0.015))};
    p_stove = {Uniform(rng_, 1.06, 1.09), Uniform(rng_, 0.42, 0.48)};
    p_bowl_end = {p_bowl.x() + Uniform(rng_, -0.02, 0.05), Uniform(rng_, 0.16, 0.24)};
  } else if (hard_layout_) {
    const double y_path = kStorageFrontY + inside_storage - reach_b - kClearGap - bowl_radius - sway_allowance;
    // The bowl comes back from the stove to the left end of the workspace, so
    // that its return trip leaves the far side of the blocked path open:
    // otherwise it sweeps the places below the blocker and the nearest place
    // clear of both trips is across the path, as far as storage is.
    p_bowl = {Uniform(rng_, 0.66, 0.70), y_path};
    p_stove = {Uniform(rng_, 0.11, 0.14), y_path + Uniform(rng_, -0.008, 0.008)};
    p_b = {Uniform(rng_, 0.44, 0.48), y_path + hard_offset};
    p_f = {p_bowl.x() + Uniform(rng_, 0.20, 0.23), y_path + Uniform(rng_, -0.02, 0.0)};
    p_bowl_end = {Uniform(rng_, 0.32, 0.37), Uniform(rng_, 0.10, 0.20)};
  } else {
    p_bowl = {Uniform(rng_, 0.50, 0.55), Uniform(rng_, 0.20, 0.26)};
    p_stove = {Uniform(rng_, 0.11, 0.14), Uniform(rng_, 0.40, 0.46)};
    const Eigen::Vector2d along = (p_stove - p_bowl).normalized();
    const Eigen::Vector2d normal(-along.y(), along.x());
    p_b = p_bowl + Uniform(rng_, 0.45, 0.55) * (p_stove - p_bowl) + Uniform(rng_, -0.015, 0.015) * normal;
    yaw_b += std::atan2(along.y(), along.x());
    p_f = {p_bowl.x() + Uniform(rng_, 0.26, 0.30), p_bowl.y() + Uniform(rng_, -0.03, 0.03)};
    p_bowl_end = {Uniform(rng_, 0.46, 0.60), Uniform(rng_, 0.16, 0.24)};
  }
  const double yaw_bowl = Uniform(rng_, 0.0, 2.0 * kPi);
  start_[f_] = Place(p_f.x(), p_f.y(), yaw_f);
  start_[b_] = Place(p_b.x(), p_b.y(), yaw_b);
  start_[bowl_] = Place(p_bowl.x(), p_bowl.y(), yaw_bowl);
  X_W_bowl_stove_ = Place(p_stove.x(), p_stove.y(), yaw_bowl + Normal(rng_, 0.3));
  X_W_bowl_end_ = Place(p_bowl_end.x(), p_bowl_end.y(), yaw_bowl + Normal(rng_, 0.3));
  X_W_f_end_ = Place(p_f.x() + Uniform(rng_, -0.01, 0.01), p_f.y() + Uniform(rng_, -0.01, 0.01),
                     yaw_f + Normal(rng_, 0.06));

  // The objects that take no part wait in the table's corners, outside every
  // region and away from every path.
  std::array<Eigen::Vector2d, 4> corners = {Eigen::Vector2d(0.10, 0.10), Eigen::Vector2d(1.10, 0.10),
                                            Eigen::Vector2d(0.12, 0.70), Eigen::Vector2d(1.08, 0.70)};
  std::shuffle(corners.begin(), corners.end(), rng_);
  for (size_t k = 0; k < idle_.size(); ++k)
    start_[idle_[k]] = Place(corners[k].x() + Uniform(rng_, -0.012, 0.012),
                             corners[k].y() + Uniform(rng_, -0.012, 0.012), Uniform(rng_, 0.0, 2.0 * kPi));

  // Everything rests on the table, apart from the others.
  std::vector<Polygon2> outlines;
  for (size_t i = 0; i < start_.size(); ++i) outlines.push_back(FootprintOf(Mesh(i), start_[i]));
  for (const auto& outline : outlines)
    for (const auto& p : outline)
      if ((p.array() < bounds_min_.array() + 0.005).any() || (p.array() > bounds_max_.array() - 0.005).any())
        throw Rejected("an object overhangs the table");
  for (size_t i = 0; i < outlines.size(); ++i)
    for (size_t j = i + 1; j < outlines.size(); ++j)
      if (!ConvexPolygonsClear(outlines[i], outlines[j], kRestGap)) throw Rejected("objects too close at the start");
  const auto clear_of_others = [&](size_t object, const Eigen::Isometry3d& X_WO, const std::vector<size_t>& others) {
    const Polygon2 outline = FootprintOf(Mesh(object), X_WO);
    for (size_t i : others)
      if (!ConvexPolygonsClear(outline, outlines[i], kRestGap)) return false;
    return true;
  };
  std::vector<size_t> not_f_b, not_bowl_b;
  for (size_t i = 0; i < start_.size(); ++i) {
    if (i != f_ && i != b_) not_f_b.push_back(i);
    if (i != bowl_ && i != b_ && i != f_) not_bowl_b.push_back(i);
  }
  if (!clear_of_others(f_, X_W_f_end_, not_f_b)) throw Rejected("the ingredient's place is taken");
  const Polygon2 f_end_outline = FootprintOf(Mesh(f_), X_W_f_end_);
  for (const auto& X_W_bowl : {X_W_bowl_stove_, X_W_bowl_end_}) {
    const Polygon2 outline = FootprintOf(Mesh(bowl_), X_W_bowl);
    if (!clear_of_others(bowl_, X_W_bowl, not_bowl_b) || !ConvexPolygonsClear(outline, f_end_outline, kRestGap))
      throw Rejected("the bowl's place is taken");
  }
}

Eigen::Isometry3d KitchenDemonstrator::ChooseBlockerDestination(const std::vector<Polygon2>& later_hulls,
                                                                const std::vector<Polygon2>& resting) {
  const Polygon2 storage = RegionPolygon(domain_, "storage");
  const Eigen::Vector2d p_start = start_[b_].translation().head<2>();
  const double yaw_start = std::atan2(start_[b_].linear()(1, 0), start_[b_].linear()(0, 0));
  const double yaw = yaw_start + Normal(rng_, 0.05);
  const Polygon2 outline_at_origin = FootprintOf(Mesh(b_), RestingPose(0.0, 0.0, yaw));

  // Where the person aims: well inside storage near the blocker's side of
  // the table (intended), or the blocker's own place (then the nearest place
  // that clears the later motions).
  Eigen::Vector2d aim = p_start;
  double search_radius = 0.45;
  if (task_.blocker_to_storage) {
    // Near the blocker's side of storage, but not heaped against its ends.
    const double low = 0.38 + Uniform(rng_, 0.0, 0.06);
    const double high = 0.82 - Uniform(rng_, 0.0, 0.06);
    aim = {std::clamp(p_start.x() + Normal(rng_, 0.04), low, high), Uniform(rng_, 0.64, 0.70)};
    search_radius = 0.15;
  }
  // Grid offsets nearest first, so that the first valid place is the nearest.
  const double step = 0.005;
  const int cells = static_cast<int>(std::ceil(search_radius / step));
  std::vector<Eigen::Vector2d> offsets;
  for (int i = -cells; i <= cells; ++i)
    for (int j = -cells; j <= cells; ++j)
      if (std::hypot(i, j) * step <= search_radius) offsets.emplace_back(i * step, j * step);
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.squaredNorm() < b.squaredNorm(); });
  double best_distance = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best = aim;
  for (const Eigen::Vector2d& offset : offsets) {
    const Eigen::Vector2d c = aim + offset;
    bool valid = true;
    // Most places near a blocker lie inside the volume it blocks: a cheap
    // point test rules them out before the polygon tests.
    for (const auto& h : later_hulls)
      if (valid && planar::ConvexContainsStrictly(h, c, 0.0)) valid = false;
    if (!valid) continue;
    Polygon2 outline = outline_at_origin;
    for (auto& p : outline) {
      p += c;
      if ((p.array() < bounds_min_.array() + 0.01).any() || (p.array() > bounds_max_.array() - 0.01).any())
        valid = false;
    }
    if (!valid) continue;
    if (task_.blocker_to_storage) {
      if (c.y() < kStorageFrontY + 0.08) continue;  // well inside
      for (const auto& p : outline)
        if (Depth(storage, p) < 0.005) valid = false;
      if (!valid) continue;
    }
    for (const auto& r : resting)
      if (valid && !ConvexPolygonsClear(outline, r, kRestGap)) valid = false;
    for (const auto& h : later_hulls)
      if (valid && !ConvexPolygonsClear(outline, h, kClearGap)) valid = false;
    if (!valid) continue;
    best_distance = offset.norm();
    best = c;
    break;
  }
  if (!std::isfinite(best_distance)) throw Rejected("no place for the blocker");
  Eigen::Isometry3d X_WB = RestingPose(best.x(), best.y(), yaw);
  if (!task_.blocker_to_storage) {
    // A person overshoots the bare minimum a little.
    const Eigen::Vector2d away = best - p_start;
    if (away.norm() > 1e-6) {
      const Eigen::Vector2d nudged = best + Uniform(rng_, 0.0, 0.008) * away.normalized();
      const Polygon2 outline = FootprintOf(Mesh(b_), RestingPose(nudged.x(), nudged.y(), yaw));
      bool valid = true;
      for (const auto& r : resting) valid = valid && ConvexPolygonsClear(outline, r, kRestGap);
      for (const auto& h : later_hulls) valid = valid && ConvexPolygonsClear(outline, h, kClearGap);
      if (valid) X_WB = RestingPose(nudged.x(), nudged.y(), yaw);
    }
  }
  const double depth = Depth(storage, X_WB.translation().head<2>());
  if (!task_.blocker_to_storage) {
    if (hard_layout_ && depth < 0.012) throw Rejected("the nearest clear place is not inside storage");
    if (!hard_layout_ && depth > -0.03) throw Rejected("the nearest clear place is near storage");
  }
  return X_WB;
}

void KitchenDemonstrator::CheckCollisionFree(const std::vector<std::vector<Eigen::Isometry3d>>& frames) const {
  const size_t n = domain_.objects.size();
  for (size_t f = 1; f < frames.size(); ++f) {
    for (size_t moving = 0; moving < n; ++moving) {
      if (frames[f][moving].isApprox(frames[f - 1][moving], 0.0)) continue;
      const TriangleMesh& mesh = Mesh(moving);
      double z_low = std::numeric_limits<double>::infinity();
      for (const auto& v : mesh.vertices) z_low = std::min(z_low, (frames[f][moving] * v).z());
      if (z_low < -1e-6) throw Rejected("an object went through the table");
      const Polygon2 outline = FootprintOf(mesh, frames[f][moving]);
      for (size_t other = 0; other < n; ++other) {
        if (other == moving) continue;
        if (z_low > Height(other) + 0.002) continue;
        if (!ConvexPolygonsClear(outline, FootprintOf(Mesh(other), frames[f][other]), 0.002))
          throw Rejected("a carried object touched another");
      }
    }
  }
}

std::vector<std::vector<Eigen::Isometry3d>> KitchenDemonstrator::Demonstrate() {
  hard_layout_ = index_in_task_ % 2 == 0;
  style_.speed = Uniform(rng_, 0.22, 0.34);
  style_.base_seconds = Uniform(rng_, 0.4, 0.6);
  style_.sway_radians = Uniform(rng_, 0.02, 0.04);
  style_.fps = kFps;
  LayOut();
  const bool pour_blocked = task_.blocked_step == "pour";
  const bool blocker_first = pour_blocked || std::bernoulli_distribution(0.5)(rng_);

  // The later motions are planned first, as if B were already gone, because
  // where B may go depends on the volume they sweep.
  std::vector<size_t> idle_and_b_start = idle_;
  if (!blocker_first) idle_and_b_start.push_back(b_);
  const ObjectModel& bowl = domain_.objects[bowl_];
  const double pour_height = Height(bowl_) + Uniform(rng_, 0.03, 0.055);
  Eigen::Isometry3d X_W_held = start_[f_];
  X_W_held.translation() = Eigen::Vector3d(start_[bowl_].translation().x(), start_[bowl_].translation().y(),
                                           pour_height);
  const Eigen::Vector2d pour_direction =
      (start_[bowl_].translation() - start_[f_].translation()).head<2>().normalized();
  std::vector<Eigen::Isometry3d> pour = Carry(f_, start_[f_], X_W_held, pour_height, Obstacles(start_, idle_and_b_start));
  const std::vector<Eigen::Isometry3d> tilt =
      PourMotion(Mesh(f_), X_W_held, pour_direction, Uniform(rng_, 1.85, 2.1), Uniform(rng_, 0.45, 0.65),
                 Uniform(rng_, 0.8, 1.2), kFps);
  pour.insert(pour.end(), tilt.begin(), tilt.end());
  const std::vector<Eigen::Isometry3d> retreat =
      Carry(f_, X_W_held, X_W_f_end_, pour_height, Obstacles(start_, idle_and_b_start));
  pour.insert(pour.end(), retreat.begin(), retreat.end());

  std::vector<Eigen::Isometry3d> after_pour = start_;
  after_pour[f_] = X_W_f_end_;
  std::vector<size_t> idle_and_f = idle_;
  idle_and_f.push_back(f_);
  const std::vector<Eigen::Isometry3d> to_stove =
      Carry(bowl_, start_[bowl_], X_W_bowl_stove_, Uniform(rng_, 0.05, 0.10), Obstacles(after_pour, idle_and_f));
  after_pour[bowl_] = X_W_bowl_stove_;
  const std::vector<Eigen::Isometry3d> to_workspace =
      Carry(bowl_, X_W_bowl_stove_, X_W_bowl_end_, Uniform(rng_, 0.05, 0.10), Obstacles(after_pour, idle_and_f));

  const Polygon2 pour_hull = HullOfMotion(Mesh(f_), start_[f_], pour);
  const Polygon2 stove_hull = HullOfMotion(Mesh(bowl_), start_[bowl_], to_stove);
  const Polygon2 return_hull = HullOfMotion(Mesh(bowl_), X_W_bowl_stove_, to_workspace);
  const Polygon2 b_start = FootprintOf(Mesh(b_), start_[b_]);
  const Polygon2& blocked_hull = pour_blocked ? pour_hull : stove_hull;
  if (ConvexPolygonsClear(b_start, blocked_hull, -0.01)) throw Rejected("the blocker is not in the way");
  if (pour_blocked && !(ConvexPolygonsClear(b_start, stove_hull, 0.005) && ConvexPolygonsClear(b_start, return_hull, 0.005)))
    throw Rejected("the blocker is in the way of the bowl too");
  if (!pour_blocked && !ConvexPolygonsClear(b_start, pour_hull, 0.005))
    throw Rejected("the blocker is in the way of the pour too");
  for (size_t i : idle_)
    for (const auto& hull : {pour_hull, stove_hull, return_hull})
      if (!ConvexPolygonsClear(FootprintOf(Mesh(i), start_[i]), hull, 0.01)) throw Rejected("an idle object is in the way");
  for (const auto& X_W_f : {start_[f_], X_W_f_end_})
    for (const auto& hull : {stove_hull, return_hull})
      if (!ConvexPolygonsClear(FootprintOf(Mesh(f_), X_W_f), hull, 0.005))
        throw Rejected("the ingredient is in the bowl's way");

  std::vector<Polygon2> later_hulls = {stove_hull, return_hull};
  if (blocker_first) later_hulls.push_back(pour_hull);
  std::vector<Polygon2> resting = {FootprintOf(Mesh(f_), start_[f_]), FootprintOf(Mesh(f_), X_W_f_end_),
                                   FootprintOf(Mesh(bowl_), start_[bowl_])};
  for (size_t i : idle_) resting.push_back(FootprintOf(Mesh(i), start_[i]));
  const Eigen::Isometry3d X_W_b_end = ChooseBlockerDestination(later_hulls, resting);

  std::vector<Eigen::Isometry3d> when_b_moves = start_;
  if (!blocker_first) when_b_moves[f_] = X_W_f_end_;
  std::vector<size_t> all_but_b;
  for (size_t i = 0; i < start_.size(); ++i)
    if (i != b_) all_but_b.push_back(i);
  const std::vector<Eigen::Isometry3d> move_b = Carry(b_, start_[b_], X_W_b_end, Uniform(rng_, 0.06, 0.13),
                                                      Obstacles(when_b_moves, all_but_b));

  Recording recording(start_);
  recording.Rest(Frames(Uniform(rng_, 0.6, 1.0)));
  if (blocker_first) {
    recording.Move(b_, move_b);
    recording.Rest(Pause());
    recording.Move(f_, pour);
  } else {
    recording.Move(f_, pour);
    recording.Rest(Pause());
    recording.Move(b_, move_b);
  }
  recording.Rest(Pause());
  recording.Move(bowl_, to_stove);
  recording.Rest(static_cast<int>(std::ceil(Uniform(rng_, 1.4, 1.75) * domain_.cook_seconds * kFps)));
  recording.Move(bowl_, to_workspace);
  recording.Rest(Frames(Uniform(rng_, 0.6, 1.0)));
  auto& frames = recording.frames();
  CheckCollisionFree(frames);

  // The facts the ground truth states hold in the world frame.
  int pouring_frames = 0;
  for (const auto& frame : frames)
    if (IsPouringPose(bowl, frame[bowl_], frame[f_])) ++pouring_frames;
  if (pouring_frames < 10) throw Rejected("the ingredient was not poured");
  if (Depth(RegionPolygon(domain_, "workspace"), X_W_bowl_end_.translation().head<2>()) < 0.02)
    throw Rejected("the bowl does not end in the workspace");
  const std::string stove = (pour_blocked != mirrored_) ? "stove_right" : "stove_left";
  if (Depth(RegionPolygon(domain_, stove), X_W_bowl_stove_.translation().head<2>()) < 0.02)
    throw Rejected("the bowl is not on the stove");
  return std::move(frames);
}

}  // namespace

std::string KitchenTask::Name() const {
  return ingredient + "/" + blocked_step + "/" + blocker + "/" + (blocker_to_storage ? "storage" : "none");
}

std::vector<std::string> KitchenTask::Goal() const {
  std::vector<std::string> goal = {MakeAtom("in", ingredient, "bowl"), MakeAtom("cooked", ingredient),
                                   MakeAtom("in_workspace", "bowl")};
  if (blocker_to_storage) goal.push_back(MakeAtom("in_storage", blocker));
  return SortedUnique(std::move(goal));
}

std::vector<KitchenTask> KitchenTasks() {
  std::vector<KitchenTask> tasks;
  for (const char* ingredient : kIngredients)
    for (const char* step : kSteps)
      for (const char* blocker : kBlockers)
        for (bool to_storage : {true, false}) tasks.push_back({ingredient, step, blocker, to_storage});
  return tasks;
}

const KitchenTask& KitchenTaskOfDemo(int demo_number, int demos_per_task) {
  static const std::vector<KitchenTask> tasks = KitchenTasks();
  if (demos_per_task < 1 || demo_number < 1 || demo_number > demos_per_task * static_cast<int>(tasks.size()))
    throw std::invalid_argument("KitchenTaskOfDemo: demo " + std::to_string(demo_number) + " does not exist with " +
                                std::to_string(demos_per_task) + " demos per task");
  return tasks[static_cast<size_t>((demo_number - 1) / demos_per_task)];
}

Domain KitchenDomain() {
  Domain domain;
  domain.name = "mockup_kitchen";
  domain.table_min = {0.0, 0.0};
  domain.table_max = {1.2, 0.8};
  const auto box = [](double x0, double y0, double x1, double y1) {
    return Polygon2{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  domain.regions = {{"workspace", box(0.3, 0.0, 0.9, 0.35)},
                    {"storage", box(0.3, kStorageFrontY, 0.9, kStorageBackY)},
                    {"stove_left", box(0.0, 0.3, 0.25, 0.6)},
                    {"stove_right", box(0.95, 0.3, 1.2, 0.6)}};
  domain.region_predicates = {{"in_workspace", {"workspace"}},
                              {"in_storage", {"storage"}},
                              {"on_stove", {"stove_left", "stove_right"}}};
  const struct {
    const char* name;
    int obj_id;
    bool ingredient, container;
  } objects[] = {{"cracker_box", 2, false, false},    {"sugar_box", 3, false, false},
                 {"tomato_soup_can", 4, true, false}, {"mustard_bottle", 5, false, false},
                 {"potted_meat_can", 9, true, false}, {"bowl", 13, false, true}};
  for (const auto& o : objects) {
    ObjectModel model;
    model.name = o.name;
    model.obj_id = o.obj_id;
    model.ingredient = o.ingredient;
    model.container = o.container;
    model.mesh = MakeKitchenObjectMesh(o.name);
    model.symmetries = KitchenObjectSymmetries(o.name);
    char file[64];
    std::snprintf(file, sizeof file, "models/obj_%06d.ply", o.obj_id);
    model.mesh_file = file;
    model.size = model.mesh.Bounds().sizes();
    for (const auto& a : model.mesh.vertices)
      for (const auto& b : model.mesh.vertices) model.diameter = std::max(model.diameter, (a - b).norm());
    domain.objects.push_back(std::move(model));
  }
  domain.cook_seconds = 2.0;
  return domain;
}

CameraFrame KitchenCamera(int width, int height) {
  CameraFrame camera;
  const double focal = 600.0 * width / 640.0;
  camera.K << focal, 0.0, width / 2.0, 0.0, focal, height / 2.0, 0.0, 0.0, 1.0;
  // Above and behind the demonstrator's side of the table, looking at its middle.
  const Eigen::Vector3d p_WC(0.6, -0.8, 1.1);
  const Eigen::Vector3d target(0.6, 0.45, 0.0);
  const Eigen::Vector3d forward = (target - p_WC).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = right;
  R_WC.col(1) = down;
  R_WC.col(2) = forward;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = R_WC;
  X_WC.translation() = p_WC;
  camera.X_CW = X_WC.inverse();
  return camera;
}

KitchenDemo DemonstrateKitchenDemo(const Domain& domain, int demo_number, int demos_per_task, uint64_t seed) {
  const KitchenTask& task = KitchenTaskOfDemo(demo_number, demos_per_task);
  const int task_index = (demo_number - 1) / demos_per_task;
  const int index_in_task = (demo_number - 1) % demos_per_task;
  // Each task sees both stoves: the pairs of demos of one layout kind are
  // mirrored opposite ways, the side of the first drawn per task.
  const bool first_mirrored = (SplitMix64(seed ^ SplitMix64(1000 + task_index)) & 1) != 0;
  const bool mirrored = first_mirrored != ((index_in_task / 2) % 2 == 1);
  std::mt19937_64 rng(SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(demo_number))));
  for (int attempt = 0; attempt < 500; ++attempt) {
    try {
      KitchenDemonstrator demonstrator(domain, task, index_in_task, mirrored, rng);
      KitchenDemo demo;
      demo.X_WO = demonstrator.Demonstrate();
      char id[16];
      std::snprintf(id, sizeof id, "%06d", demo_number);
      demo.info.id = id;
      demo.info.task = task.Name();
      demo.info.fps = kFps;
      demo.info.num_frames = static_cast<int>(demo.X_WO.size());
      demo.info.goal = task.Goal();
      demo.info.has_goal = true;
      demo.info.blocking_object = task.blocker;
      return demo;
    } catch (const Rejected&) {
    } catch (const std::runtime_error&) {  // no path for some motion: lay the table out again
    }
  }
  throw std::logic_error("DemonstrateKitchenDemo: no valid layout for demo " + std::to_string(demo_number) +
                         " (" + task.Name() + ")");
}

}  // namespace motive
