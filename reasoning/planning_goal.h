// The goal region's geometry for one planning query (planning.h): its
// outline, proposals and hints for goal samples, and the refinement that
// moves a solution's end to the nearest reachable goal point. Internal to
// PlanOptimalPath: namespace motive::planning.
#pragma once

#include "reasoning/planning_scene.h"
#include "reasoning/types.h"

#include <cmath>
#include <random>
#include <vector>

namespace motive::planning {

/// The edges of the goal's outline: the goal polygons for kInsidePolygons;
/// for kClearOfHulls the outlines of where the footprints overlap a hull's
/// (outside them the object is certainly clear). `inward` points into the
/// goal side.
struct OutlineEdge {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  Eigen::Vector2d into_goal;
};

/// The goal's outline edges (see OutlineEdge).
std::vector<OutlineEdge> GoalOutline(const Scene& scene);

/// How far boundary goal samples are pushed into the goal: enough to be
/// robustly inside, far too little to change a path's length measurably.
inline constexpr double kBoundaryPush = 1e-6;

/// Appends where the outline edge crosses the bounds rectangle, moved inside
/// the bounds by kBoundaryPush.
void AppendBoundsCrossings(const Space& space, const OutlineEdge& edge, std::vector<Eigen::Vector2d>* points);

/// Proposes goal positions: half on the goal's outline (where optimal paths
/// end), half over its area (kInsidePolygons) or over the table and near the
/// hulls (kClearOfHulls).
class GoalProposer {
 public:
  GoalProposer(const Scene& scene, const Space& space);

  bool empty() const { return boxes_.empty(); }

  /// A candidate position (not yet checked against the goal or obstacles).
  Eigen::Vector3d Propose(std::mt19937_64& generator) const;

  /// Valid goal positions where shortest paths often end, under the
  /// footprint model: the outline's vertices, the start's projections on its
  /// edges, and where its edges cross the obstacles' footprint outlines.
  std::vector<Eigen::Vector3d> Hints() const;

  /// A valid goal position by rejection sampling, if one is found in `attempts`.
  bool Sample(std::mt19937_64& generator, int attempts, Eigen::Vector3d* found) const;

 private:
  const Scene& scene_;
  const Space& space_;
  std::vector<OutlineEdge> outline_;
  std::vector<double> edge_lengths_;
  std::vector<Eigen::AlignedBox2d> boxes_;
  std::vector<double> weights_;
};

/// Moves a solution's end to the nearest goal point reachable in a straight
/// line from the vertex before it. RRT* ends a path at whichever goal state
/// its tree reached, usually well inside the region; the optimum ends on the
/// region's boundary.
class GoalEndRefiner {
 public:
  GoalEndRefiner(const Scene& scene, const Space& space);

  void Refine(std::vector<Eigen::Vector3d>& path) const;

 private:
  /// The nearest goal point closer than `limit` that a straight motion from
  /// `from` reaches: exact candidates on the region's boundary, then a ray
  /// search (with golden-section refinement of the best ray's azimuth).
  bool NearestReachableGoal(const Eigen::Vector3d& from, double limit, Eigen::Vector3d* end,
                            double* distance) const;

  Eigen::Vector3d Direction(double azimuth, double elevation) const {
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
  }

  /// The first goal point along the ray within `max_length` (and the search
  /// space), to within a micrometre: march, then bisect the first crossing.
  bool FirstGoalOnRay(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double max_length,
                      double* along) const;

  const Scene& scene_;
  const Space& space_;
  double coarse_step_;
  int bisections_;
  int azimuths_;
  int pattern_iterations_;
  std::vector<OutlineEdge> outline_;
};

}  // namespace motive::planning
