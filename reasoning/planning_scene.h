// The geometry of one planning query (planning.h), apart from OMPL: the
// scene (collision models of the moved object and the obstacles, the goal
// tests, all with footprints as a broad phase) and the search space of the
// moved object's origin. Internal to PlanOptimalPath: namespace
// motive::planning.
#pragma once

#include "reasoning/collision.h"
#include "reasoning/geometry_types.h"
#include "reasoning/planning.h"
#include "reasoning/polygon2.h"
#include "reasoning/types.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

namespace ompl::base {
class State;
}  // namespace ompl::base

namespace motive::planning {

namespace ob = ompl::base;

/// Infinity (costs, distances).
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The prepared geometry of one query: collision models of the moved object
/// and the obstacles, the goal, and the tests every OMPL callback uses.
class Scene {
 public:
  Scene(const PlanningQuery& query, const PlannerOptions& options, const std::vector<bool>& ignored);

  Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p_WO) const;

  /// Whether the moved object at `p` collides with an obstacle. `full`
  /// includes containment (for the one-off start test).
  bool Collides(const Eigen::Vector3d& p, bool full = false) const;

  void ExemptStartWithin(double radius) { start_exemption_radius_ = radius; }

  bool Exempt(const Eigen::Vector3d& p) const {
    return start_exemption_radius_ > 0.0 && (p - start_).norm() <= start_exemption_radius_;
  }

  bool Valid(const Eigen::Vector3d& p) const { return Exempt(p) || !Collides(p); }

  /// Whether the straight motion a→b is collision-free (a assumed valid).
  /// Per obstacle, only the part of the motion whose footprint overlaps the
  /// obstacle's is checked, at the collision resolution.
  bool MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  bool Satisfies(const Eigen::Vector3d& p) const;

  /// A distance-like measure of how far `p` is from the goal: 0 inside it.
  double GoalDistance(const Eigen::Vector3d& p) const { return Satisfies(p) ? 0.0 : OutsideGoalDistance(p); }

  /// GoalDistance(p) for a `p` known not to satisfy the goal (Satisfies(p) false).
  double OutsideGoalDistance(const Eigen::Vector3d& p) const;

  std::vector<Polygon2> ObstacleNearPositions() const;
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
  /// Footprints are a conservative broad phase: where the object's footprint
  /// does not overlap an obstacle's (or a hull's), the solids cannot either,
  /// and FCL is asked only about the rest. The slack keeps rounding on the
  /// side of asking FCL.
  static constexpr double kFootprintSlack = 1e-7;

  struct Obstacle {
    std::shared_ptr<const MeshCollisionModel> model;
    Eigen::Isometry3d X_WB;
    Eigen::AlignedBox3d bounds;
    planar::PreparedConvex near_positions;  ///< origin x-y where the footprints overlap (C-obstacle)
  };

  bool CollidesWith(const Obstacle& obstacle, const Eigen::Vector3d& p, bool full) const;

  const PlanningQuery& query_;
  std::shared_ptr<const MeshCollisionModel> moved_;  ///< models from SharedMeshModel, SharedConvexModel
  Eigen::Matrix3d R_WO_;
  Eigen::Vector3d start_;
  Eigen::Vector3d moved_box_min_;  ///< of the moved object's world box, relative to its origin
  Eigen::Vector3d moved_box_max_;
  double resolution_;
  double start_exemption_radius_ = 0.0;
  std::vector<Obstacle> obstacles_;
  std::vector<std::shared_ptr<const ConvexCollisionModel>> hulls_;
  std::vector<Polygon2> hull_near_positions_;
  std::vector<planar::PreparedConvex> hull_near_prepared_;  ///< the same, for the tests
};

/// The search space of positions of the object's origin.
struct Space {
  int dimension = 2;
  Eigen::Vector3d low;
  Eigen::Vector3d high;
  double start_z = 0.0;

  Eigen::Vector3d ToPosition(const ob::State* state) const;
  void FromPosition(const Eigen::Vector3d& p, ob::State* state) const;
  bool Contains(const Eigen::Vector3d& p) const;
  /// How far the ray from `from` (inside) along `direction` stays in the space.
  double ExitDistance(const Eigen::Vector3d& from, const Eigen::Vector3d& direction) const;
  double Distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return dimension == 3 ? (a - b).norm() : (a - b).head<2>().norm();
  }
};

/// The length of `path` in `space` (x-y only in 2-D).
double PathLength(const Space& space, const std::vector<Eigen::Vector3d>& path);

}  // namespace motive::planning
