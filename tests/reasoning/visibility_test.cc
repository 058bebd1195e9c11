#include "reasoning/visibility.h"

#include "reasoning/polygon2.h"
#include "tests/reasoning/geometry_fixtures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motive {
namespace {

using testing::Rectangle;

PlanarScene PointScene(const Eigen::Vector2d& start) {
  PlanarScene scene;
  scene.start = start;
  scene.bounds_min = Eigen::Vector2d(-2, -2);
  scene.bounds_max = Eigen::Vector2d(2, 2);
  return scene;
}

TEST(ExactShortestPath, StraightToTheNearestPointOfARegion) {
  PlanarScene scene = PointScene({0, 0});
  scene.goal_polygons = {Rectangle(1, -0.5, 2, 0.5), Rectangle(-1, 1.2, 1, 1.6)};
  const ExactPlanarPath path = ExactShortestPath(scene);
  ASSERT_TRUE(path.reachable);
  EXPECT_NEAR(path.length, 1.0, 1e-12);
  ASSERT_EQ(path.path.size(), 2u);
  EXPECT_NEAR(path.path.back().x(), 1.0, 1e-12);
  EXPECT_NEAR(path.path.back().y(), 0.0, 1e-12);
}

TEST(ExactShortestPath, AroundAnObstacleCornerAndAlongItsEdge) {
  PlanarScene scene = PointScene({0, 0});
  scene.obstacles = {Rectangle(0.4, -0.2, 0.6, 0.2)};
  scene.goal_polygons = {Rectangle(1, -1, 1.5, 1)};
  const ExactPlanarPath path = ExactShortestPath(scene);
  ASSERT_TRUE(path.reachable);
  // Over the corner (0.4, 0.2), then straight along the top edge to x = 1.
  EXPECT_NEAR(path.length, std::sqrt(0.2) + 0.6, 1e-9);
  EXPECT_NEAR(path.path.back().x(), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(path.path.back().y()), 0.2, 1e-9);
}

TEST(ExactShortestPath, EndsWhereAnObstacleCutsTheRegionBoundary) {
  // The region's nearest edge is covered by an obstacle except beyond y = 0.3:
  // the path must go around and end where the obstacle's edge crosses it.
  PlanarScene scene = PointScene({0, 0});
  scene.obstacles = {Rectangle(0.9, -0.3, 1.4, 0.3)};
  scene.goal_polygons = {Rectangle(1, -1, 1.5, 1)};
  const ExactPlanarPath path = ExactShortestPath(scene);
  ASSERT_TRUE(path.reachable);
  EXPECT_NEAR(path.length, std::hypot(0.9, 0.3) + 0.1, 1e-9);
}

TEST(ExactShortestPath, StartInsideTheGoalCostsNothingAndAnEnclosedGoalIsUnreachable) {
  PlanarScene scene = PointScene({0, 0});
  scene.goal_polygons = {Rectangle(-0.1, -0.1, 0.1, 0.1)};
  EXPECT_EQ(ExactShortestPath(scene).length, 0.0);

  PlanarScene enclosed = PointScene({0, 0});
  enclosed.goal_polygons = {Rectangle(1.0, 1.0, 1.2, 1.2)};
  enclosed.obstacles = {Rectangle(0.8, 0.8, 1.4, 0.9), Rectangle(0.8, 1.3, 1.4, 1.4),
                        Rectangle(0.8, 0.8, 0.9, 1.4), Rectangle(1.3, 0.8, 1.4, 1.4)};
  const ExactPlanarPath path = ExactShortestPath(enclosed);
  EXPECT_FALSE(path.reachable);
  EXPECT_TRUE(std::isinf(path.length));
}

TEST(ExactShortestPath, BoundsBlockTheWayAround) {
  // A wall from the bottom bound to y = 0.5 with the top bound at 0.6: the
  // path must squeeze through the gap above it.
  PlanarScene scene = PointScene({0, 0});
  scene.bounds_min = Eigen::Vector2d(-1, -0.2);
  scene.bounds_max = Eigen::Vector2d(2, 0.6);
  scene.obstacles = {Rectangle(0.45, -0.5, 0.55, 0.5)};
  scene.goal_polygons = {Rectangle(1.0, -0.2, 1.2, 0.0)};
  const ExactPlanarPath path = ExactShortestPath(scene);
  ASSERT_TRUE(path.reachable);
  EXPECT_NEAR(path.length, std::hypot(0.45, 0.5) + 0.1 + std::hypot(0.45, 0.5), 1e-9);
}

TEST(ExactShortestPath, ClearOfForbiddenPolygonsLeavesByTheNearestOpenSide) {
  PlanarScene scene = PointScene({0, 0});
  scene.goal_kind = GoalRegion::Kind::kClearOfHulls;
  scene.goal_polygons = {Rectangle(-0.1, -0.2, 0.3, 0.2)};
  EXPECT_NEAR(ExactShortestPath(scene).length, 0.1, 1e-12);  // out through x = -0.1
  scene.obstacles = {Rectangle(-0.2, -0.5, -0.05, 0.5)};      // that side is blocked
  EXPECT_NEAR(ExactShortestPath(scene).length, 0.2, 1e-12);
}

TEST(PlanarSceneOf, GrowsObstaclesByTheMovedFootprint) {
  testing::OwnedQuery owned;
  PlanningQuery& query = owned.query;
  query.moved_mesh = owned.Keep(testing::MakeBoxMesh(0.1, 0.2, 0.1));
  query.X_WO_start = testing::Translation(0.2, 0.2, 0.05);
  query.bounds_max = Eigen::Vector2d(1.2, 0.8);
  const TriangleMesh* obstacle = owned.Keep(testing::MakeBoxMesh(0.3, 0.1, 0.2));
  query.obstacles.push_back({2, obstacle, testing::Translation(0.6, 0.4, 0.1)});
  query.goal.kind = GoalRegion::Kind::kInsidePolygons;
  query.goal.polygons = {Rectangle(0.9, 0.0, 1.2, 0.8)};
  const PlanarScene scene = PlanarSceneOf(query);
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_NEAR(planar::SignedArea(scene.obstacles[0]), (0.3 + 0.1) * (0.1 + 0.2), 1e-12);
  EXPECT_TRUE(planar::ConvexContainsStrictly(scene.obstacles[0], {0.6 + 0.19, 0.4 + 0.14}, 1e-9));
  EXPECT_FALSE(planar::ConvexContainsStrictly(scene.obstacles[0], {0.6 + 0.21, 0.4}, 1e-9));
  EXPECT_NEAR(ExactShortestPath(query).length, 0.7, 1e-12);  // straight below the obstacle
}

}  // namespace
}  // namespace motive
