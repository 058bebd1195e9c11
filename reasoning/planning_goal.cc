#include "reasoning/planning_goal.h"

#include "reasoning/numeric.h"
#include "reasoning/polygon2.h"

#include <algorithm>
#include <cmath>

namespace motive::planning {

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

GoalProposer::GoalProposer(const Scene& scene, const Space& space)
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

Eigen::Vector3d GoalProposer::Propose(std::mt19937_64& generator) const {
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

std::vector<Eigen::Vector3d> GoalProposer::Hints() const {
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

bool GoalProposer::Sample(std::mt19937_64& generator, int attempts, Eigen::Vector3d* found) const {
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

GoalEndRefiner::GoalEndRefiner(const Scene& scene, const Space& space)
    : scene_(scene), space_(space), outline_(GoalOutline(scene)) {
  // Goal tests against hulls cost a collision query each: march coarser.
  coarse_step_ = scene.InsideHullGoal() ? 0.01 : 0.0025;
  bisections_ = scene.InsideHullGoal() ? 16 : 24;
  azimuths_ = scene.InsideHullGoal() ? 16 : 48;
  pattern_iterations_ = scene.InsideHullGoal() ? 16 : 32;
}

void GoalEndRefiner::Refine(std::vector<Eigen::Vector3d>& path) const {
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

bool GoalEndRefiner::NearestReachableGoal(const Eigen::Vector3d& from, double limit, Eigen::Vector3d* end,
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
  if (space_.dimension == 3) elevations = {-kPi / 3, -kPi / 6, 0.0, kPi / 6, kPi / 3};
  double best_azimuth = 0.0;
  double best_elevation = 0.0;
  double best_along = kInfinity;
  for (double elevation : elevations) {
    for (int k = 0; k < azimuths_; ++k) {
      const double azimuth = 2.0 * kPi * k / azimuths_;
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
    double step = kPi / azimuths_;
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

bool GoalEndRefiner::FirstGoalOnRay(const Eigen::Vector3d& from, const Eigen::Vector3d& direction, double max_length,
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

}  // namespace motive::planning
