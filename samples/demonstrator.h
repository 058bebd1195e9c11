// A model of a person moving objects on a table, for the generated
// demonstrations: carried objects are lifted, moved along smooth paths that
// go around the other objects, with a minimum-jerk speed profile, and set
// down; an ingredient is poured by tilting it over a container. Everything is
// plain geometry on footprints (x-y convex polygons) and heights; randomness
// comes only from the caller's generator.
#pragma once

#include "reasoning/types.h"

#include <random>
#include <vector>

namespace motive {

/// The convex x-y outline of `mesh` placed at `X_WO` (projection of its vertices).
Polygon2 FootprintOf(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO);

/// Whether two convex polygons are at least `margin` apart along some
/// separating axis (a conservative distance test: true means they are at
/// least `margin` apart; a negative margin tolerates that much overlap).
bool ConvexPolygonsClear(const Polygon2& a, const Polygon2& b, double margin);

/// Something on the table the carried object must not touch: its outline
/// and the height of its top above the table.
struct TableObstacle {
  Polygon2 footprint;
  double height = 0.0;
};

/// The pose of a resting object: upright at (x, y) on the table, turned by `yaw`.
Eigen::Isometry3d RestingPose(double x, double y, double yaw);

/// The progress of a minimum-jerk movement at normalised time tau in [0, 1]
/// (Flash & Hogan: 10τ³ − 15τ⁴ + 6τ⁵).
double MinimumJerkProgress(double tau);

/// Shortest x-y path of an object from `start` to `goal` that keeps each of
/// `moving_outlines` (the object's outline at the origin, one per yaw it may
/// have) `clearance` away from every obstacle outline: the straight line when
/// it is free, else the shortest path over a visibility graph of the inflated
/// obstacles. Throws std::runtime_error when there is none.
std::vector<Eigen::Vector2d> PlanPlanarPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                            const std::vector<Polygon2>& moving_outlines,
                                            const std::vector<Polygon2>& obstacles, double clearance,
                                            const Eigen::Vector2d& bounds_min,
                                            const Eigen::Vector2d& bounds_max);

/// How one person moves: a base duration plus length over speed for each
/// movement, and the amplitude of the small sway of a carried object.
struct MotionStyle {
  double speed = 0.3;          ///< m/s, mean speed along the path
  double base_seconds = 0.5;   ///< added to every movement (reaching, grasping)
  double sway_radians = 0.03;  ///< peak tilt of a carried object mid-way
  double fps = 30.0;
};

/// Carries the object from `X_WO_start` to `X_WO_end`: up to `transit_height`
/// (its origin's height while moving, at least either end's), along the
/// planar path around `obstacles`, down onto the end pose. Returns one pose
/// per frame after the start; the last is exactly `X_WO_end`.
std::vector<Eigen::Isometry3d> CarryMotion(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO_start,
                                           const Eigen::Isometry3d& X_WO_end, double transit_height,
                                           const std::vector<TableObstacle>& obstacles, double clearance,
                                           const Eigen::Vector2d& bounds_min, const Eigen::Vector2d& bounds_max,
                                           const MotionStyle& style, std::mt19937_64& rng);

/// Pours from the held object at `X_WO_held` (upright, above the container):
/// tilts it by `tilt_radians` about its centre towards `direction` (x-y),
/// holds it there with a small sway for `hold_seconds`, and turns it back
/// upright. One pose per frame; the last is exactly `X_WO_held`.
std::vector<Eigen::Isometry3d> PourMotion(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO_held,
                                          const Eigen::Vector2d& direction, double tilt_radians,
                                          double tilt_seconds, double hold_seconds, double fps);

}  // namespace motive
