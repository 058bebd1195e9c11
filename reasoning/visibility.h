// Exact shortest paths for planar translation among convex obstacles: the
// reference that RRT*'s estimates of C*(x→g) (paper Eq. 2) are measured
// against. Configuration-space obstacles are the other objects' footprints
// grown by the moved object's footprint (Minkowski sums, orientation held);
// the shortest path runs through a visibility graph of their vertices and
// ends at the nearest visible point of the goal region.
//
// What is exact and what is a model: given the planar scene (convex
// C-obstacles, bounds, goal polygons), the length is exact up to rounding.
// The scene models 3-D objects by the prisms over their footprints: exact
// for upright boxes and cylinders (prisms) resting on the table, an
// approximation for other shapes (a bowl's footprint is its rim) and for
// concave footprints (taken by their convex hulls). kClearOfHulls likewise
// takes each hull by the prism over its footprint, exact when hull or object
// is a prism spanning the other's height.
#pragma once

#include "reasoning/planning.h"
#include "reasoning/polygon2.h"

#include <vector>

namespace motive {

/// A planar translation problem for the moved object's origin.
struct PlanarScene {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d bounds_min = Eigen::Vector2d::Zero();  ///< the origin stays in this rectangle
  Eigen::Vector2d bounds_max = Eigen::Vector2d::Zero();
  std::vector<Polygon2> obstacles;  ///< convex, counter-clockwise; interiors forbidden, boundaries free
  GoalRegion::Kind goal_kind = GoalRegion::Kind::kInsidePolygons;
  /// kInsidePolygons: the goal is the union of these simple polygons (closed).
  /// kClearOfHulls: convex polygons; the goal is outside all their interiors.
  std::vector<Polygon2> goal_polygons;
};

struct ExactPlanarPath {
  bool reachable = false;
  double length = std::numeric_limits<double>::infinity();  ///< metres; 0 when the start is in the goal
  std::vector<Eigen::Vector2d> path;  ///< start first, ends in the goal; empty when unreachable
};

/// The planar scene of a query under the prism model: C-obstacles
/// footprint(obstacle) ⊕ −footprint(moved), and for kClearOfHulls forbidden
/// polygons footprint(hull) ⊕ −footprint(moved), footprints taken at the
/// start orientation relative to the object's origin.
PlanarScene PlanarSceneOf(const PlanningQuery& query);

/// The tests the exact planner makes of a planar scene, with its geometric
/// slack (1e-9 m): `p` within the bounds; outside the interior of every
/// C-obstacle; in the goal region; the segment a→b clear of the interior of
/// every C-obstacle (grazing a vertex or running along an edge is clear).
bool PlanarInBounds(const PlanarScene& scene, const Eigen::Vector2d& p);
bool PlanarFree(const PlanarScene& scene, const Eigen::Vector2d& p);
bool PlanarInGoal(const PlanarScene& scene, const Eigen::Vector2d& p);
bool PlanarVisible(const PlanarScene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// The scene's C-obstacles prepared for many tests, and PlanarFree and
/// PlanarVisible against them: the same answers, faster
/// (planar::PreparedConvex).
std::vector<planar::PreparedConvex> PreparedObstacles(const PlanarScene& scene);
bool PlanarFree(const std::vector<planar::PreparedConvex>& obstacles, const Eigen::Vector2d& p);
bool PlanarVisible(const std::vector<planar::PreparedConvex>& obstacles, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b);

/// The exact shortest path from the scene's start to its goal region.
ExactPlanarPath ExactShortestPath(const PlanarScene& scene);

/// ExactShortestPath(PlanarSceneOf(query)).
ExactPlanarPath ExactShortestPath(const PlanningQuery& query);

}  // namespace motive
