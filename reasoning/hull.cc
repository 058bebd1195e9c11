#include "reasoning/hull.h"

#include "reasoning/polygon2.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace motive {
namespace {

std::vector<Eigen::Vector3d> HullVerticesOrAll(const TriangleMesh& mesh) {
  try {
    return ConvexHullOfPoints(mesh.vertices).vertices;
  } catch (const std::invalid_argument&) {
    return mesh.vertices;  // a flat mesh: every vertex may become a hull vertex once swept
  }
}

}  // namespace

ConvexHull3 ConvexHullOfPoints(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) {
    throw std::invalid_argument("ConvexHullOfPoints: " + std::to_string(points.size()) +
                                " points span no volume (need at least 4 not coplanar)");
  }
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("ConvexHullOfPoints: a point is not finite");
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }

  orgQhull::Qhull qhull;
  std::ostringstream qhull_messages;  // Qhull would otherwise write to stderr/stdout
  qhull.setErrorStream(&qhull_messages);
  qhull.setOutputStream(&qhull_messages);
  try {
    qhull.runQhull("", 3, static_cast<int>(points.size()), coordinates.data(), "Qt");
  } catch (const orgQhull::QhullError& error) {
    throw std::invalid_argument(std::string("ConvexHullOfPoints: the points span no volume (") +
                                error.what() + ")");
  }
  if (qhull.qhullStatus() != 0) {
    throw std::invalid_argument("ConvexHullOfPoints: Qhull failed: " + qhull.qhullMessage());
  }

  ConvexHull3 hull;
  std::unordered_map<int, int> hull_index_of_point;
  auto index_of = [&](const orgQhull::QhullVertex& vertex) {
    const int point_id = vertex.point().id();
    auto [it, inserted] = hull_index_of_point.emplace(point_id, static_cast<int>(hull.vertices.size()));
    if (inserted) hull.vertices.push_back(points[static_cast<size_t>(point_id)]);
    return it->second;
  };
  for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
    if (!facet.isGood()) continue;
    const orgQhull::QhullVertexSet facet_vertices = facet.vertices();
    if (facet_vertices.size() != 3) continue;  // "Qt" triangulates every facet
    Eigen::Vector3i triangle(index_of(facet_vertices[0]), index_of(facet_vertices[1]),
                             index_of(facet_vertices[2]));
    const orgQhull::QhullHyperplane plane = facet.hyperplane();
    const Eigen::Vector3d outward(plane.coordinates()[0], plane.coordinates()[1], plane.coordinates()[2]);
    const Eigen::Vector3d& a = hull.vertices[triangle[0]];
    const Eigen::Vector3d& b = hull.vertices[triangle[1]];
    const Eigen::Vector3d& c = hull.vertices[triangle[2]];
    if ((b - a).cross(c - a).dot(outward) < 0.0) std::swap(triangle[1], triangle[2]);
    hull.triangles.push_back(triangle);
  }
  if (hull.triangles.size() < 4) {
    throw std::invalid_argument("ConvexHullOfPoints: the points span no volume");
  }
  return hull;
}

ConvexHull3 SweptHull(const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& X_WO_along,
                      int max_poses) {
  if (mesh.vertices.empty()) throw std::invalid_argument("SweptHull: the mesh has no vertices");
  if (X_WO_along.empty()) throw std::invalid_argument("SweptHull: no poses");
  // Only the mesh's own hull vertices can become vertices of the swept hull.
  const std::vector<Eigen::Vector3d> local_points = HullVerticesOrAll(mesh);

  const size_t num_poses = X_WO_along.size();
  const size_t num_used =
      std::min(num_poses, static_cast<size_t>(std::max(2, max_poses)));
  std::vector<size_t> pose_indices;
  if (num_used == num_poses) {
    for (size_t i = 0; i < num_poses; ++i) pose_indices.push_back(i);
  } else {
    for (size_t i = 0; i < num_used; ++i) {
      pose_indices.push_back(static_cast<size_t>(
          std::llround(static_cast<double>(i) * static_cast<double>(num_poses - 1) /
                       static_cast<double>(num_used - 1))));
    }
  }

  std::vector<Eigen::Vector3d> world_points;
  world_points.reserve(pose_indices.size() * local_points.size());
  for (size_t index : pose_indices) {
    for (const auto& p_O : local_points) world_points.push_back(X_WO_along[index] * p_O);
  }
  return ConvexHullOfPoints(world_points);
}

double HullVolume(const ConvexHull3& hull) {
  double six_volume = 0.0;  // sum of signed tetrahedra with the origin
  for (const auto& t : hull.triangles) {
    six_volume += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

bool HullContainsPoint(const ConvexHull3& hull, const Eigen::Vector3d& p_W, double tolerance) {
  if (hull.triangles.empty()) return false;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d normal = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    const double norm = normal.norm();
    if (norm <= 0.0) continue;  // a degenerate sliver constrains nothing
    if (normal.dot(p_W - a) / norm > tolerance) return false;
  }
  return true;
}

Polygon2 FootprintOfMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO) {
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(mesh.vertices.size());
  for (const auto& p_O : mesh.vertices) projected.push_back((X_WO * p_O).head<2>());
  return planar::ConvexHull(std::move(projected));
}

Polygon2 FootprintOfHull(const ConvexHull3& hull) {
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(hull.vertices.size());
  for (const auto& p : hull.vertices) projected.push_back(p.head<2>());
  return planar::ConvexHull(std::move(projected));
}

}  // namespace motive
