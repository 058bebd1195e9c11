#include "reasoning/planning.h"

#include "reasoning/collision.h"
#include "reasoning/hull.h"
#include "reasoning/polygon2.h"

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

namespace motive {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Independent streams of one query's seed: each random component (RRT*'s
// goal-bias coin, the uniform sampler, the goal sampler, the simplifier)
// gets its own, so none depends on how many numbers another consumed.
enum class Stream : uint64_t { kPlanner = 1, kStateSampler, kGoalSampler, kSimplifier, kGoalCheck };

uint64_t StreamSeed(uint64_t seed, Stream stream, uint64_t index = 0) {
  return SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(stream) * 0x100000001ULL + index));
}

// ompl::RNG keeps a 32-bit Mersenne Twister; its seed type is uint_fast32_t.
std::uint_fast32_t OmplSeed(uint64_t seed) {
  return static_cast<std::uint_fast32_t>(seed & 0xffffffffULL);
}

void SilenceOmplInformation() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, uint64_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(OmplSeed(seed));
  }
};

// RRT* and the simplifier keep their RNG as a protected member seeded from
// OMPL's process-wide seed generator; reseeding it here makes each query
// reproducible on its own.
class SeededRRTstar : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, uint64_t seed) : RRTstar(si) {
    rng_.setLocalSeed(OmplSeed(seed));
  }
};

class SeededPathSimplifier : public og::PathSimplifier {
 public:
  SeededPathSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                       const ob::OptimizationObjectivePtr& objective, uint64_t seed)
      : PathSimplifier(si, goal, objective) {
    rng_.setLocalSeed(OmplSeed(seed));
  }
};

