#include "samples/demonstrator.h"

#include "reasoning/numeric.h"
#include "reasoning/polygon2.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motive {
namespace {

// Projections of `polygon` onto `axis`.
void Project(const Polygon2& polygon, const Eigen::Vector2d& axis, double& low, double& high) {
  low = std::numeric_limits<double>::infinity();
  high = -low;
  for (const auto& p : polygon) {
    const double d = p.dot(axis);
    low = std::min(low, d);
    high = std::max(high, d);
  }
}

// Whether some edge normal of `edges_of` separates a and b by `margin`.
bool SeparatedAlongEdgesOf(const Polygon2& edges_of, const Polygon2& a, const Polygon2& b, double margin) {
  const size_t n = edges_of.size();
  if (n < 2) return false;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = edges_of[(i + 1) % n] - edges_of[i];
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d axis = Eigen::Vector2d(edge.y(), -edge.x()).normalized();
    double a_low, a_high, b_low, b_high;
    Project(a, axis, a_low, a_high);
    Project(b, axis, b_low, b_high);
    if (std::max(b_low - a_high, a_low - b_high) >= margin) return true;
  }
  return false;
}

Polygon2 Translated(const Polygon2& polygon, const Eigen::Vector2d& offset) {
  Polygon2 out = polygon;
  for (auto& p : out) p += offset;
  return out;
}

// Chaikin corner cutting that keeps both end points: the limit is a smooth
// quadratic B-spline inside the control polygon, which is what turns the
// planner's corners into a hand's curved path.
std::vector<Eigen::Vector3d> SmoothCorners(std::vector<Eigen::Vector3d> points, int iterations) {
  for (int it = 0; it < iterations && points.size() > 2; ++it) {
    std::vector<Eigen::Vector3d> cut;
    cut.push_back(points.front());
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      const Eigen::Vector3d& a = points[i];
      const Eigen::Vector3d& b = points[i + 1];
      if (i > 0) cut.push_back(0.75 * a + 0.25 * b);
      if (i + 2 < points.size()) cut.push_back(0.25 * a + 0.75 * b);
    }
    cut.push_back(points.back());
    points = std::move(cut);
  }
  return points;
}

Eigen::Vector3d PointAtLength(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& cumulative,
                              double length) {
  if (length <= 0.0) return points.front();
  if (length >= cumulative.back()) return points.back();
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), length);
  const size_t i = static_cast<size_t>(it - cumulative.begin());  // cumulative[i-1] <= length < cumulative[i]
  const double span = cumulative[i] - cumulative[i - 1];
  const double t = span > 0.0 ? (length - cumulative[i - 1]) / span : 0.0;
  return points[i - 1] + t * (points[i] - points[i - 1]);
}

}  // namespace

Polygon2 FootprintOf(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO) {
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) projected.push_back((X_WO * v).head<2>());
  return planar::ConvexHull(std::move(projected));
}

bool ConvexPolygonsClear(const Polygon2& a, const Polygon2& b, double margin) {
  if (a.empty() || b.empty()) return true;
  // Broad phase: boxes that far apart hold polygons at least as far apart.
  Eigen::Vector2d a_low = a[0], a_high = a[0], b_low = b[0], b_high = b[0];
  for (const auto& p : a) {
    a_low = a_low.cwiseMin(p);
    a_high = a_high.cwiseMax(p);
  }
  for (const auto& p : b) {
    b_low = b_low.cwiseMin(p);
    b_high = b_high.cwiseMax(p);
  }
  if ((b_low - a_high).maxCoeff() >= margin || (a_low - b_high).maxCoeff() >= margin) return true;
  if (SeparatedAlongEdgesOf(a, a, b, margin) || SeparatedAlongEdgesOf(b, a, b, margin)) return true;
  if (a.size() == 1 && b.size() == 1) return (a[0] - b[0]).norm() >= margin;
  return false;
}

Eigen::Isometry3d RestingPose(double x, double y, double yaw) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(x, y, 0.0);
  return X_WO;
}

double MinimumJerkProgress(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}

