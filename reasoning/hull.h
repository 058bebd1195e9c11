// Convex hulls (Qhull) of an object's geometry swept along a trajectory: the
// volume a later segment needs free (paper, "Motion Reasoning").
#pragma once

#include "reasoning/planning.h"

#include <vector>

namespace motive {

/// The convex hull of `points`. Throws std::invalid_argument when the points
/// span no volume (fewer than 4, or all coplanar).
ConvexHull3 ConvexHullOfPoints(const std::vector<Eigen::Vector3d>& points);

/// The convex hull of `mesh` placed at every pose of `X_WO_along` (at most
/// `max_poses` of them, evenly spaced, first and last always included).
ConvexHull3 SweptHull(const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& X_WO_along,
                      int max_poses = 64);

}  // namespace motive
