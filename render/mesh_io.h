// Reading and writing object meshes with assimp (PLY, OBJ, STL, ... in
// millimetres at the file boundary, BOP convention; metres inside).
#pragma once

#include "reasoning/types.h"

#include <stdexcept>
#include <string>

namespace motive {

struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Loads a triangle mesh, scaling its coordinates by `scale` (0.001 for a
/// BOP mesh in millimetres). Throws MeshError naming the file and what went
/// wrong (missing, unreadable, no triangles, non-finite coordinates).
TriangleMesh LoadMesh(const std::string& path, double scale = 0.001);

/// Writes an ASCII PLY mesh, coordinates multiplied by `scale` (1000 to write
/// millimetres). Throws MeshError when the file cannot be written.
void WritePlyMesh(const std::string& path, const TriangleMesh& mesh, double scale = 1000.0);

}  // namespace motive
