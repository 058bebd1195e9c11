#include "reasoning/planning.h"

#include "reasoning/collision.h"
#include "reasoning/hull.h"
#include "reasoning/visibility.h"
#include "tests/reasoning/geometry_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

namespace motive {
namespace {

using testing::MakeBoxMesh;
using testing::MakeCylinderMesh;
using testing::OwnedQuery;
using testing::Rectangle;
using testing::Translation;

constexpr double kCanRadius = 0.033;
constexpr double kCanHeight = 0.1;

// A can on a 1.2 x 0.8 table at (x, y), to be moved into `region`.
std::unique_ptr<OwnedQuery> CanQuery(double x, double y, const Polygon2& region) {
  auto owned = std::make_unique<OwnedQuery>();
  PlanningQuery& query = owned->query;
  query.obj_id = 1;
  query.moved_mesh = owned->Keep(MakeCylinderMesh(kCanRadius, kCanHeight));
  query.X_WO_start = Translation(x, y, 0.5 * kCanHeight);
  query.bounds_min = Eigen::Vector2d(0.0, 0.0);
  query.bounds_max = Eigen::Vector2d(1.2, 0.8);
  query.goal.kind = GoalRegion::Kind::kInsidePolygons;
  query.goal.polygons = {region};
  return owned;
}

void AddBox(OwnedQuery& owned, double size_x, double size_y, double size_z, double x, double y,
            double yaw = 0.0) {
  const TriangleMesh* mesh = owned.Keep(MakeBoxMesh(size_x, size_y, size_z));
  owned.query.obstacles.push_back({static_cast<int>(owned.query.obstacles.size()) + 2, mesh,
                                   testing::PoseXYYaw(x, y, 0.5 * size_z, yaw)});
}

// Whether the moved object collides anywhere along the path (checked every
// millimetre) with the obstacles shrunk by `margin` on every side: the
// planner checks motions every PlannerOptions::collision_resolution (5 mm),
// so a path may cut an obstacle's corner by a fraction of that.
bool PathCollides(const PlanningQuery& query, const Path3& path, double margin = 0.002) {
  std::vector<TriangleMesh> shrunk;
  for (const PlacedMesh& obstacle : query.obstacles) {
    // Scaling each axis of a centred box or cylinder by (size − 2 margin) / size
    // moves each face (and a cylinder's side) in by exactly `margin`.
    const Eigen::Vector3d sizes = obstacle.mesh->Bounds().sizes();
    const Eigen::Vector3d scale = (sizes.array() - 2.0 * margin) / sizes.array();
    TriangleMesh mesh = *obstacle.mesh;
    for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
    shrunk.push_back(std::move(mesh));
  }
  for (size_t i = 1; i < path.size(); ++i) {
    const int steps = std::max(1, static_cast<int>((path[i] - path[i - 1]).norm() / 0.001));
    for (int k = 0; k <= steps; ++k) {
      Eigen::Isometry3d X_WO = query.X_WO_start;
      X_WO.translation() = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / steps);
      for (size_t j = 0; j < shrunk.size(); ++j) {
        if (MeshesIntersect(*query.moved_mesh, X_WO, shrunk[j], query.obstacles[j].X_WO)) return true;
      }
    }
  }
  return false;
}

Eigen::Isometry3d AtPathEnd(const PlanningQuery& query, const Path3& path) {
  Eigen::Isometry3d X_WO = query.X_WO_start;
  X_WO.translation() = path.back();
  return X_WO;
}

TEST(QuerySeed, StableAndDistinctPerQueryIdentity) {
  const uint64_t seed = QuerySeed(7, "000001", 3, 1, false);
  EXPECT_EQ(seed, QuerySeed(7, "000001", 3, 1, false));
  // Stored results depend on these values: they must never change.
  EXPECT_EQ(seed, 15822148256599173455ull);
  std::set<uint64_t> seeds = {seed, QuerySeed(8, "000001", 3, 1, false), QuerySeed(7, "000002", 3, 1, false),
                              QuerySeed(7, "000001", 4, 1, false), QuerySeed(7, "000001", 3, 2, false),
                              QuerySeed(7, "000001", 3, 1, true), QuerySeed(7, "00000", 13, 1, false)};
  EXPECT_EQ(seeds.size(), 7u);
}

TEST(PlanStatus, EveryStatusHasItsOwnName) {
  std::set<std::string> names;
  for (PlanStatus status : {PlanStatus::kAlreadySatisfied, PlanStatus::kExactSolution,
                            PlanStatus::kApproximateSolution, PlanStatus::kInvalidStart,
                            PlanStatus::kNoSolution, PlanStatus::kInvalidGoal}) {
    names.insert(ToString(status));
  }
  EXPECT_EQ(names.size(), 6u);
  // OMPL's "exact solution" reached the goal region; it is not the exact optimum.
  EXPECT_EQ(ToString(PlanStatus::kExactSolution), "reached the goal region");
  EXPECT_EQ(ToString(PlanStatus::kApproximateSolution), "approximate: nearest the goal region, not in it");
}

TEST(PlanStatus, FailedAreThoseThatDidNotReachTheGoalRegion) {
  EXPECT_FALSE(PlanFailed(PlanStatus::kAlreadySatisfied));
  EXPECT_FALSE(PlanFailed(PlanStatus::kExactSolution));
  EXPECT_FALSE(PlanFailed(PlanStatus::kInvalidStart));
  EXPECT_TRUE(PlanFailed(PlanStatus::kApproximateSolution));
  EXPECT_TRUE(PlanFailed(PlanStatus::kNoSolution));
  EXPECT_TRUE(PlanFailed(PlanStatus::kInvalidGoal));
}

TEST(PlanOptimalPath, AlreadySatisfiedCostsNothing) {
  auto owned = CanQuery(0.3, 0.3, Rectangle(0.2, 0.2, 0.5, 0.5));
  const PlanResult result = PlanOptimalPath(owned->query, PlannerOptions{});
  EXPECT_EQ(result.status, PlanStatus::kAlreadySatisfied);
  EXPECT_EQ(result.cost, 0.0);
  ASSERT_EQ(result.path.size(), 1u);
  EXPECT_TRUE(result.solved());
}

TEST(PlanOptimalPath, FreeStraightLineMatchesTheDistanceToTheRegion) {
  auto owned = CanQuery(0.2, 0.4, Rectangle(0.8, 0.1, 1.1, 0.5));
  const PlanResult result = PlanOptimalPath(owned->query, PlannerOptions{});
  ASSERT_EQ(result.status, PlanStatus::kExactSolution);
  EXPECT_NEAR(result.cost, 0.6, 0.6 * 0.02);
  EXPECT_TRUE(GoalSatisfied(owned->query, AtPathEnd(owned->query, result.path)));
  EXPECT_NEAR(result.path.front().x(), 0.2, 1e-12);
  for (const auto& p : result.path) EXPECT_DOUBLE_EQ(p.z(), 0.5 * kCanHeight);
}

TEST(PlanOptimalPath, GoesAroundAnObstacleInTheWay) {
  auto owned = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 1.1, 0.5));
  AddBox(*owned, 0.09, 0.3, 0.2, 0.5, 0.4);  // a wall across the straight line
  const PlanResult result = PlanOptimalPath(owned->query, PlannerOptions{});
  ASSERT_EQ(result.status, PlanStatus::kExactSolution);
  const ExactPlanarPath exact = ExactShortestPath(owned->query);
  ASSERT_TRUE(exact.reachable);
  EXPECT_GT(exact.length, 0.6 + 0.01);
  EXPECT_NEAR(result.cost, exact.length, exact.length * 0.02);
  EXPECT_GE(result.cost, exact.length * 0.999);
  EXPECT_FALSE(PathCollides(owned->query, result.path));
  EXPECT_TRUE(GoalSatisfied(owned->query, AtPathEnd(owned->query, result.path)));
}

