// Geometry shared by planning, hulls and collision tests: convex solids
// (e.g. the hull of a swept volume) and meshes placed in the world.
#pragma once

#include "reasoning/types.h"

#include <vector>

namespace motive {

/// How many poses of a trajectory its swept hull is built from, by default
/// (ReasoningParams::swept_hull_max_poses).
inline constexpr int kDefaultSweptHullMaxPoses = 64;

/// A closed convex polyhedron (e.g. Qhull's hull of a swept volume), world frame.
struct ConvexHull3 {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< outward-facing
  bool empty() const { return vertices.empty(); }
};

/// A mesh placed in the world.
struct PlacedMesh {
  int obj_id = 0;
  const TriangleMesh* mesh = nullptr;  ///< not owned; outlives the query
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

}  // namespace motive