// The prepared geometry of one query: collision models of the moved object
// and the obstacles, the goal, and the tests every OMPL callback uses.
class Scene {
 public:
  Scene(const PlanningQuery& query, const PlannerOptions& options, const std::vector<bool>& ignored)
      : query_(query),
        moved_(*query.moved_mesh),
        R_WO_(query.X_WO_start.linear()),
        start_(query.X_WO_start.translation()),
        resolution_(options.collision_resolution) {
    const Eigen::Isometry3d X_WO_at_origin = PoseAt(Eigen::Vector3d::Zero());
    const Eigen::AlignedBox3d box = moved_.WorldBounds(X_WO_at_origin);
    moved_box_min_ = box.min();
    moved_box_max_ = box.max();
    const Polygon2 reflected_footprint = planar::Negated(FootprintOfMesh(*query.moved_mesh, X_WO_at_origin));
    for (size_t i = 0; i < query.obstacles.size(); ++i) {
      const PlacedMesh& placed = query.obstacles[i];
      if (ignored[i] || placed.mesh->empty()) continue;
      Obstacle obstacle{MeshCollisionModel(*placed.mesh), placed.X_WO, {}, {}};
      obstacle.bounds = obstacle.model.WorldBounds(placed.X_WO);
      obstacle.near_positions =
          planar::MinkowskiSum(FootprintOfMesh(*placed.mesh, placed.X_WO), reflected_footprint);
      obstacles_.push_back(std::move(obstacle));
    }
    if (query.goal.kind == GoalRegion::Kind::kClearOfHulls) {
      for (const ConvexHull3& hull : query.goal.hulls) {
        if (hull.empty()) continue;
        hulls_.emplace_back(hull);
        hull_near_positions_.push_back(planar::MinkowskiSum(FootprintOfHull(hull), reflected_footprint));
      }
    }
  }

  Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p_WO) const {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = R_WO_;
    X_WO.translation() = p_WO;
    return X_WO;
  }

  /// Whether the moved object at `p` collides with an obstacle. `full`
  /// includes containment (for the one-off start test).
  bool Collides(const Eigen::Vector3d& p, bool full = false) const {
    for (const Obstacle& obstacle : obstacles_) {
      if (CollidesWith(obstacle, p, full)) return true;
    }
    return false;
  }

  void ExemptStartWithin(double radius) { start_exemption_radius_ = radius; }

  bool Exempt(const Eigen::Vector3d& p) const {
    return start_exemption_radius_ > 0.0 && (p - start_).norm() <= start_exemption_radius_;
  }

  bool Valid(const Eigen::Vector3d& p) const { return Exempt(p) || !Collides(p); }

  /// Whether the straight motion a→b is collision-free (a assumed valid).
  /// Per obstacle, only the part of the motion whose footprint overlaps the
  /// obstacle's is checked, at the collision resolution.
  bool MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const double length = (b - a).norm();
    for (const Obstacle& obstacle : obstacles_) {
      if (std::min(a.z(), b.z()) + moved_box_min_.z() > obstacle.bounds.max().z() ||
          std::max(a.z(), b.z()) + moved_box_max_.z() < obstacle.bounds.min().z()) {
        continue;  // the motion stays wholly above or below the obstacle
      }
      double t_low = 0.0;
      double t_high = 0.0;
      if (!planar::ClipSegmentToConvex(a.head<2>(), b.head<2>(), obstacle.near_positions, -kFootprintSlack,
                                       &t_low, &t_high)) {
        continue;
      }
      if (t_high >= 1.0 && !Exempt(b) && CollidesWith(obstacle, b, false)) return false;  // fails fastest
      // The chord's ends lie on the footprint outline, where solids at most
      // touch: test the middles of resolution-sized pieces of it.
      const int pieces = std::max(1, static_cast<int>(std::ceil((t_high - t_low) * length / resolution_)));
      for (int i = 0; i < pieces; ++i) {
        const Eigen::Vector3d p = a + (b - a) * (t_low + (t_high - t_low) * (i + 0.5) / pieces);
        if (!Exempt(p) && CollidesWith(obstacle, p, false)) return false;
      }
    }
    return true;
  }

  bool Satisfies(const Eigen::Vector3d& p) const {
    if (query_.goal.kind == GoalRegion::Kind::kInsidePolygons) {
      const Eigen::Vector2d xy = p.head<2>();
      for (const Polygon2& polygon : query_.goal.polygons) {
        if (planar::Contains(polygon, xy)) return true;
      }
      return false;
    }
    const Eigen::Isometry3d X_WO = PoseAt(p);
    for (size_t i = 0; i < hulls_.size(); ++i) {
      if (!planar::ConvexContainsStrictly(hull_near_positions_[i], p.head<2>(), -kFootprintSlack)) continue;
      if (hulls_[i].Intersects(moved_, X_WO)) return false;
    }
    return true;
  }

  /// A distance-like measure of how far `p` is from the goal: 0 inside it.
  double GoalDistance(const Eigen::Vector3d& p) const {
    if (Satisfies(p)) return 0.0;
    if (query_.goal.kind == GoalRegion::Kind::kInsidePolygons) {
      double distance = kInfinity;
      for (const Polygon2& polygon : query_.goal.polygons) {
        distance = std::min(distance, planar::DistanceToBoundary(polygon, p.head<2>()));
      }
      return distance;
    }
    // Inside some hull: how deep the origin lies in the deepest hull it
    // overlaps, plus a millimetre so that the value stays positive.
    double depth = 0.0;
    const Eigen::Isometry3d X_WO = PoseAt(p);
    for (const ConvexCollisionModel& hull : hulls_) {
      if (!hull.Intersects(moved_, X_WO)) continue;
      double exit = kInfinity;
      const ConvexHull3& h = hull.hull();
      for (const auto& t : h.triangles) {
        const Eigen::Vector3d& a = h.vertices[t[0]];
        Eigen::Vector3d normal = (h.vertices[t[1]] - a).cross(h.vertices[t[2]] - a);
        if (normal.norm() <= 0.0) continue;
        normal.normalize();
        exit = std::min(exit, std::max(0.0, normal.dot(a - p)));
      }
      if (std::isfinite(exit)) depth = std::max(depth, exit);
    }
    return depth + 1e-3;
  }

  std::vector<Polygon2> ObstacleNearPositions() const {
    std::vector<Polygon2> polygons;
    for (const Obstacle& obstacle : obstacles_) polygons.push_back(obstacle.near_positions);
    return polygons;
  }
  /// Per hull: the origin x-y where the object's footprint overlaps the hull's.
  const std::vector<Polygon2>& HullNearPositions() const { return hull_near_positions_; }
  bool InsideHullGoal() const { return query_.goal.kind == GoalRegion::Kind::kClearOfHulls; }
  const PlanningQuery& query() const { return query_; }
  const Eigen::Vector3d& start() const { return start_; }
  double resolution() const { return resolution_; }
  /// How far the moved object's footprint reaches from its origin along x or y.
  double MovedReach() const {
    return std::max(moved_box_min_.head<2>().cwiseAbs().maxCoeff(), moved_box_max_.head<2>().cwiseAbs().maxCoeff());
  }

 private:
  // Footprints are a conservative broad phase: where the object's footprint
  // does not overlap an obstacle's (or a hull's), the solids cannot either,
  // and FCL is asked only about the rest. The slack keeps rounding on the
  // side of asking FCL.
  static constexpr double kFootprintSlack = 1e-7;

  struct Obstacle {
    MeshCollisionModel model;
    Eigen::Isometry3d X_WB;
    Eigen::AlignedBox3d bounds;
    Polygon2 near_positions;  ///< origin x-y where the footprints overlap (C-obstacle)
  };

  bool CollidesWith(const Obstacle& obstacle, const Eigen::Vector3d& p, bool full) const {
    if (p.z() + moved_box_min_.z() > obstacle.bounds.max().z() ||
        p.z() + moved_box_max_.z() < obstacle.bounds.min().z()) {
      return false;
    }
    if (!planar::ConvexContainsStrictly(obstacle.near_positions, p.head<2>(), -kFootprintSlack)) return false;
    const Eigen::Isometry3d X_WO = PoseAt(p);
    return full ? moved_.Intersects(X_WO, obstacle.model, obstacle.X_WB)
                : moved_.SurfacesIntersect(X_WO, obstacle.model, obstacle.X_WB);
  }

  const PlanningQuery& query_;
  MeshCollisionModel moved_;
  Eigen::Matrix3d R_WO_;
  Eigen::Vector3d start_;
  Eigen::Vector3d moved_box_min_;  ///< of the moved object's world box, relative to its origin
  Eigen::Vector3d moved_box_max_;
  double resolution_;
  double start_exemption_radius_ = 0.0;
  std::vector<Obstacle> obstacles_;
  std::vector<ConvexCollisionModel> hulls_;
  std::vector<Polygon2> hull_near_positions_;
};

