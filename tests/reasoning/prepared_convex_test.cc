#include "reasoning/polygon2.h"
#include "reasoning/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace motive::planar {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The prepared polygon against the plain functions, for one segment and margin.
void ExpectSameAnswers(const PreparedConvex& prepared, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       double margin) {
  double low = -7.0;
  double high = -7.0;
  double prepared_low = -7.0;
  double prepared_high = -7.0;
  const bool clipped = ClipSegmentToConvex(a, b, prepared.polygon(), margin, &low, &high);
  ASSERT_EQ(prepared.ClipSegment(a, b, margin, &prepared_low, &prepared_high), clipped)
      << "segment (" << a.transpose() << ") → (" << b.transpose() << "), margin " << margin;
  ASSERT_TRUE(SameBits(prepared_low, low) && SameBits(prepared_high, high)) << prepared_low << " " << low;
  ASSERT_EQ(prepared.ContainsStrictly(a, margin), ConvexContainsStrictly(prepared.polygon(), a, margin))
      << "point (" << a.transpose() << "), margin " << margin;
}

// Segments that miss, graze, touch at a vertex, run along an edge, end on
// the outline or cross, for convex polygons from large to sliver-thin.
TEST(PreparedConvex, ClipsAndContainsExactlyAsThePlainFunctions) {
  std::mt19937_64 generator(20);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double margins[] = {-1e-7, 0.0, 1e-9, -2e-3, 2e-3};
  int box_tests = 0;
  for (int polygon_index = 0; polygon_index < 400; ++polygon_index) {
    std::vector<Eigen::Vector2d> points;
    const Eigen::Vector2d center(unit(generator) * 2.0 - 1.0, unit(generator) * 2.0 - 1.0);
    const double sx = 0.001 + 0.3 * unit(generator);
    const double sy = polygon_index % 5 == 0 ? 1e-5 : 0.001 + 0.3 * unit(generator);  // some slivers
    const int count = 3 + polygon_index % 9;
    for (int i = 0; i < count; ++i) points.emplace_back(center.x() + sx * unit(generator), center.y() + sy * unit(generator));
    const PreparedConvex prepared(ConvexHull(points));
    if (prepared.polygon().size() < 3) continue;
    box_tests += prepared.box_test() ? 1 : 0;
    const Polygon2& hull = prepared.polygon();
    const auto random_near = [&] {
      return Eigen::Vector2d(center.x() - sx + 3.0 * sx * unit(generator), center.y() - sy + 3.0 * sy * unit(generator));
    };
    for (int s = 0; s < 200; ++s) {
      Eigen::Vector2d a = random_near();
      Eigen::Vector2d b = random_near();
      const size_t i = static_cast<size_t>(s) % hull.size();
      const Eigen::Vector2d& v = hull[i];
      const Eigen::Vector2d& w = hull[(i + 1) % hull.size()];
      switch (s % 6) {
        case 0: break;                                  // anywhere near
        case 1: a = v; break;                           // from a vertex
        case 2: a = v; b = w; break;                    // along an edge
        case 3: a = v + 0.5 * (w - v); break;           // from an edge's middle
        case 4: b = a; break;                           // a point
        case 5: a = v + (v - w) * 1e-7; b = v + (v - w); break;  // beyond a vertex, on its edge line
      }
      for (double margin : margins) {
        ExpectSameAnswers(prepared, a, b, margin);
      }
      // Far away, where the box alone answers.
      const Eigen::Vector2d far(3.0 + unit(generator), unit(generator));
      ExpectSameAnswers(prepared, far, far + Eigen::Vector2d(0.1, -0.2), -1e-7);
    }
  }
  EXPECT_GT(box_tests, 300);
}

// Polygons the box test must leave alone: clockwise, degenerate, with
// repeated vertices; a degenerate polygon clips everything away.
TEST(PreparedConvex, LeavesPolygonsItCannotVouchForToTheEdges) {
  const Polygon2 square = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  EXPECT_TRUE(PreparedConvex(square).box_test());
  const Polygon2 clockwise(square.rbegin(), square.rend());
  EXPECT_FALSE(PreparedConvex(clockwise).box_test());
  const Polygon2 repeated = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  EXPECT_TRUE(PreparedConvex(repeated).box_test());  // an empty edge is skipped, as the functions skip it
  const Polygon2 segment = {{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}};
  EXPECT_FALSE(PreparedConvex(segment).box_test());
  const Polygon2 two = {{0.0, 0.0}, {1.0, 0.0}};
  double low = 0.0;
  double high = 0.0;
  EXPECT_FALSE(PreparedConvex(two).ClipSegment({-1.0, 0.0}, {2.0, 0.0}, -1.0, &low, &high));
  for (const Polygon2& polygon : {clockwise, repeated, segment}) {
    const PreparedConvex prepared(polygon);
    for (double x = -1.5; x <= 2.5; x += 0.25) {
      for (double margin : {-0.3, -1e-7, 0.0, 0.2}) {
        ExpectSameAnswers(prepared, {x, -0.5}, {0.5, x}, margin);
        ExpectSameAnswers(prepared, {x, 3.0}, {x + 0.1, 3.5}, margin);
      }
    }
  }
  // A grown square reaches past its box at the corners by the mitred growth.
  const PreparedConvex prepared(square);
  EXPECT_TRUE(prepared.ContainsStrictly({1.05, 1.05}, -0.1));
  EXPECT_TRUE(prepared.ClipSegment({1.06, 1.1}, {1.1, 1.06}, -0.1, &low, &high));
  EXPECT_FALSE(prepared.ClipSegment({1.1, 1.2}, {1.2, 1.1}, -0.1, &low, &high));
}

}  // namespace
}  // namespace motive::planar

namespace motive {
namespace {

// The prepared forms of the exact planner's tests answer as the plain ones.
TEST(PreparedConvex, PlanarFreeAndVisibleAnswerAsThePlainTests) {
  PlanarScene scene;
  scene.bounds_min = {0.0, 0.0};
  scene.bounds_max = {1.0, 1.0};
  scene.obstacles = {{{0.2, 0.2}, {0.4, 0.2}, {0.4, 0.4}, {0.2, 0.4}}, {{0.6, 0.5}, {0.9, 0.6}, {0.7, 0.9}}};
  const std::vector<planar::PreparedConvex> prepared = PreparedObstacles(scene);
  std::mt19937_64 generator(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector2d> points;
  for (const Polygon2& obstacle : scene.obstacles) points.insert(points.end(), obstacle.begin(), obstacle.end());
  for (int i = 0; i < 200; ++i) points.emplace_back(unit(generator), unit(generator));
  for (const auto& a : points) {
    EXPECT_EQ(PlanarFree(prepared, a), PlanarFree(scene, a));
    for (const auto& b : points) ASSERT_EQ(PlanarVisible(prepared, a, b), PlanarVisible(scene, a, b));
  }
}

}  // namespace
}  // namespace motive
