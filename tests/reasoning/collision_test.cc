#include "reasoning/collision.h"

#include "reasoning/hull.h"
#include "tests/reasoning/geometry_fixtures.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using testing::MakeBoxMesh;
using testing::MakeCylinderMesh;
using testing::PoseXYYaw;
using testing::Translation;

TEST(MeshesIntersect, ApartCrossingAndTouching) {
  const TriangleMesh box = MakeBoxMesh(0.1, 0.1, 0.1);
  const TriangleMesh can = MakeCylinderMesh(0.033, 0.12);
  EXPECT_FALSE(MeshesIntersect(box, Translation(0, 0, 0), can, Translation(0.09, 0, 0)));
  EXPECT_TRUE(MeshesIntersect(box, Translation(0, 0, 0), can, Translation(0.08, 0, 0)));
  EXPECT_TRUE(MeshesIntersect(box, Translation(0, 0, 0), box, PoseXYYaw(0.12, 0, 0, M_PI / 4)));
  EXPECT_FALSE(MeshesIntersect(box, Translation(0, 0, 0), box, PoseXYYaw(0.1415, 0, 0, M_PI / 4)));
}

TEST(MeshesIntersect, OneWhollyInsideTheOtherCounts) {
  const TriangleMesh big = MakeBoxMesh(0.5, 0.5, 0.5);
  const TriangleMesh small = MakeCylinderMesh(0.03, 0.1);
  EXPECT_TRUE(MeshesIntersect(big, Translation(0, 0, 0), small, Translation(0.1, -0.05, 0.02)));
  EXPECT_TRUE(MeshesIntersect(small, Translation(0.1, -0.05, 0.02), big, Translation(0, 0, 0)));
}

TEST(MeshIntersectsHull, CountsCrossingAndContainmentBothWays) {
  const TriangleMesh can = MakeCylinderMesh(0.033, 0.12);
  const ConvexHull3 hull = ConvexHullOfPoints(MakeBoxMesh(0.4, 0.2, 0.3).vertices);
  EXPECT_TRUE(MeshIntersectsHull(can, Translation(0, 0, 0), hull));       // wholly inside
  EXPECT_TRUE(MeshIntersectsHull(can, Translation(0.21, 0, 0), hull));    // crossing a face
  EXPECT_FALSE(MeshIntersectsHull(can, Translation(0.24, 0, 0), hull));   // apart
  EXPECT_FALSE(MeshIntersectsHull(can, Translation(0, 0.15, 0.2), hull));
  // The hull wholly inside a large mesh.
  const TriangleMesh crate = MakeBoxMesh(1.0, 1.0, 1.0);
  EXPECT_TRUE(MeshIntersectsHull(crate, Translation(0.05, 0, 0), hull));
}

// MeshIntersectsHull keeps the models of recent meshes and hulls: one changed in place (the same object,
// other content), or more of them than it keeps, must still be answered as fresh models would.
TEST(MeshIntersectsHull, AMeshOrHullChangedInPlaceIsAnsweredAfresh) {
  TriangleMesh can = MakeCylinderMesh(0.033, 0.12);
  ConvexHull3 hull = ConvexHullOfPoints(MakeBoxMesh(0.4, 0.2, 0.3).vertices);
  EXPECT_FALSE(MeshIntersectsHull(can, Translation(0.24, 0, 0), hull));
  hull = ConvexHullOfPoints(MakeBoxMesh(0.6, 0.2, 0.3).vertices);  // wider: now it reaches the can
  EXPECT_TRUE(MeshIntersectsHull(can, Translation(0.24, 0, 0), hull));
  can = MakeCylinderMesh(0.01, 0.12);  // thinner, further out: apart again
  EXPECT_FALSE(MeshIntersectsHull(can, Translation(0.32, 0, 0), hull));
  for (int k = 0; k < 80; ++k) {  // more hulls than it keeps, each asked twice
    const double half = 0.105 + 0.01 * k;  // never touching the can (radius 0.01 at x = 0.3)
    const ConvexHull3 grown = ConvexHullOfPoints(MakeBoxMesh(2 * half, 0.2, 0.3).vertices);
    for (int twice = 0; twice < 2; ++twice) {
      EXPECT_EQ(MeshIntersectsHull(can, Translation(0.3, 0, 0), grown), half + 0.01 > 0.3) << k;
      EXPECT_EQ(ConvexCollisionModel(grown).Intersects(MeshCollisionModel(can), Translation(0.3, 0, 0)),
                half + 0.01 > 0.3) << k;
    }
  }
}