// The search space of positions of the object's origin.
struct Space {
  int dimension = 2;
  Eigen::Vector3d low;
  Eigen::Vector3d high;
  double start_z = 0.0;

  Eigen::Vector3d ToPosition(const ob::State* state) const {
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return {values[0], values[1], dimension == 3 ? values[2] : start_z};
  }
  void FromPosition(const Eigen::Vector3d& p, ob::State* state) const {
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    values[0] = p.x();
    values[1] = p.y();
    if (dimension == 3) values[2] = p.z();
  }
  bool Contains(const Eigen::Vector3d& p) const {
    const double slack = 1e-12;
    for (int i = 0; i < dimension; ++i) {
      if (p[i] < low[i] - slack || p[i] > high[i] + slack) return false;
    }
    return true;
  }
  /// How far the ray from `from` (inside) along `direction` stays in the space.
  double ExitDistance(const Eigen::Vector3d& from, const Eigen::Vector3d& direction) const {
    double exit = kInfinity;
    for (int i = 0; i < dimension; ++i) {
      if (direction[i] > 0.0) exit = std::min(exit, (high[i] - from[i]) / direction[i]);
      if (direction[i] < 0.0) exit = std::min(exit, (low[i] - from[i]) / direction[i]);
    }
    return std::max(0.0, exit);
  }
  double Distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return dimension == 3 ? (a - b).norm() : (a - b).head<2>().norm();
  }
};

double PathLength(const Space& space, const std::vector<Eigen::Vector3d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += space.Distance(path[i - 1], path[i]);
  return length;
}

// The edges of the goal's outline: the goal polygons for kInsidePolygons;
// for kClearOfHulls the outlines of where the footprints overlap a hull's
// (outside them the object is certainly clear). `inward` points into the
// goal side.
struct OutlineEdge {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  Eigen::Vector2d into_goal;
};

std::vector<OutlineEdge> GoalOutline(const Scene& scene) {
  const bool hulls = scene.InsideHullGoal();
  const std::vector<Polygon2>& outlines = hulls ? scene.HullNearPositions() : scene.query().goal.polygons;
  std::vector<OutlineEdge> edges;
  for (const Polygon2& outline : outlines) {
    const double orientation = planar::SignedArea(outline) >= 0.0 ? 1.0 : -1.0;
    for (size_t k = 0; k < outline.size(); ++k) {
      const Eigen::Vector2d& a = outline[k];
      const Eigen::Vector2d& b = outline[(k + 1) % outline.size()];
      if ((b - a).norm() <= 0.0) continue;
      // The left normal points into a counter-clockwise polygon.
      const Eigen::Vector2d inside = orientation * Eigen::Vector2d(a.y() - b.y(), b.x() - a.x()).normalized();
      edges.push_back({a, b, hulls ? Eigen::Vector2d(-inside) : inside});
    }
  }
  return edges;
}

// How far boundary goal samples are pushed into the goal: enough to be
// robustly inside, far too little to change a path's length measurably.
constexpr double kBoundaryPush = 1e-6;

// Appends where the outline edge crosses the bounds rectangle, moved inside
// the bounds by kBoundaryPush.
void AppendBoundsCrossings(const Space& space, const OutlineEdge& edge, std::vector<Eigen::Vector2d>* points) {
  const Eigen::Vector2d low = space.low.head<2>();
  const Eigen::Vector2d high = space.high.head<2>();
  const Eigen::Vector2d corners[4] = {low, {high.x(), low.y()}, high, {low.x(), high.y()}};
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector2d at;
    if (planar::SegmentsIntersect(edge.a, edge.b, corners[k], corners[(k + 1) % 4], &at)) {
      points->push_back(at.cwiseMax(low + Eigen::Vector2d::Constant(kBoundaryPush))
                            .cwiseMin(high - Eigen::Vector2d::Constant(kBoundaryPush)));
    }
  }
}

// Proposes goal positions: half on the goal's outline (where optimal paths
// end), half over its area (kInsidePolygons) or over the table and near the
// hulls (kClearOfHulls).
class GoalProposer {
 public:
  GoalProposer(const Scene& scene, const Space& space)
      : scene_(scene), space_(space), outline_(GoalOutline(scene)) {
    const GoalRegion& goal = scene.query().goal;
    if (goal.kind == GoalRegion::Kind::kInsidePolygons) {
      for (const Polygon2& polygon : goal.polygons) {
        Eigen::AlignedBox2d box;
        for (const auto& v : polygon) box.extend(v);
        box = box.intersection(Eigen::AlignedBox2d(space.low.head<2>(), space.high.head<2>()));
        if (polygon.size() < 3 || box.isEmpty()) continue;
        boxes_.push_back(box);
        weights_.push_back(std::max(box.volume(), 1e-12));
      }
    } else {
      Eigen::AlignedBox2d near_hulls;
      for (const ConvexHull3& hull : goal.hulls) {
        for (const auto& v : hull.vertices) near_hulls.extend(Eigen::Vector2d(v.head<2>()));
      }
      const Eigen::AlignedBox2d table(space.low.head<2>(), space.high.head<2>());
      if (!near_hulls.isEmpty()) {
        const Eigen::Vector2d reach = Eigen::Vector2d::Constant(scene.MovedReach());
        near_hulls = Eigen::AlignedBox2d(near_hulls.min() - reach, near_hulls.max() + reach);
        near_hulls = near_hulls.intersection(table);
      }
      boxes_.push_back(table);
      weights_.push_back(1.0);
      if (!near_hulls.isEmpty()) {
        boxes_.push_back(near_hulls);
        weights_.push_back(1.0);
      }
    }
    for (const OutlineEdge& edge : outline_) edge_lengths_.push_back((edge.b - edge.a).norm());
  }

