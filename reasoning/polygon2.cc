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

namespace {

/// One edge of a polygon as the clipping sees it.
struct ClipEdge {
  Eigen::Vector2d from;
  double length = 0.0;     ///< 0: skipped
  Eigen::Vector2d inward;  ///< unit normal into the polygon (when length > 0)
};

/// The part [t_low, t_high] of a→b inside the polygon of `n` edges (`edge_at(i)`, a ClipEdge) shrunk by
/// `margin`: the one loop of ClipSegmentToConvex and PreparedConvex::ClipSegment, so that both compute
/// the same expressions and give the same bits.
template <class EdgeAt>
bool ClipToEdges(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin, size_t n, const EdgeAt& edge_at,
                 double* t_low, double* t_high) {
  double low = 0.0;
  double high = 1.0;
  const Eigen::Vector2d d = b - a;
  for (size_t i = 0; i < n; ++i) {
    const auto& edge = edge_at(i);
    if (edge.length <= 0.0) continue;
    // Inside the shrunk polygon: inward·(a + t d − v) >= margin.
    const double at_a = edge.inward.dot(a - edge.from) - margin;
    const double rate = edge.inward.dot(d);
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

}  // namespace

bool ClipSegmentToConvex(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2& convex,
                         double margin, double* t_low, double* t_high) {
  if (convex.size() < 3) return false;
  const auto edge_at = [&convex](size_t i) {
    ClipEdge edge;
    edge.from = convex[i];
    const Eigen::Vector2d along = convex[(i + 1) % convex.size()] - convex[i];
    edge.length = along.norm();
    if (edge.length > 0.0) edge.inward = Eigen::Vector2d(-along.y() / edge.length, along.x() / edge.length);
    return edge;
  };
  return ClipToEdges(a, b, margin, convex.size(), edge_at, t_low, t_high);
}

namespace {

// Beyond the rounding of the edge tests (coordinates of order one metre,
// errors of order 1e-15 m) by nine orders of magnitude.
constexpr double kClearSlack = 1e-6;

}  // namespace

PreparedConvex::PreparedConvex(Polygon2 convex) : polygon_(std::move(convex)) {
  const size_t n = polygon_.size();
  if (n < 3) return;
  for (size_t i = 0; i < n; ++i) {
    Edge edge;
    edge.from = polygon_[i];
    // As ConvexContainsStrictly and ClipSegmentToConvex compute them.
    edge.along = polygon_[(i + 1) % n] - polygon_[i];
    edge.length = edge.along.norm();
    if (edge.length > 0.0) edge.inward = Eigen::Vector2d(-edge.along.y() / edge.length, edge.along.x() / edge.length);
    edges_.push_back(edge);
    box_min_ = i == 0 ? polygon_[i] : box_min_.cwiseMin(polygon_[i]);
    box_max_ = i == 0 ? polygon_[i] : box_max_.cwiseMax(polygon_[i]);
  }
  if (!((box_max_ - box_min_).array() > 0.0).all() || !box_max_.allFinite() || !box_min_.allFinite()) return;
  // Strictly convex and counter-clockwise: every turn from one (non-empty)
  // edge to the next is to the left and less than a half turn, and the turns
  // add up to one full turn.
  std::vector<const Edge*> real;
  for (const Edge& edge : edges_)
    if (edge.length > 0.0) real.push_back(&edge);
  if (real.size() < 3) return;
  double turning = 0.0;
  double sharpest_cos = 1.0;
  for (size_t i = 0; i < real.size(); ++i) {
    const Eigen::Vector2d& u = real[i]->inward;
    const Eigen::Vector2d& v = real[(i + 1) % real.size()]->inward;
    const double cross = u.x() * v.y() - u.y() * v.x();
    const double dot = u.dot(v);
    if (!(cross > 0.0) || !(dot > -1.0 + 1e-9)) return;
    turning += std::atan2(cross, dot);
    sharpest_cos = std::min(sharpest_cos, dot);
  }
  if (std::abs(turning - 2.0 * 3.14159265358979323846) > 1e-6) return;
  // A corner between normals u and v moves by sqrt(2 / (1 + u·v)) per unit of growth.
  miter_ = std::sqrt(2.0 / (1.0 + sharpest_cos));
  box_test_ = true;
}

bool PreparedConvex::Clear(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin) const {
  if (!box_test_) return false;
  const double grow = std::max(0.0, -margin) * miter_ + kClearSlack;
  return lo.x() > box_max_.x() + grow || hi.x() < box_min_.x() - grow || lo.y() > box_max_.y() + grow ||
         hi.y() < box_min_.y() - grow;
}

bool PreparedConvex::ContainsStrictly(const Eigen::Vector2d& p, double margin) const {
  if (edges_.empty()) return false;
  if (Clear(p, p, margin)) return false;
  for (const Edge& edge : edges_) {
    if (edge.length <= 0.0) continue;
    if (Cross(edge.along, p - edge.from) / edge.length <= margin) return false;
  }
  return true;
}

bool PreparedConvex::ClipSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin, double* t_low,
                                 double* t_high) const {
  if (edges_.empty()) return false;
  if (Clear(a.cwiseMin(b), a.cwiseMax(b), margin)) return false;
  return ClipToEdges(a, b, margin, edges_.size(), [this](size_t i) -> const Edge& { return edges_[i]; }, t_low,
                     t_high);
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
