// Convex hulls (Qhull) of an object's geometry swept along a trajectory: the
// volume a later segment needs free (paper, "Motion Reasoning"), and the 2-D
// footprints (hulls of x-y projections) of placed meshes and hulls.
#pragma once

#include "reasoning/geometry_types.h"

#include <vector>

namespace motive {

/// The convex hull of `points` (Qhull, triangulated, triangles outward-facing;
/// only the points that are hull vertices are kept). Throws
/// std::invalid_argument when the points span no volume (fewer than 4, or
/// all coplanar) or are not finite.
ConvexHull3 ConvexHullOfPoints(const std::vector<Eigen::Vector3d>& points);

/// The convex hull of `mesh` placed at every pose of `X_WO_along` (at most
/// `max_poses` of them, evenly spaced, first and last always included).
/// Throws std::invalid_argument for an empty mesh or no poses.
ConvexHull3 SweptHull(const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& X_WO_along,
                      int max_poses = kDefaultSweptHullMaxPoses);

/// Volume enclosed by a closed outward-facing triangulated hull, cubic metres.
double HullVolume(const ConvexHull3& hull);

/// Whether `p_W` lies in the closed convex solid `hull` (within `tolerance` metres).
bool HullContainsPoint(const ConvexHull3& hull, const Eigen::Vector3d& p_W, double tolerance = 1e-9);

/// The footprint of `mesh` at `X_WO`: the convex hull of its vertices'
/// world x-y projection, counter-clockwise.
Polygon2 FootprintOfMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO);

/// The footprint of a hull: the convex hull of its vertices' x-y projection.
Polygon2 FootprintOfHull(const ConvexHull3& hull);

}  // namespace motive