  bool empty() const { return boxes_.empty(); }

  /// A candidate position (not yet checked against the goal or obstacles).
  Eigen::Vector3d Propose(std::mt19937_64& generator) const {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Eigen::Vector3d p(0.0, 0.0, space_.start_z);
    if (!outline_.empty() && unit(generator) < 0.5) {
      std::discrete_distribution<size_t> which(edge_lengths_.begin(), edge_lengths_.end());
      const OutlineEdge& edge = outline_[which(generator)];
      p.head<2>() = edge.a + unit(generator) * (edge.b - edge.a) + kBoundaryPush * edge.into_goal;
    } else {
      std::discrete_distribution<size_t> which(weights_.begin(), weights_.end());
      const Eigen::AlignedBox2d& box = boxes_[which(generator)];
      p.head<2>() = Eigen::Vector2d(box.min().x() + unit(generator) * box.sizes().x(),
                                    box.min().y() + unit(generator) * box.sizes().y());
    }
    // In 3-D, half the samples rest at the start height, where the cheapest
    // goal positions usually are.
    if (space_.dimension == 3 && unit(generator) < 0.5) {
      p.z() = space_.low.z() + unit(generator) * (space_.high.z() - space_.low.z());
    }
    return p;
  }

  /// Valid goal positions where shortest paths often end, under the
  /// footprint model: the outline's vertices, the start's projections on its
  /// edges, and where its edges cross the obstacles' footprint outlines.
  std::vector<Eigen::Vector3d> Hints() const {
    std::vector<Eigen::Vector2d> points;
    const Eigen::Vector2d start = scene_.start().head<2>();
    const std::vector<Polygon2> obstacles = scene_.ObstacleNearPositions();
    for (const OutlineEdge& edge : outline_) {
      points.push_back(edge.a + kBoundaryPush * edge.into_goal);
      points.push_back(planar::ClosestPointOnSegment(edge.a, edge.b, start) + kBoundaryPush * edge.into_goal);
      std::vector<Eigen::Vector2d> crossings;
      AppendBoundsCrossings(space_, edge, &crossings);
      for (const auto& q : crossings) points.push_back(q + kBoundaryPush * edge.into_goal);
      for (const Polygon2& obstacle : obstacles) {
        for (size_t k = 0; k < obstacle.size(); ++k) {
          const Eigen::Vector2d& a = obstacle[k];
          const Eigen::Vector2d& b = obstacle[(k + 1) % obstacle.size()];
          Eigen::Vector2d at;
          if (!planar::SegmentsIntersect(edge.a, edge.b, a, b, &at)) continue;
          const Eigen::Vector2d away = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();  // out of a CCW polygon
          points.push_back(at + kBoundaryPush * (edge.into_goal + away));
        }
      }
    }
    std::vector<Eigen::Vector3d> hints;
    for (const auto& q : points) {
      const Eigen::Vector3d p(q.x(), q.y(), space_.start_z);
      if (space_.Contains(p) && scene_.Satisfies(p) && scene_.Valid(p)) hints.push_back(p);
    }
    return hints;
  }

  /// A valid goal position by rejection sampling, if one is found in `attempts`.
  bool Sample(std::mt19937_64& generator, int attempts, Eigen::Vector3d* found) const {
    if (empty()) return false;
    for (int i = 0; i < attempts; ++i) {
      const Eigen::Vector3d p = Propose(generator);
      if (space_.Contains(p) && scene_.Satisfies(p) && scene_.Valid(p)) {
        *found = p;
        return true;
      }
    }
    return false;
  }

 private:
  const Scene& scene_;
  const Space& space_;
  std::vector<OutlineEdge> outline_;
  std::vector<double> edge_lengths_;
  std::vector<Eigen::AlignedBox2d> boxes_;
  std::vector<double> weights_;
};

class RegionGoal : public ob::GoalSampleableRegion {
 public:
  RegionGoal(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space, uint64_t seed)
      : GoalSampleableRegion(si),
        scene_(scene),
        space_(space),
        proposer_(scene, space),
        hints_(proposer_.Hints()),
        generator_(seed) {
    setThreshold(0.0);
  }

  bool isSatisfied(const ob::State* state) const override {
    return scene_.Satisfies(space_.ToPosition(state));
  }
  bool isSatisfied(const ob::State* state, double* distance) const override {
    const Eigen::Vector3d p = space_.ToPosition(state);
    const bool satisfied = scene_.Satisfies(p);
    if (distance) *distance = satisfied ? 0.0 : scene_.GoalDistance(p);
    return satisfied;
  }
  double distanceGoal(const ob::State* state) const override {
    return scene_.GoalDistance(space_.ToPosition(state));
  }

