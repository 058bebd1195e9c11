// Intersection tests with FCL between placed object meshes and convex hulls.
// "Intersects" means the solids overlap: one lying wholly inside the other
// counts, not only crossing surfaces. Meshes are treated as the solids their
// (closed) surfaces bound: a mesh inside another is found by a ray-parity
// point-in-mesh test, so an open or self-intersecting mesh may be misjudged
// only in that containment case. Hulls are exact convex solids.
#pragma once

#include "reasoning/geometry_types.h"

#include <memory>

namespace motive {

/// Whether `mesh` at `X_WO` overlaps the convex solid `hull` (world frame).
bool MeshIntersectsHull(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO,
                        const ConvexHull3& hull);

/// Whether two placed meshes overlap.
bool MeshesIntersect(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                     const TriangleMesh& b, const Eigen::Isometry3d& X_WB);

/// A triangle mesh prepared once (FCL OBBRSS hierarchy) for many tests at
/// varying poses. Keeps its own copy of the mesh. Const methods may be called
/// from several threads at once.
class MeshCollisionModel {
 public:
  /// Throws std::invalid_argument for a mesh without triangles.
  explicit MeshCollisionModel(const TriangleMesh& mesh);
  ~MeshCollisionModel();
  MeshCollisionModel(MeshCollisionModel&&) noexcept;
  MeshCollisionModel& operator=(MeshCollisionModel&&) noexcept;

  /// Whether the solids of this mesh at X_WA and `other` at X_WB overlap
  /// (crossing or touching surfaces, or one inside the other).
  bool Intersects(const Eigen::Isometry3d& X_WA, const MeshCollisionModel& other,
                  const Eigen::Isometry3d& X_WB) const;

  /// Only crossing or touching surfaces: cheaper, and enough along a finely
  /// checked motion that started apart (a solid cannot get inside another
  /// without its surface crossing first).
  bool SurfacesIntersect(const Eigen::Isometry3d& X_WA, const MeshCollisionModel& other,
                         const Eigen::Isometry3d& X_WB) const;

  /// Whether the world point lies inside the closed mesh placed at X_WA.
  bool ContainsPoint(const Eigen::Isometry3d& X_WA, const Eigen::Vector3d& p_W) const;

  /// Axis-aligned bounds of the vertices in the mesh's frame.
  const Eigen::AlignedBox3d& LocalBounds() const;
  /// Axis-aligned world bounds of the mesh placed at X_WA (of its local box's corners).
  Eigen::AlignedBox3d WorldBounds(const Eigen::Isometry3d& X_WA) const;

  const TriangleMesh& mesh() const;

 private:
  friend class ConvexCollisionModel;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A convex solid (world frame) prepared once for many tests.
class ConvexCollisionModel {
 public:
  /// Throws std::invalid_argument for an empty hull.
  explicit ConvexCollisionModel(const ConvexHull3& hull);
  ~ConvexCollisionModel();
  ConvexCollisionModel(ConvexCollisionModel&&) noexcept;
  ConvexCollisionModel& operator=(ConvexCollisionModel&&) noexcept;

  /// Whether `mesh` placed at X_WO overlaps this solid (a triangle of the
  /// mesh crossing or inside it, or the solid inside the mesh).
  bool Intersects(const MeshCollisionModel& mesh, const Eigen::Isometry3d& X_WO) const;

  /// Whether the world point lies in the closed solid.
  bool ContainsPoint(const Eigen::Vector3d& p_W, double tolerance = 1e-9) const;

  const Eigen::AlignedBox3d& Bounds() const;
  const ConvexHull3& hull() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The collision model of `mesh` (of `hull`), shared with the earlier
/// callers on this thread that asked for the same vertices and triangles:
/// each thread keeps the last 64 meshes' and 64 hulls' models (planning
/// queries, goal tests and blocking tests build models of the same few
/// objects and swept hulls over and over). Found by content, so a model is
/// always the one a fresh build would give; the caller's pointer keeps it
/// alive after the thread has forgotten it. Throws as the constructors do.
std::shared_ptr<const MeshCollisionModel> SharedMeshModel(const TriangleMesh& mesh);
std::shared_ptr<const ConvexCollisionModel> SharedConvexModel(const ConvexHull3& hull);

}  // namespace motive
