// Intersection tests with FCL between placed object meshes and convex hulls.
// "Intersects" means the solids overlap: one lying wholly inside the other
// counts, not only crossing surfaces.
#pragma once

#include "reasoning/planning.h"

namespace motive {

/// Whether `mesh` at `X_WO` overlaps the convex solid `hull` (world frame).
bool MeshIntersectsHull(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO,
                        const ConvexHull3& hull);

/// Whether two placed meshes overlap.
bool MeshesIntersect(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                     const TriangleMesh& b, const Eigen::Isometry3d& X_WB);

}  // namespace motive
