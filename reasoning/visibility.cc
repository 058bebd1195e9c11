#include "reasoning/visibility.h"

#include "reasoning/hull.h"
#include "reasoning/polygon2.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace motive {
namespace {

constexpr double kUnreachableCost = std::numeric_limits<double>::infinity();
// Geometric slack, metres: far below any feature of a table scene, far above
// rounding of coordinates of order one.
constexpr double kEpsilon = 1e-9;

struct Segment2 {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

std::vector<Segment2> EdgesOf(const Polygon2& polygon) {
  std::vector<Segment2> edges;
  for (size_t i = 0; i < polygon.size(); ++i) edges.push_back({polygon[i], polygon[(i + 1) % polygon.size()]});
  return edges;
}

// Whether the segment a→b passes through the open interior of the convex
// polygon (grazing a vertex or running along an edge does not count): clip
// it to the polygon shrunk by kEpsilon.
bool CrossesInterior(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2& convex) {
  double t_low = 0.0;
  double t_high = 0.0;
  return planar::ClipSegmentToConvex(a, b, convex, kEpsilon, &t_low, &t_high) && t_high - t_low > 1e-12;
}

bool CrossesInterior(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const planar::PreparedConvex& convex) {
  double t_low = 0.0;
  double t_high = 0.0;
  return convex.ClipSegment(a, b, kEpsilon, &t_low, &t_high) && t_high - t_low > 1e-12;
}

class Solver {
 public:
  explicit Solver(const PlanarScene& scene) : scene_(scene), obstacles_(PreparedObstacles(scene)) {}

  ExactPlanarPath Solve() {
    ExactPlanarPath result;
    if (InGoal(scene_.start) && Free(scene_.start)) {
      result.reachable = true;
      result.length = 0.0;
      result.path = {scene_.start};
      return result;
    }
    // Nodes: the start, then every C-obstacle vertex that lies in the
    // bounds and not inside another C-obstacle (only there can a shortest
    // path bend).
    std::vector<Eigen::Vector2d> nodes = {scene_.start};
    for (const Polygon2& obstacle : scene_.obstacles) {
      for (const auto& v : obstacle) {
        if (InBounds(v) && Free(v)) nodes.push_back(v);
      }
    }
    const std::vector<Eigen::Vector2d> fixed_candidates = FixedGoalCandidates();

    // Dijkstra over the visibility graph.
    std::vector<double> distance(nodes.size(), kUnreachableCost);
    std::vector<int> previous(nodes.size(), -1);
    std::vector<bool> done(nodes.size(), false);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier;
    distance[0] = 0.0;
    frontier.push({0.0, 0});
    while (!frontier.empty()) {
      const auto [d, u] = frontier.top();
      frontier.pop();
      if (done[u]) continue;
      done[u] = true;
      for (size_t v = 0; v < nodes.size(); ++v) {
        if (done[v]) continue;
        const double through_u = d + (nodes[v] - nodes[u]).norm();
        if (through_u < distance[v] && Visible(nodes[u], nodes[v])) {
          distance[v] = through_u;
          previous[v] = u;
          frontier.push({through_u, static_cast<int>(v)});
        }
      }
    }

    // The path ends at the nearest goal point visible from its last node.
    int best_node = -1;
    Eigen::Vector2d best_end = Eigen::Vector2d::Zero();
    for (size_t u = 0; u < nodes.size(); ++u) {
      if (!std::isfinite(distance[u])) continue;
      std::vector<Eigen::Vector2d> candidates = fixed_candidates;
      if (InGoal(nodes[u])) candidates.push_back(nodes[u]);
      for (const Segment2& edge : goal_edges_) {
        candidates.push_back(planar::ClosestPointOnSegment(edge.a, edge.b, nodes[u]));
      }
      for (const auto& c : candidates) {
        const double total = distance[u] + (c - nodes[u]).norm();
        if (total < result.length && InGoal(c) && InBounds(c) && Free(c) && Visible(nodes[u], c)) {
          result.length = total;
          best_node = static_cast<int>(u);
          best_end = c;
        }
      }
    }
    if (best_node < 0) return result;
    result.reachable = true;
    for (int u = best_node; u >= 0; u = previous[u]) result.path.push_back(nodes[u]);
    std::reverse(result.path.begin(), result.path.end());
    if ((result.path.back() - best_end).norm() > 0.0) result.path.push_back(best_end);
    return result;
  }

 private:
  bool InBounds(const Eigen::Vector2d& p) const { return PlanarInBounds(scene_, p); }
  bool Free(const Eigen::Vector2d& p) const { return PlanarFree(obstacles_, p); }
  bool InGoal(const Eigen::Vector2d& p) const { return PlanarInGoal(scene_, p); }
  bool Visible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const { return PlanarVisible(obstacles_, a, b); }