std::vector<Eigen::Vector2d> PlanPlanarPath(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                            const std::vector<Polygon2>& moving_outlines,
                                            const std::vector<Polygon2>& obstacles, double clearance,
                                            const Eigen::Vector2d& bounds_min,
                                            const Eigen::Vector2d& bounds_max) {
  const auto sweep_clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.005)));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
      for (const auto& outline : moving_outlines) {
        const Polygon2 placed = Translated(outline, p);
        for (const auto& obstacle : obstacles)
          if (!ConvexPolygonsClear(placed, obstacle, clearance)) return false;
      }
    }
    return true;
  };
  if (sweep_clear(start, goal)) return {start, goal};

  // Waypoints: the corners of each obstacle grown by the object's largest
  // reach, so that any yaw of the object passes them.
  double reach = 0.0;
  for (const auto& outline : moving_outlines)
    for (const auto& p : outline) reach = std::max(reach, p.norm());
  const int disc_sides = 16;
  const double disc_radius = (reach + clearance + 0.006) / std::cos(kPi / disc_sides);
  Polygon2 disc;
  for (int i = 0; i < disc_sides; ++i) {
    const double angle = 2.0 * kPi * (i + 0.5) / disc_sides;
    disc.emplace_back(disc_radius * std::cos(angle), disc_radius * std::sin(angle));
  }
  std::vector<Polygon2> grown;
  for (const auto& obstacle : obstacles) grown.push_back(planar::MinkowskiSum(obstacle, disc));

  std::vector<Eigen::Vector2d> nodes = {start, goal};
  for (size_t g = 0; g < grown.size(); ++g) {
    for (const auto& p : grown[g]) {
      if ((p.array() < bounds_min.array()).any() || (p.array() > bounds_max.array()).any()) continue;
      bool inside_other = false;
      for (size_t h = 0; h < grown.size() && !inside_other; ++h)
        if (h != g && planar::ConvexContainsStrictly(grown[h], p, 1e-9)) inside_other = true;
      if (!inside_other) nodes.push_back(p);
    }
  }
  const auto edge_clear = [&](size_t i, size_t j) {
    if (i < 2 || j < 2) return sweep_clear(nodes[i], nodes[j]);
    const Polygon2 segment = {nodes[i], nodes[j]};
    for (const auto& g : grown)
      if (!ConvexPolygonsClear(segment, g, -1e-7)) return false;
    return true;
  };

  // Dijkstra on the dense visibility graph, edges tested lazily.
  const size_t n = nodes.size();
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> previous(n, -1);
  std::vector<bool> done(n, false);
  distance[0] = 0.0;
  for (;;) {
    size_t best = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && std::isfinite(distance[i]) && (best == n || distance[i] < distance[best])) best = i;
    if (best == n || best == 1) break;
    done[best] = true;
    for (size_t j = 0; j < n; ++j) {
      if (done[j]) continue;
      const double candidate = distance[best] + (nodes[j] - nodes[best]).norm();
      if (candidate < distance[j] && edge_clear(best, j)) {
        distance[j] = candidate;
        previous[j] = static_cast<int>(best);
      }
    }
  }
  if (!std::isfinite(distance[1]))
    throw std::runtime_error("PlanPlanarPath: no collision-free path between the two places");
  std::vector<Eigen::Vector2d> path;
  for (int i = 1; i != -1; i = previous[static_cast<size_t>(i)]) path.push_back(nodes[static_cast<size_t>(i)]);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Eigen::Isometry3d> CarryMotion(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO_start,
                                           const Eigen::Isometry3d& X_WO_end, double transit_height,
                                           const std::vector<TableObstacle>& obstacles, double clearance,
                                           const Eigen::Vector2d& bounds_min, const Eigen::Vector2d& bounds_max,
                                           const MotionStyle& style, std::mt19937_64& rng) {
  Eigen::Isometry3d rotation_start = Eigen::Isometry3d::Identity();
  rotation_start.linear() = X_WO_start.linear();
  Eigen::Isometry3d rotation_end = Eigen::Isometry3d::Identity();
  rotation_end.linear() = X_WO_end.linear();
  std::vector<Polygon2> obstacle_outlines;
  for (const auto& o : obstacles) obstacle_outlines.push_back(o.footprint);
  const Eigen::Vector3d p_start = X_WO_start.translation();
  const Eigen::Vector3d p_end = X_WO_end.translation();
  const std::vector<Eigen::Vector2d> planar_path =
      PlanPlanarPath(p_start.head<2>(), p_end.head<2>(),
                     {FootprintOf(mesh, rotation_start), FootprintOf(mesh, rotation_end)}, obstacle_outlines,
                     clearance, bounds_min, bounds_max);

  const double z_transit = std::max({transit_height, p_start.z(), p_end.z()});
  std::vector<Eigen::Vector3d> control = {p_start};
  const auto push = [&control](const Eigen::Vector3d& p) {
    if ((p - control.back()).norm() > 1e-6) control.push_back(p);
  };
  for (const auto& q : planar_path) push(Eigen::Vector3d(q.x(), q.y(), z_transit));
  push(p_end);
  // The first and last control points above the ends make the lift and the
  // set-down start and finish vertically, as a hand does near the table.
  const std::vector<Eigen::Vector3d> curve = SmoothCorners(control, 4);

  std::vector<double> cumulative = {0.0};
  for (size_t i = 1; i < curve.size(); ++i) cumulative.push_back(cumulative.back() + (curve[i] - curve[i - 1]).norm());
  const double length = cumulative.back();
  const double seconds = style.base_seconds + length / style.speed;
  const int frames = std::max(6, static_cast<int>(std::lround(seconds * style.fps)));

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double sway_angle = 2.0 * kPi * unit(rng);
  const double sway = style.sway_radians * (0.3 + 0.7 * unit(rng));
  const Eigen::Vector3d sway_axis(std::cos(sway_angle), std::sin(sway_angle), 0.0);
  const Eigen::Quaterniond q_start(X_WO_start.linear());
  const Eigen::Quaterniond q_end(X_WO_end.linear());

  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(static_cast<size_t>(frames));
  for (int i = 1; i <= frames; ++i) {
    const double s = MinimumJerkProgress(static_cast<double>(i) / frames);
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = (Eigen::AngleAxisd(sway * std::sin(kPi * s), sway_axis) * q_start.slerp(s, q_end))
                        .toRotationMatrix();
    X_WO.translation() = PointAtLength(curve, cumulative, s * length);
    poses.push_back(X_WO);
  }
  poses.back() = X_WO_end;
  return poses;
}

