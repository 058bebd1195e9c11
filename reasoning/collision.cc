#include "reasoning/collision.h"

#include "reasoning/hull.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace motive {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> BuildBvh(const TriangleMesh& mesh) {
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                           static_cast<size_t>(t[2]));
  }
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, triangles);
  bvh->endModel();
  return bvh;
}

// A direction no mesh in practice has an edge or face aligned with, so a ray
// along it crosses triangles at interior points and its parity is reliable.
const Eigen::Vector3d kParityRayDirection = Eigen::Vector3d(0.2718281, 0.3141592, 0.9093415).normalized();

// Möller–Trumbore: whether the ray from `origin` along `direction` crosses
// the triangle at a positive distance.
bool RayCrossesTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d p = direction.cross(ac);
  const double determinant = ab.dot(p);
  if (std::abs(determinant) < 1e-300) return false;
  const double inverse = 1.0 / determinant;
  const Eigen::Vector3d to_origin = origin - a;
  const double u = to_origin.dot(p) * inverse;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = to_origin.cross(ab);
  const double v = direction.dot(q) * inverse;
  if (v < 0.0 || u + v > 1.0) return false;
  return ac.dot(q) * inverse > 0.0;
}

bool BoxesOverlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return !a.isEmpty() && !b.isEmpty() && a.intersects(b);
}

}  // namespace

struct MeshCollisionModel::Impl {
  TriangleMesh mesh;
  std::shared_ptr<Bvh> bvh;
  Eigen::AlignedBox3d local_bounds;
  /// Each edge of the triangles once (vertex indices), made on first use.
  std::once_flag edges_made;
  std::vector<std::pair<int, int>> edges;

  const std::vector<std::pair<int, int>>& Edges() {
    std::call_once(edges_made, [this] {
      for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
      }
      std::sort(edges.begin(), edges.end());
      edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    });
    return edges;
  }
};

MeshCollisionModel::MeshCollisionModel(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.empty()) throw std::invalid_argument("MeshCollisionModel: the mesh has no triangles");
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<size_t>(t[k]) >= mesh.vertices.size()) {
        throw std::invalid_argument("MeshCollisionModel: a triangle indexes a missing vertex");
      }
    }
  }
  impl_->mesh = mesh;
  impl_->bvh = BuildBvh(mesh);
  impl_->local_bounds = mesh.Bounds();
}

MeshCollisionModel::~MeshCollisionModel() = default;
MeshCollisionModel::MeshCollisionModel(MeshCollisionModel&&) noexcept = default;
MeshCollisionModel& MeshCollisionModel::operator=(MeshCollisionModel&&) noexcept = default;

const TriangleMesh& MeshCollisionModel::mesh() const { return impl_->mesh; }
const Eigen::AlignedBox3d& MeshCollisionModel::LocalBounds() const { return impl_->local_bounds; }

Eigen::AlignedBox3d MeshCollisionModel::WorldBounds(const Eigen::Isometry3d& X_WA) const {
  // The extent of a rotated box along each world axis is |R| times its half sizes.
  const Eigen::Vector3d center = X_WA * impl_->local_bounds.center();
  const Eigen::Vector3d half = X_WA.linear().cwiseAbs() * (0.5 * impl_->local_bounds.sizes());
  return Eigen::AlignedBox3d(center - half, center + half);
}

bool MeshCollisionModel::SurfacesIntersect(const Eigen::Isometry3d& X_WA, const MeshCollisionModel& other,
                                           const Eigen::Isometry3d& X_WB) const {
  if (!BoxesOverlap(WorldBounds(X_WA), other.WorldBounds(X_WB))) return false;
  fcl::CollisionRequestd request;  // one contact is enough to answer yes
  fcl::CollisionResultd result;
  return fcl::collide(impl_->bvh.get(), X_WA, other.impl_->bvh.get(), X_WB, request, result) > 0;
}

bool MeshCollisionModel::ContainsPoint(const Eigen::Isometry3d& X_WA, const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_A = X_WA.inverse() * p_W;
  if (!impl_->local_bounds.contains(p_A)) return false;
  const auto& vertices = impl_->mesh.vertices;
  int crossings = 0;
  for (const auto& t : impl_->mesh.triangles) {
    if (RayCrossesTriangle(p_A, kParityRayDirection, vertices[t[0]], vertices[t[1]], vertices[t[2]])) {
      ++crossings;
    }
  }
  return crossings % 2 == 1;
}

