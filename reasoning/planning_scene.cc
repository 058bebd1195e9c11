#include "reasoning/planning_scene.h"

#include "reasoning/hull.h"
#include "reasoning/polygon2.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>

namespace motive::planning {

Scene::Scene(const PlanningQuery& query, const PlannerOptions& options, const std::vector<bool>& ignored)
    : query_(query),
      moved_(SharedMeshModel(*query.moved_mesh)),
      R_WO_(query.X_WO_start.linear()),
      start_(query.X_WO_start.translation()),
      resolution_(options.collision_resolution) {
  const Eigen::Isometry3d X_WO_at_origin = PoseAt(Eigen::Vector3d::Zero());
  const Eigen::AlignedBox3d box = moved_->WorldBounds(X_WO_at_origin);
  moved_box_min_ = box.min();
  moved_box_max_ = box.max();
  const Polygon2 reflected_footprint = planar::Negated(FootprintOfMesh(*query.moved_mesh, X_WO_at_origin));
  for (size_t i = 0; i < query.obstacles.size(); ++i) {
    const PlacedMesh& placed = query.obstacles[i];
    if (ignored[i] || placed.mesh->empty()) continue;
    Obstacle obstacle{SharedMeshModel(*placed.mesh), placed.X_WO, {}, {}};
    obstacle.bounds = obstacle.model->WorldBounds(placed.X_WO);
    obstacle.near_positions = planar::PreparedConvex(
        planar::MinkowskiSum(FootprintOfMesh(*placed.mesh, placed.X_WO), reflected_footprint));
    obstacles_.push_back(std::move(obstacle));
  }
  if (query.goal.kind == GoalRegion::Kind::kClearOfHulls) {
    for (const ConvexHull3& hull : query.goal.hulls) {
      if (hull.empty()) continue;
      hulls_.push_back(SharedConvexModel(hull));
      hull_near_positions_.push_back(planar::MinkowskiSum(FootprintOfHull(hull), reflected_footprint));
      hull_near_prepared_.emplace_back(hull_near_positions_.back());
    }
  }
}

Eigen::Isometry3d Scene::PoseAt(const Eigen::Vector3d& p_WO) const {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = R_WO_;
  X_WO.translation() = p_WO;
  return X_WO;
}

bool Scene::Collides(const Eigen::Vector3d& p, bool full) const {
  for (const Obstacle& obstacle : obstacles_) {
    if (CollidesWith(obstacle, p, full)) return true;
  }
  return false;
}

bool Scene::MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const double length = (b - a).norm();
  for (const Obstacle& obstacle : obstacles_) {
    if (std::min(a.z(), b.z()) + moved_box_min_.z() > obstacle.bounds.max().z() ||
        std::max(a.z(), b.z()) + moved_box_max_.z() < obstacle.bounds.min().z()) {
      continue;  // the motion stays wholly above or below the obstacle
    }
    double t_low = 0.0;
    double t_high = 0.0;
    if (!obstacle.near_positions.ClipSegment(a.head<2>(), b.head<2>(), -kFootprintSlack, &t_low, &t_high)) {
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

bool Scene::Satisfies(const Eigen::Vector3d& p) const {
  if (query_.goal.kind == GoalRegion::Kind::kInsidePolygons) {
    const Eigen::Vector2d xy = p.head<2>();
    for (const Polygon2& polygon : query_.goal.polygons) {
      if (planar::Contains(polygon, xy)) return true;
    }
    return false;
  }
  const Eigen::Isometry3d X_WO = PoseAt(p);
  for (size_t i = 0; i < hulls_.size(); ++i) {
    if (!hull_near_prepared_[i].ContainsStrictly(p.head<2>(), -kFootprintSlack)) continue;
    if (hulls_[i]->Intersects(*moved_, X_WO)) return false;
  }
  return true;
}

double Scene::OutsideGoalDistance(const Eigen::Vector3d& p) const {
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
  for (const auto& hull : hulls_) {
    if (!hull->Intersects(*moved_, X_WO)) continue;
    double exit = kInfinity;
    const ConvexHull3& h = hull->hull();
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

std::vector<Polygon2> Scene::ObstacleNearPositions() const {
  std::vector<Polygon2> polygons;
  for (const Obstacle& obstacle : obstacles_) polygons.push_back(obstacle.near_positions.polygon());
  return polygons;
}

bool Scene::CollidesWith(const Obstacle& obstacle, const Eigen::Vector3d& p, bool full) const {
  if (p.z() + moved_box_min_.z() > obstacle.bounds.max().z() ||
      p.z() + moved_box_max_.z() < obstacle.bounds.min().z()) {
    return false;
  }
  if (!obstacle.near_positions.ContainsStrictly(p.head<2>(), -kFootprintSlack)) return false;
  const Eigen::Isometry3d X_WO = PoseAt(p);
  return full ? moved_->Intersects(X_WO, *obstacle.model, obstacle.X_WB)
              : moved_->SurfacesIntersect(X_WO, *obstacle.model, obstacle.X_WB);
}

Eigen::Vector3d Space::ToPosition(const ob::State* state) const {
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return {values[0], values[1], dimension == 3 ? values[2] : start_z};
}

void Space::FromPosition(const Eigen::Vector3d& p, ob::State* state) const {
  auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  values[0] = p.x();
  values[1] = p.y();
  if (dimension == 3) values[2] = p.z();
}

bool Space::Contains(const Eigen::Vector3d& p) const {
  const double slack = 1e-12;
  for (int i = 0; i < dimension; ++i) {
    if (p[i] < low[i] - slack || p[i] > high[i] + slack) return false;
  }
  return true;
}

double Space::ExitDistance(const Eigen::Vector3d& from, const Eigen::Vector3d& direction) const {
  double exit = kInfinity;
  for (int i = 0; i < dimension; ++i) {
    if (direction[i] > 0.0) exit = std::min(exit, (high[i] - from[i]) / direction[i]);
    if (direction[i] < 0.0) exit = std::min(exit, (low[i] - from[i]) / direction[i]);
  }
  return std::max(0.0, exit);
}

double PathLength(const Space& space, const std::vector<Eigen::Vector3d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += space.Distance(path[i - 1], path[i]);
  return length;
}

}  // namespace motive::planning