std::vector<Eigen::Isometry3d> PourMotion(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO_held,
                                          const Eigen::Vector2d& direction, double tilt_radians,
                                          double tilt_seconds, double hold_seconds, double fps) {
  const double height = mesh.Bounds().max().z();
  const Eigen::Vector3d centre = X_WO_held * Eigen::Vector3d(0.0, 0.0, height / 2.0);
  const Eigen::Vector2d d = direction.normalized();
  // Turning about z × d takes the object's top towards d.
  const Eigen::Vector3d axis(-d.y(), d.x(), 0.0);
  const auto tilted = [&](double angle) {
    Eigen::Isometry3d about_centre = Eigen::Isometry3d::Identity();
    about_centre.translate(centre);
    about_centre.rotate(Eigen::AngleAxisd(angle, axis));
    about_centre.translate(-centre);
    return Eigen::Isometry3d(about_centre * X_WO_held);
  };
  const int tilt_frames = std::max(4, static_cast<int>(std::lround(tilt_seconds * fps)));
  const int hold_frames = std::max(1, static_cast<int>(std::lround(hold_seconds * fps)));
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 1; i <= tilt_frames; ++i)
    poses.push_back(tilted(tilt_radians * MinimumJerkProgress(static_cast<double>(i) / tilt_frames)));
  // A little shake while the contents run out; it starts and ends at zero.
  for (int i = 1; i <= hold_frames; ++i)
    poses.push_back(tilted(tilt_radians + 0.06 * std::sin(2.0 * kPi * i / hold_frames)));
  for (int i = 1; i <= tilt_frames; ++i)
    poses.push_back(tilted(tilt_radians * (1.0 - MinimumJerkProgress(static_cast<double>(i) / tilt_frames))));
  poses.back() = X_WO_held;
  return poses;
}

}  // namespace motive
