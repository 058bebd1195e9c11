// Optimal-cost queries C*(x→g) for inverse planning (paper Eq. 2): the moved
// object's translation is planned with OMPL's RRT* to a goal *region*, with
// the other objects as obstacles. Read like OMPL: a query (what the problem
// is) handed to a planner with a stopping rule (who solves it), returning an
// outcome as data, a cost and a path.
//
// Inside (namespace motive::planning): planning_scene.h, the query's collision
// and goal tests and its search space; planning_goal.h, goal sampling and the
// refinement of a path's end; ompl_adapters.h, those as OMPL's checkers, goal
// and seeded planner. planning.cc builds and runs the query.
#pragma once

#include "reasoning/geometry_types.h"
#include "reasoning/types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

/// What it means to have reached g.
struct GoalRegion {
  enum class Kind {
    kInsidePolygons,  ///< task predicate R(X): footprint centre inside any polygon
    kClearOfHulls,    ///< motion predicate m_i: the object intersects none of the hulls
  };
  Kind kind = Kind::kInsidePolygons;
  std::vector<Polygon2> polygons;
  std::vector<ConvexHull3> hulls;
};

/// One query: move `moved` from its start pose to any pose satisfying
/// `goal`, its orientation held, avoiding `obstacles`.
struct PlanningQuery {
  int obj_id = 0;
  const TriangleMesh* moved_mesh = nullptr;  ///< not owned
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();
  std::vector<PlacedMesh> obstacles;
  Eigen::Vector2d bounds_min = Eigen::Vector2d::Zero();  ///< table, world x-y
  Eigen::Vector2d bounds_max = Eigen::Vector2d::Zero();
  GoalRegion goal;
  bool planar = true;          ///< plan x-y at the start height; else x-y-z
  double max_lift = 0.30;      ///< 3-D mode: highest z above the start, metres
};

/// Stopping rule and tuning. Deterministic: the same options (seed included)
/// and query give the same result, whatever other queries run before or
/// beside it (every random choice comes from generators seeded from `seed`).
struct PlannerOptions {
  int iterations = 1500;              ///< RRT* iterations (no time limits: they are not reproducible)
  double range = 0.0;                 ///< max extension, metres; 0 = OMPL default (a fifth of the space's extent)
  double goal_bias = 0.05;
  double collision_resolution = 0.005;///< motion validation step, metres
  bool simplify = true;               ///< shortcut the solution and move its end to the nearest goal point
  uint64_t seed = 1;                  ///< derive per query, e.g. QuerySeed()
  /// Objects resting against each other may touch or interpenetrate a little
  /// (tracking noise): a colliding start still counts as valid when a
  /// collision-free position lies within this distance, and positions that
  /// close to the start are then exempt from collision checks.
  double start_tolerance = 0.005;
};

/// How a query ended. "Exact" is OMPL's word for a path that ends in the goal
/// region; it says nothing about optimality (RRT* estimates C*).
enum class PlanStatus {
  kAlreadySatisfied,     ///< g holds at the start: cost 0
  kExactSolution,        ///< a path reached the goal region
  kApproximateSolution,  ///< goal not reached within the iterations: the path ends nearest the goal region
  kInvalidStart,         ///< the start collides beyond start_tolerance; cost and path are then
                         ///< planned without the obstacles it collides with (and reached the goal region)
  kNoSolution,           ///< no path at all (not even an approximate one)
  kInvalidGoal,          ///< the goal region is empty or cannot be sampled
};

/// What the status means, in words: "starts in the goal region", "reached
/// the goal region", "approximate: nearest the goal region, not in it",
/// "reached the goal region ignoring the obstacles its start collides with",
/// "no path found", "no free goal position found".
std::string ToString(PlanStatus status);

/// Whether the planner failed to answer the query: it stopped short of the
/// goal region (kApproximateSolution), found no path (kNoSolution) or no free
/// goal position to aim for (kInvalidGoal). The cost of such a result is an
/// estimate or infinite, not C*(x→g): a decision resting on it is not judged
/// (SegmentDecision::unreliable). kInvalidStart reached the goal region and
/// counts as answered.
bool PlanFailed(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoSolution;
  /// Path length, metres. For kApproximateSolution: the path's length plus
  /// the straight distance still missing to the goal (an estimate); infinity
  /// for kNoSolution and kInvalidGoal.
  double cost = std::numeric_limits<double>::infinity();
  Path3 path;  ///< world positions of the object's origin, start first
  bool solved() const {
    return status == PlanStatus::kAlreadySatisfied || status == PlanStatus::kExactSolution;
  }
};

/// Plans C*(start→goal) of paper Eq. 2 with OMPL's RRT* and the path-length
/// objective: translation only (orientation held), x-y at the start height
/// when `planar`, else x-y-z with z in [start z, start z + max_lift] (never
/// below the start, so never through the table). Bounds are the query's
/// table rectangle for the object's origin (grown to include the start);
/// objects may overhang. Obstacles are tested against the meshes' surfaces
/// with FCL (footprints first, as an exact conservative broad phase); motions
/// are checked every `collision_resolution`, so a path may cut an obstacle's
/// corner by a fraction of that (a few tenths of a millimetre typically).
/// Stops after `iterations` RRT* iterations, then (if `simplify`) shortcuts
/// the path (OMPL's PathSimplifier) and leaves it toward the goal from
/// whichever vertex gives the shortest total, ending at the nearest goal point
/// a straight motion reaches. RRT* may settle in a longer homotopy class
/// (around the other side of an obstacle) in a few percent of scenes; more
/// iterations make that rarer. Throws
/// std::invalid_argument for a malformed query (no mesh, empty bounds,
/// iterations < 1, max_lift <= 0 in 3-D). Silences OMPL's informational
/// log messages (they would go to stdout) for the whole process.
PlanResult PlanOptimalPath(const PlanningQuery& query, const PlannerOptions& options);

/// Whether the moved object at `X_WO` satisfies `goal` (the goal's
/// isSatisfied): kInsidePolygons: the origin's x-y lies inside (or on) any
/// polygon; kClearOfHulls: the object's solid overlaps none of the hulls.
bool GoalSatisfied(const PlanningQuery& query, const Eigen::Isometry3d& X_WO);

/// splitmix64's finalizer: a well-mixed 64-bit value from any 64-bit value
/// (the seeds of queries and of their random streams).
uint64_t SplitMix64(uint64_t x);

/// A seed for one query from the run's seed and the query's identity
/// (demo, segment, hypothesis, from start or end): stable across runs,
/// platforms and the order queries are made in (splitmix64 over FNV-1a).
uint64_t QuerySeed(uint64_t run_seed, std::string_view demo_id, int segment_index,
                   int hypothesis_index, bool from_end);

}  // namespace motive