  // The goal region's boundary vertices that do not depend on where the
  // path comes from: the goal polygons' own vertices and the points where
  // their edges meet each other, the C-obstacles' edges and the bounds.
  std::vector<Eigen::Vector2d> FixedGoalCandidates() {
    goal_edges_.clear();
    for (const Polygon2& polygon : scene_.goal_polygons) {
      for (const Segment2& edge : EdgesOf(polygon)) goal_edges_.push_back(edge);
    }
    std::vector<Segment2> other_edges;
    for (const Polygon2& obstacle : scene_.obstacles) {
      for (const Segment2& edge : EdgesOf(obstacle)) other_edges.push_back(edge);
    }
    const Polygon2 bounds = {scene_.bounds_min,
                             {scene_.bounds_max.x(), scene_.bounds_min.y()},
                             scene_.bounds_max,
                             {scene_.bounds_min.x(), scene_.bounds_max.y()}};
    for (const Segment2& edge : EdgesOf(bounds)) other_edges.push_back(edge);

    std::vector<Eigen::Vector2d> candidates;
    for (const Segment2& edge : goal_edges_) candidates.push_back(edge.a);
    Eigen::Vector2d at;
    for (size_t i = 0; i < goal_edges_.size(); ++i) {
      for (size_t j = i + 1; j < goal_edges_.size(); ++j) {
        if (planar::SegmentsIntersect(goal_edges_[i].a, goal_edges_[i].b, goal_edges_[j].a, goal_edges_[j].b, &at)) {
          candidates.push_back(at);
        }
      }
      for (const Segment2& other : other_edges) {
        if (planar::SegmentsIntersect(goal_edges_[i].a, goal_edges_[i].b, other.a, other.b, &at)) {
          candidates.push_back(at);
        }
      }
    }
    return candidates;
  }

  const PlanarScene& scene_;
  const std::vector<planar::PreparedConvex> obstacles_;
  std::vector<Segment2> goal_edges_;
};

}  // namespace

bool PlanarInBounds(const PlanarScene& scene, const Eigen::Vector2d& p) {
  return (p.array() >= scene.bounds_min.array() - kEpsilon).all() &&
         (p.array() <= scene.bounds_max.array() + kEpsilon).all();
}

bool PlanarFree(const PlanarScene& scene, const Eigen::Vector2d& p) {
  for (const Polygon2& obstacle : scene.obstacles)
    if (planar::ConvexContainsStrictly(obstacle, p, kEpsilon)) return false;
  return true;
}

bool PlanarInGoal(const PlanarScene& scene, const Eigen::Vector2d& p) {
  if (scene.goal_kind == GoalRegion::Kind::kInsidePolygons) {
    for (const Polygon2& polygon : scene.goal_polygons)
      if (planar::Contains(polygon, p, kEpsilon)) return true;
    return false;
  }
  for (const Polygon2& forbidden : scene.goal_polygons)
    if (planar::ConvexContainsStrictly(forbidden, p, kEpsilon)) return false;
  return true;
}

bool PlanarVisible(const PlanarScene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  for (const Polygon2& obstacle : scene.obstacles)
    if (CrossesInterior(a, b, obstacle)) return false;
  return true;
}

std::vector<planar::PreparedConvex> PreparedObstacles(const PlanarScene& scene) {
  return std::vector<planar::PreparedConvex>(scene.obstacles.begin(), scene.obstacles.end());
}

bool PlanarFree(const std::vector<planar::PreparedConvex>& obstacles, const Eigen::Vector2d& p) {
  for (const planar::PreparedConvex& obstacle : obstacles)
    if (obstacle.ContainsStrictly(p, kEpsilon)) return false;
  return true;
}

bool PlanarVisible(const std::vector<planar::PreparedConvex>& obstacles, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b) {
  for (const planar::PreparedConvex& obstacle : obstacles)
    if (CrossesInterior(a, b, obstacle)) return false;
  return true;
}

PlanarScene PlanarSceneOf(const PlanningQuery& query) {
  if (!query.moved_mesh || query.moved_mesh->empty()) {
    throw std::invalid_argument("PlanarSceneOf: the moved object has no mesh");
  }
  PlanarScene scene;
  const Eigen::Vector3d start = query.X_WO_start.translation();
  scene.start = start.head<2>();
  scene.bounds_min = query.bounds_min.cwiseMin(scene.start);
  scene.bounds_max = query.bounds_max.cwiseMax(scene.start);
  // The moved footprint relative to the origin, at the held orientation.
  Eigen::Isometry3d R_WO = Eigen::Isometry3d::Identity();
  R_WO.linear() = query.X_WO_start.linear();
  const Polygon2 reflected_moved = planar::Negated(FootprintOfMesh(*query.moved_mesh, R_WO));
  for (const PlacedMesh& obstacle : query.obstacles) {
    if (!obstacle.mesh || obstacle.mesh->empty()) continue;
    scene.obstacles.push_back(planar::MinkowskiSum(FootprintOfMesh(*obstacle.mesh, obstacle.X_WO), reflected_moved));
  }
  scene.goal_kind = query.goal.kind;
  if (query.goal.kind == GoalRegion::Kind::kInsidePolygons) {
    scene.goal_polygons = query.goal.polygons;
  } else {
    for (const ConvexHull3& hull : query.goal.hulls) {
      if (!hull.empty()) scene.goal_polygons.push_back(planar::MinkowskiSum(FootprintOfHull(hull), reflected_moved));
    }
  }
  return scene;
}

ExactPlanarPath ExactShortestPath(const PlanarScene& scene) { return Solver(scene).Solve(); }

ExactPlanarPath ExactShortestPath(const PlanningQuery& query) { return ExactShortestPath(PlanarSceneOf(query)); }

}  // namespace motive
