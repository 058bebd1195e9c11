#include "samples/procedural_meshes.h"

#include "reasoning/numeric.h"

#include <cmath>
#include <stdexcept>

namespace motive {
namespace {

struct Ring {
  double z = 0.0;
  std::vector<Eigen::Vector2d> points;  // counter-clockwise seen from above
};

// A rounded rectangle with `arc_segments` segments per corner. The corner
// radius must stay below both half sides so that no two points coincide (the
// side strips would get zero-area triangles).
std::vector<Eigen::Vector2d> RoundedRectangle(double half_x, double half_y, double corner_radius,
                                              int arc_segments) {
  if (!(corner_radius > 0.0) || corner_radius >= std::min(half_x, half_y))
    throw std::invalid_argument("RoundedRectangle: the corner radius must lie in (0, half the smaller side)");
  const Eigen::Vector2d centres[4] = {{half_x - corner_radius, half_y - corner_radius},
                                      {-(half_x - corner_radius), half_y - corner_radius},
                                      {-(half_x - corner_radius), -(half_y - corner_radius)},
                                      {half_x - corner_radius, -(half_y - corner_radius)}};
  std::vector<Eigen::Vector2d> points;
  for (int corner = 0; corner < 4; ++corner) {
    for (int i = 0; i <= arc_segments; ++i) {
      const double angle = kPi / 2.0 * (corner + static_cast<double>(i) / arc_segments);
      points.push_back(centres[corner] + corner_radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    }
  }
  return points;
}

std::vector<Eigen::Vector2d> Rectangle(double half_x, double half_y) {
  return {{half_x, half_y}, {-half_x, half_y}, {-half_x, -half_y}, {half_x, -half_y}};
}

std::vector<Eigen::Vector2d> Circle(double radius, int segments) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * kPi * i / segments;
    points.push_back(radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  return points;
}

// Stacks convex rings of equal point counts into a closed solid: side strips
// between consecutive rings and a fan on the bottom and top rings.
TriangleMesh Loft(const std::vector<Ring>& rings) {
  if (rings.size() < 2) throw std::invalid_argument("Loft: needs at least two rings");
  const int n = static_cast<int>(rings.front().points.size());
  TriangleMesh mesh;
  for (const Ring& ring : rings) {
    if (static_cast<int>(ring.points.size()) != n) throw std::invalid_argument("Loft: rings differ in size");
    for (const auto& p : ring.points) mesh.vertices.emplace_back(p.x(), p.y(), ring.z);
  }
  const int bottom_centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, rings.front().z);
  const int top_centre = bottom_centre + 1;
  mesh.vertices.emplace_back(0.0, 0.0, rings.back().z);

  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    const int lower = static_cast<int>(r) * n;
    const int upper = lower + n;
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      mesh.triangles.emplace_back(lower + i, lower + j, upper + j);
      mesh.triangles.emplace_back(lower + i, upper + j, upper + i);
    }
  }
  const int top = static_cast<int>(rings.size() - 1) * n;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(bottom_centre, j, i);
    mesh.triangles.emplace_back(top_centre, top + i, top + j);
  }
  return mesh;
}

}  // namespace

TriangleMesh MakeBoxMesh(double size_x, double size_y, double size_z) {
  const auto footprint = Rectangle(size_x / 2.0, size_y / 2.0);
  return Loft({{0.0, footprint}, {size_z, footprint}});
}

TriangleMesh MakeRoundedBoxMesh(double size_x, double size_y, double size_z, double corner_radius) {
  const auto footprint = RoundedRectangle(size_x / 2.0, size_y / 2.0, corner_radius, 4);
  return Loft({{0.0, footprint}, {size_z, footprint}});
}

TriangleMesh MakeCylinderMesh(double radius, double height, int segments) {
  const auto footprint = Circle(radius, segments);
  return Loft({{0.0, footprint}, {height, footprint}});
}

TriangleMesh MakeFrustumMesh(double bottom_radius, double top_radius, double height, int segments) {
  return Loft({{0.0, Circle(bottom_radius, segments)}, {height, Circle(top_radius, segments)}});
}

TriangleMesh MakeBottleMesh(double size_x, double size_y, double height, double shoulder_height,
                            double neck_radius) {
  const int arc = 4;
  const double body_radius = 0.35 * std::min(size_x, size_y);
  const auto body = RoundedRectangle(size_x / 2.0, size_y / 2.0, body_radius, arc);
  // The shoulder keeps a little straight side so that its corners stay
  // distinct points; the neck is then nearly round.
  const auto shoulder = RoundedRectangle(0.55 * size_x / 2.0, 0.5 * size_y / 2.0,
                                         0.9 * std::min(0.55 * size_x, 0.5 * size_y) / 2.0, arc);
  const auto neck = RoundedRectangle(neck_radius * 1.1, neck_radius * 1.1, neck_radius, arc);
  const double neck_start = shoulder_height + 0.6 * (height - shoulder_height);
  return Loft({{0.0, body},
               {shoulder_height, body},
               {shoulder_height + 0.35 * (height - shoulder_height), shoulder},
               {neck_start, neck},
               {height, neck}});
}

TriangleMesh MakeKitchenObjectMesh(const std::string& object_name) {
  if (object_name == "cracker_box") return MakeBoxMesh(0.060, 0.158, 0.210);
  if (object_name == "sugar_box") return MakeBoxMesh(0.038, 0.089, 0.175);
  if (object_name == "tomato_soup_can") return MakeCylinderMesh(0.033, 0.101);
  if (object_name == "mustard_bottle") return MakeBottleMesh(0.058, 0.095, 0.190, 0.135, 0.012);
  if (object_name == "potted_meat_can") return MakeRoundedBoxMesh(0.050, 0.097, 0.082, 0.012);
  if (object_name == "bowl") return MakeFrustumMesh(0.045, 0.0795, 0.053);
  throw std::invalid_argument("MakeKitchenObjectMesh: no mesh for object '" + object_name + "'");
}

ObjectSymmetries KitchenObjectSymmetries(const std::string& object_name) {
  MakeKitchenObjectMesh(object_name);  // the same names, the same error
  ObjectSymmetries symmetries;
  // Circle() rings centred on the z axis, as MakeCylinderMesh and MakeFrustumMesh build them.
  if (object_name == "tomato_soup_can" || object_name == "bowl")
    symmetries.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  return symmetries;
}

}  // namespace motive