  void sampleGoal(ob::State* state) const override {
    if (hints_used_ < hints_.size()) {
      space_.FromPosition(hints_[hints_used_++], state);
      return;
    }
    Eigen::Vector3d p;
    // When rejection fails, the last proposal is still a fine state to
    // extend toward: RRT* checks it like any other sample.
    if (!proposer_.Sample(generator_, kAttempts, &p)) p = proposer_.Propose(generator_);
    space_.FromPosition(p, state);
  }

  // RRT* draws goal samples only until this many goal states are in its tree;
  // a small bound keeps the tree from filling with goal states (and
  // InformedRRT*/BIT*, which would try to draw them all, from hanging).
  unsigned int maxSampleCount() const override {
    return proposer_.empty() ? 0u : static_cast<unsigned int>(64 + hints_.size());
  }

 private:
  static constexpr int kAttempts = 200;
  const Scene& scene_;
  const Space& space_;
  GoalProposer proposer_;
  std::vector<Eigen::Vector3d> hints_;
  mutable size_t hints_used_ = 0;
  mutable std::mt19937_64 generator_;
};

class SceneValidityChecker : public ob::StateValidityChecker {
 public:
  SceneValidityChecker(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space)
      : StateValidityChecker(si), scene_(scene), space_(space) {}
  bool isValid(const ob::State* state) const override {
    const Eigen::Vector3d p = space_.ToPosition(state);
    return space_.Contains(p) && scene_.Valid(p);
  }

 private:
  const Scene& scene_;
  const Space& space_;
};

class SceneMotionValidator : public ob::MotionValidator {
 public:
  SceneMotionValidator(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space)
      : MotionValidator(si), scene_(scene), space_(space) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Eigen::Vector3d b = space_.ToPosition(s2);
    const bool valid = space_.Contains(b) && scene_.MotionValid(space_.ToPosition(s1), b);
    valid ? ++valid_ : ++invalid_;
    return valid;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = space_.ToPosition(s1);
    const Eigen::Vector3d b = space_.ToPosition(s2);
    if (space_.Contains(b) && scene_.MotionValid(a, b)) {
      ++valid_;
      return true;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / scene_.resolution())));
    double last_valid_fraction = 0.0;
    for (int i = 1; i <= steps; ++i) {
      const double fraction = static_cast<double>(i) / steps;
      if (!scene_.Valid(a + (b - a) * fraction)) break;
      last_valid_fraction = fraction;
    }
    if (last_valid.first) space_.FromPosition(a + (b - a) * last_valid_fraction, last_valid.first);
    last_valid.second = last_valid_fraction;
    ++invalid_;
    return false;
  }

 private:
  const Scene& scene_;
  const Space& space_;
};

// Moves a solution's end to the nearest goal point reachable in a straight
// line from the vertex before it. RRT* ends a path at whichever goal state
// its tree reached, usually well inside the region; the optimum ends on the
// region's boundary.
class GoalEndRefiner {
 public:
  GoalEndRefiner(const Scene& scene, const Space& space)
      : scene_(scene), space_(space), outline_(GoalOutline(scene)) {
    // Goal tests against hulls cost a collision query each: march coarser.
    coarse_step_ = scene.InsideHullGoal() ? 0.01 : 0.0025;
    bisections_ = scene.InsideHullGoal() ? 16 : 24;
    azimuths_ = scene.InsideHullGoal() ? 16 : 48;
    pattern_iterations_ = scene.InsideHullGoal() ? 16 : 32;
  }

