// Planar geometry in the table plane (world x, y): the small set of exact
// polygon operations the planar planning reference and footprints need.
// Kept in namespace motive::planar so generic names do not collide.
#pragma once

#include "reasoning/types.h"

#include <vector>

namespace motive::planar {

/// z-component of the 3-D cross product of (a, 0) and (b, 0).
inline double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Convex hull of `points` (Andrew's monotone chain): counter-clockwise, no
/// collinear vertices. Fewer than three distinct non-collinear points give
/// the distinct extreme points (0, 1 or 2 of them).
Polygon2 ConvexHull(std::vector<Eigen::Vector2d> points);

/// Signed area (positive for counter-clockwise polygons).
double SignedArea(const Polygon2& polygon);

/// The closest point to `p` on the segment from `a` to `b`.
Eigen::Vector2d ClosestPointOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                      const Eigen::Vector2d& p);

/// Distance from `p` to the boundary of `polygon` (infinity for an empty one).
double DistanceToBoundary(const Polygon2& polygon, const Eigen::Vector2d& p);

/// The closest point to `p` on the boundary of `polygon` (which must not be empty).
Eigen::Vector2d ClosestBoundaryPoint(const Polygon2& polygon, const Eigen::Vector2d& p);

/// Whether `point` lies inside `polygon` (even-odd rule; the boundary counts
/// for neither side in a consistent way). False for an empty polygon.
bool PointInPolygon(const Polygon2& polygon, const Eigen::Vector2d& point);

/// Whether `p` lies inside the simple polygon or within `tolerance` of its
/// boundary (either orientation).
bool Contains(const Polygon2& polygon, const Eigen::Vector2d& p, double tolerance = 1e-9);

/// Whether `p` lies inside the convex counter-clockwise polygon at least
/// `margin` away from every edge line (margin may be negative to widen it).
bool ConvexContainsStrictly(const Polygon2& convex, const Eigen::Vector2d& p, double margin);

/// Clips the segment a + t (b − a), t in [0, 1], to the convex
/// counter-clockwise polygon shrunk by `margin` (negative grows it). Returns
/// whether some of it remains; [*t_low, *t_high] is that part (a single
/// point counts). A degenerate polygon (under 3 vertices) clips everything away.
bool ClipSegmentToConvex(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Polygon2& convex,
                         double margin, double* t_low, double* t_high);

/// A convex polygon prepared for many ConvexContainsStrictly and
/// ClipSegmentToConvex tests (collision checks and visibility tests ask
/// about the same C-obstacles thousands of times): its edges and inward
/// normals computed once, exactly as those functions compute them, so the
/// answers are theirs bit for bit; and its bounding box, by which a point or
/// segment clear of it (by more than the margin's mitred growth and a
/// micrometre) is answered without the edges. The box test is used only for
/// a polygon found strictly convex and counter-clockwise (the only kind the
/// functions define); any other is tested edge by edge, as they would.
class PreparedConvex {
 public:
  PreparedConvex() = default;
  explicit PreparedConvex(Polygon2 convex);

  const Polygon2& polygon() const { return polygon_; }
  /// Whether the bounding-box test is used (strictly convex, counter-clockwise).
  bool box_test() const { return box_test_; }

  /// ConvexContainsStrictly(polygon(), p, margin).
  bool ContainsStrictly(const Eigen::Vector2d& p, double margin) const;

  /// ClipSegmentToConvex(a, b, polygon(), margin, t_low, t_high).
  bool ClipSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin, double* t_low,
                   double* t_high) const;

 private:
  /// Whether the box [lo, hi] lies clear of the polygon shrunk by `margin`
  /// (grown, if negative) by more than the slack: then no test can pass.
  bool Clear(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin) const;

  struct Edge {
    Eigen::Vector2d from;
    Eigen::Vector2d along;   ///< to the next vertex
    double length = 0.0;     ///< 0: skipped, as the functions skip it
    Eigen::Vector2d inward;  ///< unit normal into the polygon
  };
  Polygon2 polygon_;
  std::vector<Edge> edges_;
  Eigen::Vector2d box_min_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d box_max_ = Eigen::Vector2d::Zero();
  /// How far the polygon grown by a unit margin (edge lines moved out by 1,
  /// corners mitred) reaches beyond the polygon at most: 1/cos(half the
  /// sharpest turn).
  double miter_ = 1.0;
  bool box_test_ = false;
};

/// The point reflection -P of a polygon (counter-clockwise stays counter-clockwise).
Polygon2 Negated(const Polygon2& polygon);

/// Minkowski sum A ⊕ B of two convex counter-clockwise polygons (any vertex
/// counts, including a single point): counter-clockwise, convex.
Polygon2 MinkowskiSum(const Polygon2& a, const Polygon2& b);

/// Whether the closed segments [a0, a1] and [b0, b1] cross at a single point
/// (parallel segments, even overlapping ones, do not); `at` receives it.
bool SegmentsIntersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1,
                       Eigen::Vector2d* at);

}  // namespace motive::planar
