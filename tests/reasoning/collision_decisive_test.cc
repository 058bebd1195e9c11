#include "reasoning/collision.h"
#include "reasoning/hull.h"
#include "tests/reasoning/geometry_fixtures.h"

#include <fcl/fcl.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace motive {
namespace {

using testing::MakeBoxMesh;
using testing::MakeCylinderMesh;
using testing::PoseXYYaw;
using testing::Translation;

// ConvexCollisionModel::Intersects as it was before its decisive tests: FCL
// between the mesh's OBBRSS tree and the convex, then the containment test.
class FclOnly {
 public:
  FclOnly(const TriangleMesh& mesh, const ConvexHull3& hull) : hull_(hull) {
    std::vector<fcl::Triangle> triangles;
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    bvh_ = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    bvh_->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
    bvh_->addSubModel(mesh.vertices, triangles);
    bvh_->endModel();
    auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    convex_ = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
    for (const auto& v : hull.vertices) bounds_.extend(v);
  }

  bool Intersects(const MeshCollisionModel& model, const Eigen::Isometry3d& X_WO) const {
    if (!bounds_.intersects(model.WorldBounds(X_WO))) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(bvh_.get(), X_WO, convex_.get(), Eigen::Isometry3d::Identity(), request, result) > 0) return true;
    return model.ContainsPoint(X_WO, hull_.vertices.front());
  }

 private:
  const ConvexHull3& hull_;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh_;
  std::shared_ptr<fcl::Convexd> convex_;
  Eigen::AlignedBox3d bounds_;
};

// A box and a tall cylinder against swept-hull-like hulls (a long low slab,
// a small cube, a tall tilted prism) at random poses near and across them:
// deep inside, straddling, a tall side across a low hull, the hull inside
// the object, touching and apart all answer as FCL alone answers.
TEST(ConvexCollisionModel, DecisiveTestsAnswerAsFclAlone) {
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<TriangleMesh> meshes = {MakeBoxMesh(0.09, 0.175, 0.09), MakeCylinderMesh(0.035, 0.2, 24)};
  std::vector<ConvexHull3> hulls;
  const auto hull_of_box = [](Eigen::Vector3d lo, Eigen::Vector3d hi, double tilt) {
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 8; ++i) {
      Eigen::Vector3d p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
      p.x() += tilt * p.z();
      points.push_back(p);
    }
    return ConvexHullOfPoints(points);
  };
  hulls.push_back(hull_of_box({-0.3, -0.04, 0.02}, {0.3, 0.04, 0.06}, 0.0));  // a long low slab
  hulls.push_back(hull_of_box({-0.01, -0.01, 0.04}, {0.01, 0.01, 0.06}, 0.0));  // small enough to hide inside
  hulls.push_back(hull_of_box({-0.05, -0.05, 0.0}, {0.05, 0.05, 0.4}, 0.5));    // tall and tilted
  {
    std::vector<Eigen::Vector3d> sphere;  // many faces
    for (int i = 0; i < 200; ++i) {
      const double z = 2.0 * unit(generator) - 1.0;
      const double a = 2.0 * M_PI * unit(generator);
      sphere.emplace_back(0.08 * std::sqrt(1 - z * z) * std::cos(a), 0.08 * std::sqrt(1 - z * z) * std::sin(a),
                          0.1 + 0.08 * z);
    }
    hulls.push_back(ConvexHullOfPoints(sphere));
  }
  int agreed_true = 0;
  int agreed_false = 0;
  for (const TriangleMesh& mesh : meshes) {
    const MeshCollisionModel model(mesh);
    for (const ConvexHull3& hull : hulls) {
      const ConvexCollisionModel convex(hull);
      const FclOnly reference(mesh, hull);
      for (int trial = 0; trial < 3000; ++trial) {
        const double scale = trial % 3 == 0 ? 0.02 : 0.3;  // some near the hull's middle
        Eigen::Isometry3d X_WO =
            PoseXYYaw(scale * (2 * unit(generator) - 1), scale * (2 * unit(generator) - 1),
                      -0.1 + 0.25 * unit(generator), 2 * M_PI * unit(generator));
        if (trial % 7 == 0) X_WO.linear() = (Eigen::AngleAxisd(unit(generator), Eigen::Vector3d::UnitX()) *
                                             X_WO.linear()).eval();  // tipped over
        const bool expected = reference.Intersects(model, X_WO);
        ASSERT_EQ(convex.Intersects(model, X_WO), expected) << "trial " << trial;
        (expected ? agreed_true : agreed_false) += 1;
      }
      // Touching: the object resting on top of the hull, face to face.
      const Eigen::AlignedBox3d box = convex.Bounds();
      const Eigen::Isometry3d on_top = Translation(box.center().x(), box.center().y(),
                                                   box.max().z() - model.LocalBounds().min().z());
      EXPECT_EQ(convex.Intersects(model, on_top), reference.Intersects(model, on_top));
    }
  }
  EXPECT_GT(agreed_true, 2000);
  EXPECT_GT(agreed_false, 2000);
}

}  // namespace
}  // namespace motive