  void Refine(std::vector<Eigen::Vector3d>& path) const {
    for (size_t i = 1; i < path.size(); ++i) {  // the path ends where it first meets the goal
      if (scene_.Satisfies(path[i])) {
        path.resize(i + 1);
        break;
      }
    }
    if (path.size() < 2 || !scene_.Satisfies(path.back())) return;
    {  // the earliest goal point on the last segment itself
      const Eigen::Vector3d from = path[path.size() - 2];
      const Eigen::Vector3d to_end = path.back() - from;
      double along = 0.0;
      if (to_end.norm() > 0.0 && FirstGoalOnRay(from, to_end.normalized(), to_end.norm(), &along)) {
        path.back() = from + along * to_end.normalized();
      }
    }
    // Leave the path toward the goal from whichever vertex gives the
    // shortest total: a shortcut may reach a part of the region RRT* missed.
    std::vector<double> length_to(path.size(), 0.0);
    for (size_t i = 1; i < path.size(); ++i) length_to[i] = length_to[i - 1] + space_.Distance(path[i - 1], path[i]);
    double best_total = length_to.back();
    size_t best_vertex = path.size() - 2;
    Eigen::Vector3d best_end = path.back();
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const double limit = best_total - length_to[i];
      if (limit <= 0.0) break;
      Eigen::Vector3d end;
      double distance = 0.0;
      if (NearestReachableGoal(path[i], limit, &end, &distance) && length_to[i] + distance < best_total) {
        best_total = length_to[i] + distance;
        best_vertex = i;
        best_end = end;
      }
    }
    path.resize(best_vertex + 1);
    path.push_back(best_end);
  }

 private:
  // The nearest goal point closer than `limit` that a straight motion from
  // `from` reaches: exact candidates on the region's boundary, then a ray
  // search (with golden-section refinement of the best ray's azimuth).
  bool NearestReachableGoal(const Eigen::Vector3d& from, double limit, Eigen::Vector3d* end,
                            double* distance) const {
    double best = limit;
    bool found = false;
    const auto try_point = [&](const Eigen::Vector3d& target) {
      const double d = space_.Distance(from, target);
      if (d < best && space_.Contains(target) && scene_.Satisfies(target) && scene_.MotionValid(from, target)) {
        best = d;
        *end = target;
        found = true;
      }
    };
    const auto try_direction = [&](const Eigen::Vector3d& direction) {
      double along = 0.0;
      if (!FirstGoalOnRay(from, direction, best, &along)) return kInfinity;
      const Eigen::Vector3d target = from + along * direction;
      if (!scene_.MotionValid(from, target)) return kInfinity;
      if (along < best) {
        best = along;
        *end = target;
        found = true;
      }
      return along;
    };
    // Boundary candidates: per outline edge the nearest point, the vertices
    // and where the edge leaves the bounds.
    for (const OutlineEdge& edge : outline_) {
      std::vector<Eigen::Vector2d> points = {planar::ClosestPointOnSegment(edge.a, edge.b, from.head<2>()), edge.a};
      AppendBoundsCrossings(space_, edge, &points);
      for (const Eigen::Vector2d& q : points) {
        const Eigen::Vector2d pushed = q + kBoundaryPush * edge.into_goal;
        try_point(Eigen::Vector3d(pushed.x(), pushed.y(), from.z()));
      }
    }
    std::vector<double> elevations = {0.0};
    if (space_.dimension == 3) elevations = {-M_PI / 3, -M_PI / 6, 0.0, M_PI / 6, M_PI / 3};
    double best_azimuth = 0.0;
    double best_elevation = 0.0;
    double best_along = kInfinity;
    for (double elevation : elevations) {
      for (int k = 0; k < azimuths_; ++k) {
        const double azimuth = 2.0 * M_PI * k / azimuths_;
        const double along = try_direction(Direction(azimuth, elevation));
        if (along < best_along) {
          best_along = along;
          best_azimuth = azimuth;
          best_elevation = elevation;
        }
      }
    }
    if (std::isfinite(best_along)) {
      // Pattern search of the azimuth: converges both to an unconstrained
      // minimum and to the edge of the reachable directions (a ray grazing
      // an obstacle), where the optimum often is.
      double step = M_PI / azimuths_;
      for (int iteration = 0; iteration < pattern_iterations_; ++iteration) {
        const double left = try_direction(Direction(best_azimuth - step, best_elevation));
        const double right = try_direction(Direction(best_azimuth + step, best_elevation));
        if (left < best_along && left <= right) {
          best_along = left;
          best_azimuth -= step;
        } else if (right < best_along) {
          best_along = right;
          best_azimuth += step;
        } else {
          step *= 0.5;
        }
      }
    }
    *distance = best;
    return found;
  }

  Eigen::Vector3d Direction(double azimuth, double elevation) const {
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
  }

  // The first goal point along the ray within `max_length` (and the search
  // space), to within a micrometre: march, then bisect the first crossing.
  bool FirstGoalOnRay(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double max_length,
                      double* along) const {
    max_length = std::min(max_length, space_.ExitDistance(from, direction));  // goal points on the bounds count
    if (!(max_length > 0.0)) return false;
    const int steps = std::max(1, static_cast<int>(std::ceil(max_length / coarse_step_)));
    double outside = 0.0;
    for (int i = 1; i <= steps; ++i) {
      const double s = max_length * i / steps;
      const Eigen::Vector3d p = from + s * direction;
      if (!space_.Contains(p)) return false;
      if (scene_.Satisfies(p)) {
        double inside = s;
        for (int b = 0; b < bisections_; ++b) {
          const double middle = 0.5 * (outside + inside);
          (scene_.Satisfies(from + middle * direction) ? inside : outside) = middle;
        }
        *along = inside;
        return true;
      }
      outside = s;
    }
    return false;
  }

  const Scene& scene_;
  const Space& space_;
  double coarse_step_;
  int bisections_;
  int azimuths_;
  int pattern_iterations_;
  std::vector<OutlineEdge> outline_;
};

std::vector<Eigen::Vector3d> ToPositions(const Space& space, const og::PathGeometric& path) {
  std::vector<Eigen::Vector3d> positions;
  for (size_t i = 0; i < path.getStateCount(); ++i) positions.push_back(space.ToPosition(path.getState(i)));
  return positions;
}

og::PathGeometric FromPositions(const ob::SpaceInformationPtr& si, const Space& space,
                                const std::vector<Eigen::Vector3d>& positions) {
  og::PathGeometric path(si);
  ob::State* state = si->allocState();
  for (const auto& p : positions) {
    space.FromPosition(p, state);
    path.append(state);
  }
  si->freeState(state);
  return path;
}

