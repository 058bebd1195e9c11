// PLY meshes (ParsePly, the reader of every .ply an import loads): any bytes
// are read or refused with a MeshError, nothing else (no crash, no other
// exception, no sanitizer report, no leak, no hang), and what is read is a
// mesh: at least one triangle, every corner a vertex, every vertex finite.
#include "render/ply_reader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  motive::TriangleMesh mesh;
  try {
    mesh = motive::ParsePly(bytes, "models/obj_000001.ply", 0.001);
  } catch (const motive::MeshError&) {
    return 0;
  }
  if (mesh.triangles.empty() || mesh.vertices.size() > motive::kMaxMeshVertices) std::abort();
  for (const auto& vertex : mesh.vertices)
    if (!vertex.allFinite()) std::abort();
  for (const auto& triangle : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (triangle[k] < 0 || static_cast<std::size_t>(triangle[k]) >= mesh.vertices.size()) std::abort();
  return 0;
}
