// Closed meshes of known shape for the reasoning tests (object frame at the
// shape's centre, metres), and a small planar scene builder.
#pragma once

#include "reasoning/planning.h"

#include <cmath>
#include <deque>
#include <memory>
#include <random>

namespace motive::testing {

/// An axis-aligned box of the given sizes centred at the origin, outward triangles.
inline TriangleMesh MakeBoxMesh(double size_x, double size_y, double size_z) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size_x, (i & 2 ? 0.5 : -0.5) * size_y,
                               (i & 4 ? 0.5 : -0.5) * size_z);
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

/// A closed cylinder along z with `sides` facets, centred at the origin.
inline TriangleMesh MakeCylinderMesh(double radius, double height, int sides = 24) {
  TriangleMesh mesh;
  for (int k = 0; k < 2; ++k) {
    const double z = (k == 0 ? -0.5 : 0.5) * height;
    for (int i = 0; i < sides; ++i) {
      const double angle = 2.0 * M_PI * i / sides;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
    }
  }
  const int bottom_center = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, -0.5 * height);
  const int top_center = bottom_center + 1;
  mesh.vertices.emplace_back(0.0, 0.0, 0.5 * height);
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    mesh.triangles.emplace_back(i, j, sides + j);
    mesh.triangles.emplace_back(i, sides + j, sides + i);
    mesh.triangles.emplace_back(bottom_center, j, i);
    mesh.triangles.emplace_back(top_center, sides + i, sides + j);
  }
  return mesh;
}

inline Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

inline Eigen::Isometry3d PoseXYYaw(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Translation(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

/// An axis-aligned rectangle as a counter-clockwise polygon.
inline Polygon2 Rectangle(double x_min, double y_min, double x_max, double y_max) {
  return {{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}};
}

/// A planning query with the meshes it points to (not copyable: the query
/// holds pointers into `meshes`).
struct OwnedQuery {
  std::deque<TriangleMesh> meshes;
  PlanningQuery query;

  OwnedQuery() = default;
  OwnedQuery(const OwnedQuery&) = delete;
  OwnedQuery& operator=(const OwnedQuery&) = delete;

  const TriangleMesh* Keep(TriangleMesh mesh) {
    meshes.push_back(std::move(mesh));
    return &meshes.back();
  }
};

/// The typical objects of the kitchen: boxes (cracker, sugar), a can.
inline TriangleMesh RandomKitchenObject(std::mt19937_64& generator) {
  switch (std::uniform_int_distribution<int>(0, 2)(generator)) {
    case 0: return MakeBoxMesh(0.06, 0.158, 0.21);
    case 1: return MakeBoxMesh(0.09, 0.175, 0.09);
    default: return MakeCylinderMesh(0.033, 0.1, 24);
  }
}

/// A random planar scene on a 1.2 x 0.8 m table: one moved object resting
/// on the table, a rectangular goal region 0.25-0.6 m across, two obstacles
/// (the first near the straight line from the start to the region). The
/// start does not satisfy the goal; it may be blocked (check with the exact
/// reference).
inline std::unique_ptr<OwnedQuery> RandomPlanarScene(std::mt19937_64& generator) {
  auto owned = std::make_unique<OwnedQuery>();
  PlanningQuery& query = owned->query;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  query.bounds_min = Eigen::Vector2d(0.0, 0.0);
  query.bounds_max = Eigen::Vector2d(1.2, 0.8);
  query.planar = true;
  const auto resting = [&](const TriangleMesh& mesh, double x, double y) {
    return PoseXYYaw(x, y, -mesh.Bounds().min().z(), unit(generator) * M_PI);
  };
  const double width = 0.25 + 0.35 * unit(generator);
  const double depth = 0.25 + 0.35 * unit(generator);
  const double region_x = unit(generator) * (1.2 - width);
  const double region_y = unit(generator) * (0.8 - depth);
  const Polygon2 region = Rectangle(region_x, region_y, region_x + width, region_y + depth);
  query.goal.kind = GoalRegion::Kind::kInsidePolygons;
  query.goal.polygons = {region};
  query.moved_mesh = owned->Keep(RandomKitchenObject(generator));
  Eigen::Vector2d start;
  do {
    start = Eigen::Vector2d(0.05 + 1.1 * unit(generator), 0.05 + 0.7 * unit(generator));
  } while (start.x() >= region_x && start.x() <= region_x + width && start.y() >= region_y &&
           start.y() <= region_y + depth);
  query.X_WO_start = resting(*query.moved_mesh, start.x(), start.y());
  const Eigen::Vector2d region_center(region_x + 0.5 * width, region_y + 0.5 * depth);
  for (int i = 0; i < 2; ++i) {
    const TriangleMesh* mesh = owned->Keep(RandomKitchenObject(generator));
    Eigen::Vector2d at;
    if (i == 0) {
      at = start + (0.35 + 0.3 * unit(generator)) * (region_center - start) +
           Eigen::Vector2d(0.1 * (unit(generator) - 0.5), 0.1 * (unit(generator) - 0.5));
    } else {
      at = Eigen::Vector2d(0.05 + 1.1 * unit(generator), 0.05 + 0.7 * unit(generator));
    }
    query.obstacles.push_back({10 + i, mesh, resting(*mesh, at.x(), at.y())});
  }
  return owned;
}

}  // namespace motive::testing