// As OMPL's own planner tests: many fixed-seed runs, a success rate and a cost bound.
TEST(PlanOptimalPath, StatisticallyWithinTwoPercentOfTheExactPlanarOptimum) {
  std::mt19937_64 generator(2024);
  std::vector<double> ratios;
  int scenes = 0;
  while (scenes < 16) {
    auto owned = testing::RandomPlanarScene(generator);
    const PlanningQuery& query = owned->query;
    bool start_free = true;
    for (const PlacedMesh& o : query.obstacles) {
      start_free = start_free && !MeshesIntersect(*query.moved_mesh, query.X_WO_start, *o.mesh, o.X_WO);
    }
    const ExactPlanarPath exact = ExactShortestPath(query);
    if (!start_free || !exact.reachable || exact.length < 0.01) continue;
    PlannerOptions options;
    options.seed = 1000 + scenes++;
    const PlanResult result = PlanOptimalPath(query, options);
    ASSERT_EQ(result.status, PlanStatus::kExactSolution) << "scene " << scenes;
    ratios.push_back(result.cost / exact.length);
    // Never shorter than the optimum, beyond what checking collisions every
    // few millimetres lets a path cut off a corner.
    EXPECT_GE(ratios.back(), 0.998) << "scene " << scenes;
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_LE(ratios[ratios.size() / 2], 1.02);
  EXPECT_LE(ratios[ratios.size() * 3 / 4], 1.05);
}

TEST(PlanOptimalPath, SameSeedSameResultWhateverRunsBeforeOrBeside) {
  std::mt19937_64 generator(99);
  auto first = testing::RandomPlanarScene(generator);
  auto second = testing::RandomPlanarScene(generator);
  PlannerOptions options_first;
  options_first.seed = 11;
  options_first.iterations = 600;
  PlannerOptions options_second = options_first;
  options_second.seed = 12;

  const PlanResult a1 = PlanOptimalPath(first->query, options_first);
  const PlanResult b1 = PlanOptimalPath(second->query, options_second);
  PlanResult b2 = PlanOptimalPath(second->query, options_second);  // other order
  PlanResult a2 = PlanOptimalPath(first->query, options_first);
  PlanResult a3, b3;
  std::thread thread_a([&] { a3 = PlanOptimalPath(first->query, options_first); });
  std::thread thread_b([&] { b3 = PlanOptimalPath(second->query, options_second); });
  thread_a.join();
  thread_b.join();

  for (const PlanResult* a : {&a2, &a3}) {
    EXPECT_EQ(a->status, a1.status);
    EXPECT_EQ(a->cost, a1.cost);  // bit-identical
    EXPECT_EQ(a->path, a1.path);
  }
  for (const PlanResult* b : {&b2, &b3}) {
    EXPECT_EQ(b->cost, b1.cost);
    EXPECT_EQ(b->path, b1.path);
  }
  // The seed does matter: another one explores differently.
  PlannerOptions other_seed = options_first;
  other_seed.seed = 13;
  other_seed.simplify = false;
  PlannerOptions unsimplified = options_first;
  unsimplified.simplify = false;
  EXPECT_NE(PlanOptimalPath(first->query, other_seed).path, PlanOptimalPath(first->query, unsimplified).path);
}

TEST(PlanOptimalPath, ClearOfASweptHullMatchesTheExactPlanarOptimum) {
  // A box will later be pushed along y = 0.4; the can stands in its way.
  auto owned = CanQuery(0.62, 0.41, {});
  PlanningQuery& query = owned->query;
  const TriangleMesh pushed = MakeBoxMesh(0.09, 0.175, 0.09);
  std::vector<Eigen::Isometry3d> along;
  for (int i = 0; i <= 10; ++i) along.push_back(Translation(0.3 + 0.06 * i, 0.4, 0.045));
  query.goal.kind = GoalRegion::Kind::kClearOfHulls;
  query.goal.hulls = {SweptHull(pushed, along)};
  AddBox(*owned, 0.06, 0.158, 0.21, 0.62, 0.26);  // blocks the short way out (down)
  ASSERT_FALSE(GoalSatisfied(query, query.X_WO_start));

  const PlanResult result = PlanOptimalPath(query, PlannerOptions{});
  ASSERT_EQ(result.status, PlanStatus::kExactSolution);
  const ExactPlanarPath exact = ExactShortestPath(query);
  ASSERT_TRUE(exact.reachable);
  EXPECT_NEAR(result.cost, exact.length, exact.length * 0.02);
  EXPECT_TRUE(GoalSatisfied(query, AtPathEnd(query, result.path)));
  EXPECT_FALSE(PathCollides(query, result.path));
  // Up and out: the hull reaches y = 0.4875, the can's radius beyond it.
  EXPECT_NEAR(result.path.back().y(), 0.4 + 0.0875 + kCanRadius, 0.003);
}

TEST(PlanOptimalPath, TouchingStartIsToleratedButAnEmbeddedOneIsInvalid) {
  auto touching = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 1.1, 0.5));
  // A box whose side is 2 mm inside the can.
  AddBox(*touching, 0.1, 0.1, 0.2, 0.2 + kCanRadius + 0.05 - 0.002, 0.4 + 0.2);
  AddBox(*touching, 0.1, 0.1, 0.2, 0.2 - kCanRadius - 0.05 + 0.002, 0.4);
  const PlanResult tolerated = PlanOptimalPath(touching->query, PlannerOptions{});
  EXPECT_EQ(tolerated.status, PlanStatus::kExactSolution);
  EXPECT_NEAR(tolerated.cost, 0.6, 0.6 * 0.02);

  auto embedded = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 1.1, 0.5));
  AddBox(*embedded, 0.2, 0.2, 0.2, 0.21, 0.4);
  const PlanResult invalid = PlanOptimalPath(embedded->query, PlannerOptions{});
  EXPECT_EQ(invalid.status, PlanStatus::kInvalidStart);
  EXPECT_FALSE(invalid.solved());
  EXPECT_NEAR(invalid.cost, 0.6, 0.6 * 0.02);  // planned without the box it is stuck in
}

