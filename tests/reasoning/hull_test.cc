#include "reasoning/hull.h"

#include "reasoning/polygon2.h"
#include "tests/reasoning/geometry_fixtures.h"

#include <gtest/gtest.h>

#include <random>

namespace motive {
namespace {

using testing::MakeBoxMesh;
using testing::MakeCylinderMesh;
using testing::Translation;

// Every triangle's normal points away from the hull's centroid.
void ExpectOutwardFacing(const ConvexHull3& hull) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) centroid += v;
  centroid /= static_cast<double>(hull.vertices.size());
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d normal = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    EXPECT_GT(normal.dot(a - centroid), 0.0);
  }
}

TEST(ConvexHullOfPoints, CubeWithInteriorPointsHasCubeVolumeAndCornersOnly) {
  std::vector<Eigen::Vector3d> points = MakeBoxMesh(0.1, 0.2, 0.3).vertices;
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> inside(-0.04, 0.04);
  for (int i = 0; i < 50; ++i) points.emplace_back(inside(generator), inside(generator), inside(generator));
  const ConvexHull3 hull = ConvexHullOfPoints(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(HullVolume(hull), 0.1 * 0.2 * 0.3, 1e-12);
  ExpectOutwardFacing(hull);
}

TEST(ConvexHullOfPoints, RejectsFlatAndTooFewPoints) {
  EXPECT_THROW(ConvexHullOfPoints({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), std::invalid_argument);
  std::vector<Eigen::Vector3d> coplanar;
  for (int i = 0; i < 10; ++i) coplanar.emplace_back(i * 0.1, (i * i) % 7 * 0.1, 0.5);
  EXPECT_THROW(ConvexHullOfPoints(coplanar), std::invalid_argument);
}

TEST(HullContainsPoint, InsideOutsideAndBoundary) {
  const ConvexHull3 hull = ConvexHullOfPoints(MakeBoxMesh(1.0, 1.0, 1.0).vertices);
  EXPECT_TRUE(HullContainsPoint(hull, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(HullContainsPoint(hull, {0.5, 0.2, -0.1}));  // on a face
  EXPECT_FALSE(HullContainsPoint(hull, {0.51, 0.0, 0.0}));
  EXPECT_FALSE(HullContainsPoint(hull, {0.4, 0.4, 0.6}));
}

TEST(SweptHull, BoxSweptAlongAStraightLineIsTheLongerBox) {
  const TriangleMesh box = MakeBoxMesh(0.1, 0.1, 0.1);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 100; ++i) poses.push_back(Translation(0.003 * i, 0.0, 0.0));
  const ConvexHull3 hull = SweptHull(box, poses, 8);
  EXPECT_NEAR(HullVolume(hull), (0.1 + 0.3) * 0.1 * 0.1, 1e-12);  // first and last pose included
  ExpectOutwardFacing(hull);
  EXPECT_TRUE(HullContainsPoint(hull, {0.34, 0.0, 0.0}));
  EXPECT_FALSE(HullContainsPoint(hull, {0.36, 0.0, 0.0}));
}

TEST(SweptHull, CoversEverySampledPoseOfAnArc) {
  const TriangleMesh can = MakeCylinderMesh(0.033, 0.1);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 20; ++i) {
    const double angle = M_PI * i / 20.0;
    poses.push_back(Translation(0.3 * std::cos(angle), 0.3 * std::sin(angle), 0.05 + 0.1 * std::sin(angle)));
  }
  const ConvexHull3 hull = SweptHull(can, poses, 64);
  for (const auto& X_WO : poses) {
    for (const auto& v : can.vertices) EXPECT_TRUE(HullContainsPoint(hull, X_WO * v, 1e-9));
  }
  EXPECT_THROW(SweptHull(can, {}, 8), std::invalid_argument);
}

TEST(Footprint, OfARotatedBoxIsTheRotatedRectangle) {
  const TriangleMesh box = MakeBoxMesh(0.2, 0.1, 0.3);
  const Polygon2 footprint = FootprintOfMesh(box, testing::PoseXYYaw(1.0, 2.0, 0.5, M_PI / 2));
  ASSERT_EQ(footprint.size(), 4u);
  EXPECT_NEAR(planar::SignedArea(footprint), 0.02, 1e-12);
  EXPECT_TRUE(planar::Contains(footprint, {1.04, 2.09}));
  EXPECT_FALSE(planar::Contains(footprint, {1.06, 2.0}));
}

TEST(Planar, MinkowskiSumOfSquaresAndContainment) {
  const Polygon2 unit = testing::Rectangle(0, 0, 1, 1);
  const Polygon2 small = testing::Rectangle(-0.1, -0.1, 0.1, 0.1);
  const Polygon2 sum = planar::MinkowskiSum(unit, small);
  EXPECT_NEAR(planar::SignedArea(sum), 1.2 * 1.2, 1e-12);
  EXPECT_TRUE(planar::ConvexContainsStrictly(sum, {1.05, 0.5}, 1e-9));
  EXPECT_FALSE(planar::ConvexContainsStrictly(sum, {1.1, 0.5}, 1e-9));  // on the boundary
  // A non-convex (L-shaped) region.
  const Polygon2 l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(planar::Contains(l_shape, {0.5, 1.5}));
  EXPECT_FALSE(planar::Contains(l_shape, {1.5, 1.5}));
  EXPECT_NEAR(planar::DistanceToBoundary(l_shape, {1.5, 1.5}), 0.5, 1e-12);
}

}  // namespace
}  // namespace motive