void CheckQuery(const PlanningQuery& query, const PlannerOptions& options) {
  if (!query.moved_mesh || query.moved_mesh->empty()) {
    throw std::invalid_argument("PlanOptimalPath: the moved object (obj_id " + std::to_string(query.obj_id) +
                                ") has no mesh");
  }
  for (const PlacedMesh& obstacle : query.obstacles) {
    if (!obstacle.mesh) {
      throw std::invalid_argument("PlanOptimalPath: obstacle obj_id " + std::to_string(obstacle.obj_id) +
                                  " has no mesh");
    }
  }
  if (!(query.bounds_min.array() < query.bounds_max.array()).all()) {
    throw std::invalid_argument("PlanOptimalPath: the bounds are empty");
  }
  if (options.iterations < 1) throw std::invalid_argument("PlanOptimalPath: iterations must be >= 1");
  if (!(options.collision_resolution > 0.0)) {
    throw std::invalid_argument("PlanOptimalPath: collision_resolution must be > 0");
  }
  if (!query.planar && !(query.max_lift > 0.0)) {
    throw std::invalid_argument("PlanOptimalPath: 3-D planning needs max_lift > 0");
  }
  if (!query.X_WO_start.translation().allFinite()) {
    throw std::invalid_argument("PlanOptimalPath: the start pose is not finite");
  }
}

Path3 ToPath3(const std::vector<Eigen::Vector3d>& positions) { return Path3(positions.begin(), positions.end()); }

// Partial shortcuts tried per round: many cheap attempts pull the path
// taut around obstacle corners.
constexpr unsigned int kShortcutAttempts = 400;

// Plans with the obstacles not in `ignored`; `status_if_solved` replaces
// kExactSolution (to report kInvalidStart with a cost).
PlanResult Plan(const PlanningQuery& query, const PlannerOptions& options, const std::vector<bool>& ignored,
                bool exempt_start, PlanStatus status_if_solved) {
  Scene scene(query, options, ignored);
  if (exempt_start) scene.ExemptStartWithin(options.start_tolerance);

  Space space;
  space.dimension = query.planar ? 2 : 3;
  space.start_z = query.X_WO_start.translation().z();
  const Eigen::Vector3d start = query.X_WO_start.translation();
  space.low = Eigen::Vector3d(std::min(query.bounds_min.x(), start.x()),
                              std::min(query.bounds_min.y(), start.y()), space.start_z);
  space.high = Eigen::Vector3d(std::max(query.bounds_max.x(), start.x()),
                               std::max(query.bounds_max.y(), start.y()), space.start_z + query.max_lift);

  PlanResult result;
  {
    // Is there any valid goal position at all?
    GoalProposer proposer(scene, space);
    std::mt19937_64 generator(StreamSeed(options.seed, Stream::kGoalCheck));
    Eigen::Vector3d unused;
    if (!proposer.Sample(generator, 4000, &unused)) {
      result.status = PlanStatus::kInvalidGoal;
      result.path = {start};
      return result;
    }
  }

  auto state_space = std::make_shared<ob::RealVectorStateSpace>(space.dimension);
  ob::RealVectorBounds bounds(space.dimension);
  for (int i = 0; i < space.dimension; ++i) {
    bounds.setLow(i, space.low[i]);
    bounds.setHigh(i, space.high[i]);
  }
  state_space->setBounds(bounds);
  auto samplers_made = std::make_shared<uint64_t>(0);
  const uint64_t seed = options.seed;
  state_space->setStateSamplerAllocator([seed, samplers_made](const ob::StateSpace* s) {
    return std::make_shared<SeededRealVectorSampler>(s, StreamSeed(seed, Stream::kStateSampler, (*samplers_made)++));
  });

  auto si = std::make_shared<ob::SpaceInformation>(state_space);
  si->setStateValidityChecker(std::make_shared<SceneValidityChecker>(si, scene, space));
  si->setMotionValidator(std::make_shared<SceneMotionValidator>(si, scene, space));
  si->setup();

  auto goal = std::make_shared<RegionGoal>(si, scene, space, StreamSeed(options.seed, Stream::kGoalSampler));
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::State* start_state = si->allocState();
    space.FromPosition(start, start_state);
    problem->addStartState(start_state);
    si->freeState(start_state);
  }
  problem->setGoal(goal);
  problem->setOptimizationObjective(objective);

  auto planner = std::make_shared<SeededRRTstar>(si, StreamSeed(options.seed, Stream::kPlanner));
  planner->setGoalBias(options.goal_bias);
  if (options.range > 0.0) planner->setRange(options.range);
  planner->setProblemDefinition(problem);
  planner->setup();

  int iterations_left = options.iterations;
  const ob::PlannerTerminationCondition after_iterations([&iterations_left] { return iterations_left-- <= 0; });
  const ob::PlannerStatus status = planner->solve(after_iterations);

  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    result.status = PlanStatus::kNoSolution;
    result.path = {start};
    return result;
  }
  auto* solution = problem->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::Vector3d> positions = ToPositions(space, *solution);
  if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    result.status = PlanStatus::kApproximateSolution;
    result.cost = PathLength(space, positions) + scene.GoalDistance(positions.back());
    result.path = ToPath3(positions);
    return result;
  }

  if (options.simplify) {
    SeededPathSimplifier simplifier(si, goal, objective, StreamSeed(options.seed, Stream::kSimplifier));
    GoalEndRefiner refiner(scene, space);
    og::PathGeometric path = *solution;
    for (int round = 0; round < 2; ++round) {
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path, kShortcutAttempts, kShortcutAttempts / 4);
      positions = ToPositions(space, path);
      refiner.Refine(positions);
      path = FromPositions(si, space, positions);
    }
    simplifier.reduceVertices(path);
    positions = ToPositions(space, path);
    refiner.Refine(positions);
  }
  result.status = status_if_solved;
  result.cost = PathLength(space, positions);
  result.path = ToPath3(positions);
  return result;
}

}  // namespace