TEST(PlanOptimalPath, LiftsOverAWallIn3dButNotInThePlane) {
  auto owned = CanQuery(0.2, 0.4, Rectangle(0.8, 0.2, 1.1, 0.6));
  AddBox(*owned, 0.05, 0.8, 0.08, 0.5, 0.4);  // a low wall across the whole table
  PlannerOptions options;
  options.iterations = 1000;
  const PlanResult planar = PlanOptimalPath(owned->query, options);
  EXPECT_FALSE(planar.solved());

  owned->query.planar = false;
  owned->query.max_lift = 0.2;
  const PlanResult lifted = PlanOptimalPath(owned->query, options);
  ASSERT_EQ(lifted.status, PlanStatus::kExactSolution);
  double highest = 0.0;
  for (const auto& p : lifted.path) {
    EXPECT_GE(p.z(), 0.5 * kCanHeight - 1e-12);
    highest = std::max(highest, p.z());
  }
  EXPECT_GT(highest, 0.08 + 0.5 * kCanHeight);  // the can's bottom clears the wall top
  EXPECT_GT(lifted.cost, 0.6);
  EXPECT_LT(lifted.cost, 0.6 + 2 * 0.08 + 0.05);
  EXPECT_FALSE(PathCollides(owned->query, lifted.path));
}

