#include "render/mesh_io.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace motive {
namespace {

[[noreturn]] void ThrowMeshError(const std::string& path, const std::string& what) {
  throw MeshError("mesh '" + path + "': " + what);
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

// Appends every mesh referenced by `node` and its children, in the frame of
// the scene root, so multi-part files (OBJ groups, glTF nodes) come out as one
// object-frame mesh.
void AppendNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_RootParent,
                double scale, TriangleMesh& out) {
  const Eigen::Matrix4d X_RootNode = X_RootParent * ToEigen(node.mTransformation);
  for (unsigned int k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int first_vertex = static_cast<int>(out.vertices.size());
    for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector4d p_Root = X_RootNode * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      out.vertices.push_back(scale * p_Root.head<3>());
    }
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      // Points and lines survive triangulation; they have no surface.
      if (face.mNumIndices != 3) continue;
      out.triangles.emplace_back(first_vertex + static_cast<int>(face.mIndices[0]),
                                 first_vertex + static_cast<int>(face.mIndices[1]),
                                 first_vertex + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned int c = 0; c < node.mNumChildren; ++c)
    AppendNode(scene, *node.mChildren[c], X_RootNode, scale, out);
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, double scale) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) ThrowMeshError(path, "no such file");
  if (std::filesystem::is_directory(path, error)) ThrowMeshError(path, "is a directory, not a mesh file");
  if (!std::isfinite(scale) || scale <= 0.0)
    ThrowMeshError(path, "scale must be a positive finite number");

  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    const std::string reason = importer.GetErrorString();
    ThrowMeshError(path, "assimp cannot read it: " + (reason.empty() ? std::string("incomplete scene") : reason));
  }

  TriangleMesh mesh;
  AppendNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), scale, mesh);
  if (mesh.triangles.empty()) ThrowMeshError(path, "contains no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream message;
      message << "vertex " << i << " has a non-finite coordinate (" << mesh.vertices[i].transpose()
              << ")";
      ThrowMeshError(path, message.str());
    }
  }
  return mesh;
}

void WritePlyMesh(const std::string& path, const TriangleMesh& mesh, double scale) {
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= num_vertices)
        ThrowMeshError(path, "cannot write: a triangle refers to vertex " + std::to_string(t[k]) +
                                 " of " + std::to_string(num_vertices));

  std::ofstream file(path);
  if (!file) ThrowMeshError(path, "cannot open for writing");
  file << "ply\nformat ascii 1.0\ncomment written by motive\n"
       << "element vertex " << mesh.vertices.size() << "\n"
       << "property float x\nproperty float y\nproperty float z\n"
       << "element face " << mesh.triangles.size() << "\n"
       << "property list uchar int vertex_indices\nend_header\n";
  // Enough digits that a float reader gets the nearest float back.
  file << std::setprecision(std::numeric_limits<float>::max_digits10);
  for (const auto& v : mesh.vertices)
    file << scale * v.x() << ' ' << scale * v.y() << ' ' << scale * v.z() << '\n';
  for (const auto& t : mesh.triangles) file << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  file.flush();
  if (!file) ThrowMeshError(path, "write failed");
}

}  // namespace motive