bool MeshCollisionModel::Intersects(const Eigen::Isometry3d& X_WA, const MeshCollisionModel& other,
                                    const Eigen::Isometry3d& X_WB) const {
  if (!BoxesOverlap(WorldBounds(X_WA), other.WorldBounds(X_WB))) return false;
  if (SurfacesIntersect(X_WA, other, X_WB)) return true;
  // Surfaces apart: the solids overlap only if one lies wholly inside the
  // other, and then any vertex of it does.
  return other.ContainsPoint(X_WB, X_WA * impl_->mesh.vertices.front()) ||
         ContainsPoint(X_WA, X_WB * other.impl_->mesh.vertices.front());
}

namespace {

// Depth (metres) beyond which Intersects answers without FCL: a mesh whose
// box lies this far outside one face plane of the hull cannot touch it, and
// one with a vertex this far inside every face plane overlaps it. Some
// hundred times FCL's own GJK tolerance (1e-6), far below any gap in a table
// scene; nearer than this FCL decides, as before.
constexpr double kDecisiveDepth = 1e-4;

}  // namespace

struct ConvexCollisionModel::Impl {
  ConvexHull3 hull;
  std::shared_ptr<fcl::Convexd> convex;
  Eigen::AlignedBox3d bounds;
  /// The faces' planes, unit normal·x = offset, outward, made on the first
  /// Intersects (many models are asked once or never); planes_ok when the
  /// hull bounds a solid with every face turned away from its centre. (A
  /// ConvexHull3 is convex by contract, as FCL's Convex assumes too.)
  std::once_flag planes_made;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  bool planes_ok = false;

  void MakePlanes() {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& v : hull.vertices) centre += v;
    centre /= static_cast<double>(hull.vertices.size());
    planes_ok = true;
    for (const auto& t : hull.triangles) {
      const Eigen::Vector3d& a = hull.vertices[t[0]];
      const Eigen::Vector3d normal = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
      const double norm = normal.norm();
      if (!(norm > 1e-12)) continue;  // a sliver: the other faces bound the solid
      normals.push_back(normal / norm);
      offsets.push_back(normals.back().dot(a));
      if (!(normals.back().dot(centre) - offsets.back() < -kDecisiveDepth)) planes_ok = false;
    }
    if (normals.size() < 4) planes_ok = false;
  }
};


ConvexCollisionModel::ConvexCollisionModel(const ConvexHull3& hull) : impl_(std::make_unique<Impl>()) {
  if (hull.empty() || hull.triangles.empty()) {
    throw std::invalid_argument("ConvexCollisionModel: the hull is empty");
  }
  impl_->hull = hull;
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.size());
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  impl_->convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
  for (const auto& v : hull.vertices) impl_->bounds.extend(v);
}

ConvexCollisionModel::~ConvexCollisionModel() = default;
ConvexCollisionModel::ConvexCollisionModel(ConvexCollisionModel&&) noexcept = default;
ConvexCollisionModel& ConvexCollisionModel::operator=(ConvexCollisionModel&&) noexcept = default;

const Eigen::AlignedBox3d& ConvexCollisionModel::Bounds() const { return impl_->bounds; }
const ConvexHull3& ConvexCollisionModel::hull() const { return impl_->hull; }

bool ConvexCollisionModel::ContainsPoint(const Eigen::Vector3d& p_W, double tolerance) const {
  return HullContainsPoint(impl_->hull, p_W, tolerance);
}

