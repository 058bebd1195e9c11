#include "reasoning/polygon2.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motive::planar {

Polygon2 ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon2 hull(2 * points.size());
  size_t k = 0;
  for (const auto& p : points) {  // lower chain
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0) --k;
    hull[k++] = p;
  }
  const size_t lower_size = k + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper chain
    while (k >= lower_size && Cross(hull[k - 1] - hull[k - 2], *it - hull[k - 2]) <= 0) --k;
    hull[k++] = *it;
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

double SignedArea(const Polygon2& polygon) {
  double twice_area = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    twice_area += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice_area;
}

Eigen::Vector2d ClosestPointOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                      const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double length_squared = ab.squaredNorm();
  if (length_squared <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / length_squared, 0.0, 1.0);
  return a + t * ab;
}

Eigen::Vector2d ClosestBoundaryPoint(const Polygon2& polygon, const Eigen::Vector2d& p) {
  Eigen::Vector2d best = polygon.front();
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d q = ClosestPointOnSegment(polygon[i], polygon[(i + 1) % polygon.size()], p);
    const double distance = (q - p).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = q;
    }
  }
  return best;
}

double DistanceToBoundary(const Polygon2& polygon, const Eigen::Vector2d& p) {
  if (polygon.empty()) return std::numeric_limits<double>::infinity();
  return (ClosestBoundaryPoint(polygon, p) - p).norm();
}

bool PointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& point) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y())) {
      const double x_cross = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

bool Contains(const Polygon2& polygon, const Eigen::Vector2d& p, double tolerance) {
  if (polygon.empty()) return false;
  if (DistanceToBoundary(polygon, p) <= tolerance) return true;
  return PointInPolygon(polygon, p);  // even-odd crossing rule
}

bool ConvexContainsStrictly(const Polygon2& convex, const Eigen::Vector2d& p, double margin) {
  if (convex.size() < 3) return false;
  for (size_t i = 0; i < convex.size(); ++i) {
    const Eigen::Vector2d edge = convex[(i + 1) % convex.size()] - convex[i];
    const double length = edge.norm();
    if (length <= 0.0) continue;
    if (Cross(edge, p - convex[i]) / length <= margin) return false;
  }
  return true;
}

bool ClipSegmentToConvex(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2& convex,
                         double margin, double* t_low, double* t_high) {
  if (convex.size() < 3) return false;
  double low = 0.0;
  double high = 1.0;
  const Eigen::Vector2d d = b - a;
  for (size_t i = 0; i < convex.size(); ++i) {
    const Eigen::Vector2d edge = convex[(i + 1) % convex.size()] - convex[i];
    const double length = edge.norm();
    if (length <= 0.0) continue;
    const Eigen::Vector2d inward(-edge.y() / length, edge.x() / length);
    // Inside the shrunk polygon: inward·(a + t d − v) >= margin.
    const double at_a = inward.dot(a - convex[i]) - margin;
    const double rate = inward.dot(d);
    if (std::abs(rate) < 1e-300) {
      if (at_a < 0.0) return false;
      continue;
    }
    const double t = -at_a / rate;
    if (rate > 0.0) {
      low = std::max(low, t);
    } else {
      high = std::min(high, t);
    }
    if (low > high) return false;
  }
  *t_low = low;
  *t_high = high;
  return true;
}

Polygon2 Negated(const Polygon2& polygon) {
  Polygon2 negated;
  negated.reserve(polygon.size());
  for (const auto& v : polygon) negated.push_back(-v);
  return negated;
}

Polygon2 MinkowskiSum(const Polygon2& a, const Polygon2& b) {
  if (a.empty() || b.empty()) return {};
  // The sum of two convex polygons is the hull of all pairwise vertex sums;
  // with the few vertices of footprints this is simpler than edge merging
  // and just as exact.
  std::vector<Eigen::Vector2d> sums;
  sums.reserve(a.size() * b.size());
  for (const auto& va : a) {
    for (const auto& vb : b) sums.push_back(va + vb);
  }
  return ConvexHull(std::move(sums));
}

bool SegmentsIntersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1,
                       Eigen::Vector2d* at) {
  const Eigen::Vector2d r = a1 - a0;
  const Eigen::Vector2d s = b1 - b0;
  const double denominator = Cross(r, s);
  const Eigen::Vector2d ab = b0 - a0;
  if (std::abs(denominator) < 1e-18) return false;  // parallel: no single crossing point
  const double t = Cross(ab, s) / denominator;
  const double u = Cross(ab, r) / denominator;
  constexpr double kSlack = 1e-12;
  if (t < -kSlack || t > 1.0 + kSlack || u < -kSlack || u > 1.0 + kSlack) return false;
  if (at) *at = a0 + std::clamp(t, 0.0, 1.0) * r;
  return true;
}

}  // namespace motive::planar