TEST(PlanOptimalPath, GoalCoveredByAnObstacleOrMissingIsInvalid) {
  auto covered = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 0.9, 0.5));
  AddBox(*covered, 0.3, 0.4, 0.1, 0.85, 0.4);
  EXPECT_EQ(PlanOptimalPath(covered->query, PlannerOptions{}).status, PlanStatus::kInvalidGoal);
  auto none = CanQuery(0.2, 0.4, {});
  none->query.goal.polygons.clear();
  EXPECT_EQ(PlanOptimalPath(none->query, PlannerOptions{}).status, PlanStatus::kInvalidGoal);
}

TEST(PlanOptimalPath, RejectsMalformedQueries) {
  auto owned = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 1.1, 0.5));
  PlanningQuery no_mesh = owned->query;
  no_mesh.moved_mesh = nullptr;
  EXPECT_THROW(PlanOptimalPath(no_mesh, PlannerOptions{}), std::invalid_argument);
  PlanningQuery no_bounds = owned->query;
  no_bounds.bounds_max = no_bounds.bounds_min;
  EXPECT_THROW(PlanOptimalPath(no_bounds, PlannerOptions{}), std::invalid_argument);
  PlannerOptions no_iterations;
  no_iterations.iterations = 0;
  EXPECT_THROW(PlanOptimalPath(owned->query, no_iterations), std::invalid_argument);
}

TEST(GoalSatisfied, InsidePolygonsUsesTheOriginAndClearOfHullsTheSolid) {
  auto owned = CanQuery(0.2, 0.4, Rectangle(0.8, 0.3, 1.1, 0.5));
  EXPECT_TRUE(GoalSatisfied(owned->query, Translation(0.8, 0.3, 0.05)));  // on the corner
  EXPECT_FALSE(GoalSatisfied(owned->query, Translation(0.79, 0.4, 0.05)));
  owned->query.goal.kind = GoalRegion::Kind::kClearOfHulls;
  owned->query.goal.hulls = {ConvexHullOfPoints(MakeBoxMesh(0.2, 0.2, 0.2).vertices)};
  EXPECT_FALSE(GoalSatisfied(owned->query, Translation(0.0, 0.0, 0.0)));  // wholly inside
  EXPECT_FALSE(GoalSatisfied(owned->query, Translation(0.13, 0.0, 0.0)));
  EXPECT_TRUE(GoalSatisfied(owned->query, Translation(0.14, 0.0, 0.0)));
}

}  // namespace
}  // namespace motive
