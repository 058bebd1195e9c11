// Closed meshes of known shape for the reasoning tests (object frame at the
// shape's centre, metres), and a small planar scene builder.
#pragma once

#include "reasoning/types.h"

#include <cmath>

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

}  // namespace motive::testing