std::string ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kAlreadySatisfied: return "already satisfied";
    case PlanStatus::kExactSolution: return "exact solution";
    case PlanStatus::kApproximateSolution: return "approximate solution";
    case PlanStatus::kInvalidStart: return "invalid start";
    case PlanStatus::kNoSolution: return "no solution";
    case PlanStatus::kInvalidGoal: return "invalid goal";
  }
  return "unknown";
}

bool GoalSatisfied(const PlanningQuery& query, const Eigen::Isometry3d& X_WO) {
  if (query.goal.kind == GoalRegion::Kind::kInsidePolygons) {
    const Eigen::Vector2d xy = X_WO.translation().head<2>();
    for (const Polygon2& polygon : query.goal.polygons) {
      if (planar::Contains(polygon, xy)) return true;
    }
    return false;
  }
  bool has_hull = false;
  for (const ConvexHull3& hull : query.goal.hulls) has_hull = has_hull || !hull.empty();
  if (!has_hull) return true;
  if (!query.moved_mesh || query.moved_mesh->empty()) {
    throw std::invalid_argument("GoalSatisfied: the moved object has no mesh");
  }
  const MeshCollisionModel moved(*query.moved_mesh);
  for (const ConvexHull3& hull : query.goal.hulls) {
    if (!hull.empty() && ConvexCollisionModel(hull).Intersects(moved, X_WO)) return false;
  }
  return true;
}

PlanResult PlanOptimalPath(const PlanningQuery& query, const PlannerOptions& options) {
  CheckQuery(query, options);
  SilenceOmplInformation();
  const Eigen::Vector3d start = query.X_WO_start.translation();
  if (GoalSatisfied(query, query.X_WO_start)) {
    PlanResult result;
    result.status = PlanStatus::kAlreadySatisfied;
    result.cost = 0.0;
    result.path = {start};
    return result;
  }
  if (query.goal.kind == GoalRegion::Kind::kInsidePolygons && query.goal.polygons.empty()) {
    PlanResult result;
    result.status = PlanStatus::kInvalidGoal;
    result.path = {start};
    return result;
  }

  // Which obstacles does the start collide with, and can it get free within
  // the tolerance (objects resting against each other)?
  const std::vector<bool> none_ignored(query.obstacles.size(), false);
  std::vector<bool> colliding(query.obstacles.size(), false);
  bool start_collides = false;
  {
    const Scene scene(query, options, none_ignored);
    if (scene.Collides(start, /*full=*/true)) {
      start_collides = true;
      for (size_t i = 0; i < query.obstacles.size(); ++i) {
        std::vector<bool> only_this(query.obstacles.size(), true);
        only_this[i] = false;
        if (!query.obstacles[i].mesh->empty() && Scene(query, options, only_this).Collides(start, true)) {
          colliding[i] = true;
        }
      }
    }
    if (start_collides && options.start_tolerance > 0.0) {
      const int directions = 16;
      for (int k = 0; k < directions + 1 && start_collides; ++k) {
        const Eigen::Vector3d offset =
            k < directions ? Eigen::Vector3d(std::cos(2.0 * M_PI * k / directions),
                                             std::sin(2.0 * M_PI * k / directions), 0.0)
                           : Eigen::Vector3d::UnitZ();
        if (k == directions && query.planar) break;
        if (!scene.Collides(start + options.start_tolerance * offset)) {
          return Plan(query, options, none_ignored, /*exempt_start=*/true, PlanStatus::kExactSolution);
        }
      }
    }
  }
  if (start_collides) {
    return Plan(query, options, colliding, /*exempt_start=*/false, PlanStatus::kInvalidStart);
  }
  return Plan(query, options, none_ignored, /*exempt_start=*/false, PlanStatus::kExactSolution);
}

uint64_t QuerySeed(uint64_t run_seed, std::string_view demo_id, int segment_index, int hypothesis_index,
                   bool from_end) {
  uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a, 64 bit
  const auto mix_byte = [&hash](uint8_t byte) {
    hash ^= byte;
    hash *= 0x100000001b3ULL;
  };
  const auto mix_u64 = [&](uint64_t value) {
    for (int i = 0; i < 8; ++i) mix_byte(static_cast<uint8_t>(value >> (8 * i)));
  };
  mix_u64(run_seed);
  mix_u64(demo_id.size());
  for (char c : demo_id) mix_byte(static_cast<uint8_t>(c));
  mix_u64(static_cast<uint64_t>(static_cast<int64_t>(segment_index)));
  mix_u64(static_cast<uint64_t>(static_cast<int64_t>(hypothesis_index)));
  mix_byte(from_end ? 1 : 0);
  return SplitMix64(hash);
}

}  // namespace motive