// The shared models: one per content; a mesh or hull changed in place gets a
// model of its new content; a model outlives the thread's forgetting it.
TEST(SharedMeshModel, SameContentSharesAModelChangedContentGetsAFreshOne) {
  TriangleMesh box = MakeBoxMesh(0.1, 0.1, 0.1);
  const TriangleMesh copy = box;
  const std::shared_ptr<const MeshCollisionModel> first = SharedMeshModel(box);
  EXPECT_EQ(SharedMeshModel(copy), first);
  for (auto& v : box.vertices) v *= 2.0;  // 0.2 m now
  const std::shared_ptr<const MeshCollisionModel> grown = SharedMeshModel(box);
  EXPECT_NE(grown, first);
  const MeshCollisionModel other(MakeBoxMesh(0.1, 0.1, 0.1));
  const Eigen::Isometry3d X_WB = Translation(0.14, 0, 0);  // touches the 0.2 m box only
  EXPECT_TRUE(grown->Intersects(Eigen::Isometry3d::Identity(), other, X_WB));
  EXPECT_FALSE(first->Intersects(Eigen::Isometry3d::Identity(), other, X_WB));
  for (int k = 0; k < 100; ++k) SharedMeshModel(MakeBoxMesh(0.01 * (k + 1), 0.1, 0.1));  // pushes both out
  EXPECT_FALSE(first->Intersects(Eigen::Isometry3d::Identity(), other, X_WB));
  EXPECT_EQ(first->mesh().vertices, copy.vertices);
  EXPECT_NE(SharedMeshModel(copy), first);  // forgotten: built afresh
  EXPECT_THROW(SharedMeshModel(TriangleMesh{}), std::invalid_argument);

  ConvexHull3 hull = ConvexHullOfPoints(MakeBoxMesh(0.2, 0.2, 0.2).vertices);
  const std::shared_ptr<const ConvexCollisionModel> hull_model = SharedConvexModel(hull);
  EXPECT_EQ(SharedConvexModel(hull), hull_model);
  const MeshCollisionModel can(MakeCylinderMesh(0.02, 0.1));
  EXPECT_FALSE(hull_model->Intersects(can, Translation(0.15, 0, 0)));
  for (auto& v : hull.vertices) v.x() *= 2.0;  // reaches x = 0.2 now
  EXPECT_TRUE(SharedConvexModel(hull)->Intersects(can, Translation(0.15, 0, 0)));
  EXPECT_THROW(SharedConvexModel(ConvexHull3{}), std::invalid_argument);
}

TEST(MeshCollisionModel, ContainsPointByParity) {
  const MeshCollisionModel can(MakeCylinderMesh(0.05, 0.2, 32));
  const Eigen::Isometry3d X_WC = PoseXYYaw(1.0, 0.5, 0.1, 0.3);
  EXPECT_TRUE(can.ContainsPoint(X_WC, {1.0, 0.5, 0.1}));
  EXPECT_TRUE(can.ContainsPoint(X_WC, {1.04, 0.5, 0.19}));
  EXPECT_FALSE(can.ContainsPoint(X_WC, {1.0, 0.56, 0.1}));
  EXPECT_FALSE(can.ContainsPoint(X_WC, {1.0, 0.5, 0.21}));
  EXPECT_THROW(MeshCollisionModel(TriangleMesh{}), std::invalid_argument);
}

TEST(MeshCollisionModel, WorldBoundsOfARotatedBox) {
  const MeshCollisionModel box(MakeBoxMesh(0.2, 0.1, 0.3));
  const Eigen::AlignedBox3d bounds = box.WorldBounds(PoseXYYaw(1, 2, 3, M_PI / 2));
  EXPECT_NEAR(bounds.min().x(), 0.95, 1e-12);
  EXPECT_NEAR(bounds.max().y(), 2.1, 1e-12);
  EXPECT_NEAR(bounds.max().z(), 3.15, 1e-12);
}

}  // namespace
}  // namespace motive
