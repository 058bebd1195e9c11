// What the render tests build their scenes of: box meshes and cameras
// looking at a point.
#pragma once

#include "reasoning/types.h"

#include <Eigen/Geometry>

namespace motive::test {

/// A box of `size` centred on the origin in x and y, in z from
/// `z_bottom`·size.z() up (−0.5: centred; 0: standing on its bottom face,
/// as the kitchen's objects); 12 triangles.
inline TriangleMesh BoxMesh(const Eigen::Vector3d& size, double z_bottom) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                               (z_bottom + (i & 4 ? 1.0 : 0.0)) * size.z());
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

/// An OpenCV camera with intrinsics `K` at `eye` looking at `target`, world z up.
inline CameraFrame LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Matrix3d& K) {
  const Eigen::Vector3d z_C = (target - eye).normalized();
  const Eigen::Vector3d x_C = z_C.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y_C = z_C.cross(x_C);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x_C, y_C, z_C;
  X_WC.translation() = eye;
  CameraFrame camera;
  camera.K = K;
  camera.X_CW = X_WC.inverse();
  return camera;
}

}  // namespace motive::test