bool ConvexCollisionModel::Intersects(const MeshCollisionModel& mesh, const Eigen::Isometry3d& X_WO) const {
  if (!BoxesOverlap(impl_->bounds, mesh.WorldBounds(X_WO))) return false;
  std::call_once(impl_->planes_made, [this] { impl_->MakePlanes(); });
  if (impl_->planes_ok) {
    // Clear answers without FCL (building its bounding volume of the hull at
    // the mesh's pose is most of a call's cost). Apart: the mesh's box, at
    // its pose, lies wholly beyond a face plane; then no triangle touches the
    // solid, and FCL's answer would be the containment test below.
    const Eigen::AlignedBox3d& local = mesh.LocalBounds();
    const Eigen::Vector3d center = X_WO * local.center();
    const Eigen::Vector3d half = 0.5 * local.sizes();
    for (size_t f = 0; f < impl_->normals.size(); ++f) {
      const Eigen::Vector3d& n = impl_->normals[f];
      const double reach = (X_WO.linear().transpose() * n).cwiseAbs().dot(half);
      if (n.dot(center) - reach - impl_->offsets[f] > kDecisiveDepth) {
        return mesh.ContainsPoint(X_WO, impl_->hull.vertices.front());
      }
    }
    // Overlapping: a vertex of the mesh lies deep inside the solid (so does
    // a corner of its triangles, which FCL's triangle tests find), or an edge
    // of the mesh runs deep through it (a tall object's side across a low
    // hull).
    const auto& vertices = mesh.mesh().vertices;
    thread_local std::vector<Eigen::Vector3d> world_vertices;
    world_vertices.resize(vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i) {
      const Eigen::Vector3d p = X_WO * vertices[i];
      world_vertices[i] = p;
      bool inside = true;
      for (size_t f = 0; f < impl_->normals.size() && inside; ++f) {
        inside = impl_->normals[f].dot(p) - impl_->offsets[f] < -kDecisiveDepth;
      }
      if (inside) return true;
    }
    for (const auto& [i, j] : mesh.impl_->Edges()) {
      const Eigen::Vector3d& p = world_vertices[i];
      const Eigen::Vector3d d = world_vertices[j] - p;
      double low = 0.0;
      double high = 1.0;
      for (size_t f = 0; f < impl_->normals.size() && low <= high; ++f) {
        // Deep inside this face's plane: normal·(p + t d) − offset <= −depth.
        const double at_p = impl_->normals[f].dot(p) - impl_->offsets[f] + kDecisiveDepth;
        const double rate = impl_->normals[f].dot(d);
        if (rate == 0.0) {
          if (at_p > 0.0) high = -1.0;
        } else if (rate > 0.0) {
          high = std::min(high, -at_p / rate);
        } else {
          low = std::max(low, -at_p / rate);
        }
      }
      // A point strictly within the interval, clear of the rounding at its ends.
      if (high - low > 1e-9) return true;
    }
  }
  // FCL tests each triangle against the convex solid, so a mesh lying wholly
  // inside the hull is found too.
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  if (fcl::collide(mesh.impl_->bvh.get(), X_WO, impl_->convex.get(), Eigen::Isometry3d::Identity(),
                   request, result) > 0) {
    return true;
  }
  return mesh.ContainsPoint(X_WO, impl_->hull.vertices.front());
}

namespace {

/// The collision models of the last few meshes or hulls one thread asked
/// about, found by content: a model is reused only for the same vertices
/// and triangles, so that its answers are a fresh model's.
template <class Model, class Geometry>
class RecentModels {
 public:
  std::shared_ptr<const Model> Get(const Geometry& geometry) {
    for (const auto& entry : entries_)
      if (entry && Same(Content(*entry), geometry)) return entry;
    std::shared_ptr<const Model> model = std::make_shared<Model>(geometry);
    entries_[next_] = model;
    next_ = (next_ + 1) % entries_.size();
    return model;
  }

 private:
  static const Geometry& Content(const MeshCollisionModel& model) { return model.mesh(); }
  static const Geometry& Content(const ConvexCollisionModel& model) { return model.hull(); }
  static bool Same(const Geometry& a, const Geometry& b) {
    return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
           a.vertices == b.vertices && a.triangles == b.triangles;
  }
  std::array<std::shared_ptr<const Model>, 64> entries_;
  size_t next_ = 0;
};

}  // namespace

std::shared_ptr<const MeshCollisionModel> SharedMeshModel(const TriangleMesh& mesh) {
  thread_local RecentModels<MeshCollisionModel, TriangleMesh> meshes;
  return meshes.Get(mesh);
}

std::shared_ptr<const ConvexCollisionModel> SharedConvexModel(const ConvexHull3& hull) {
  thread_local RecentModels<ConvexCollisionModel, ConvexHull3> hulls;
  return hulls.Get(hull);
}

bool MeshIntersectsHull(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO, const ConvexHull3& hull) {
  // Callers ask about a few meshes and hulls at many poses (AssessUncertainty shifts the object in four
  // directions against every later swept hull, FindBlocking tries each later hull): building the BVH and
  // FCL's convex (with its topology check) was a third of `reason`'s time. The models are shared per thread.
  const std::shared_ptr<const MeshCollisionModel> mesh_model = SharedMeshModel(mesh);
  return SharedConvexModel(hull)->Intersects(*mesh_model, X_WO);
}

bool MeshesIntersect(const TriangleMesh& a, const Eigen::Isometry3d& X_WA, const TriangleMesh& b,
                     const Eigen::Isometry3d& X_WB) {
  return MeshCollisionModel(a).Intersects(X_WA, MeshCollisionModel(b), X_WB);
}

}  // namespace motive
