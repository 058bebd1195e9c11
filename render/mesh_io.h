// Reading and writing object meshes (PLY, OBJ, STL, ... in millimetres at
// the file boundary, BOP convention; metres inside).
//
// A mesh file comes with a dataset, so it may hold anything. PLY files (BOP's
// format) are read by our own strict reader (render/ply_reader.h). Every
// other format is read by assimp, whose readers are not written for hostile
// input: one spins forever on a PLY whose header does not end, others
// allocate what a corrupt count asks for or crash. So assimp runs in a child
// process (fork) with a wall-clock limit and a memory limit; the parent kills
// it when the time is up, checks what it sends back, and turns a timeout, a
// crash or anything malformed into a MeshError. Whatever a mesh file holds,
// LoadMesh returns or throws within about the time limit.
#pragma once

#include "reasoning/types.h"
#include "render/mesh_error.h"

#include <cstdint>
#include <string>

namespace motive {

/// How long assimp may take to read one mesh file (wall clock). Real meshes
/// take well under a second; the limit only ends reads that never would.
inline constexpr double kAssimpTimeLimitSeconds = 20.0;

/// How much memory assimp may allocate reading one mesh file, beyond what the
/// process already has mapped (RLIMIT_AS of the child process; not applied
/// in a build with AddressSanitizer, which reserves terabytes of shadow
/// address space).
inline constexpr std::uint64_t kAssimpMemoryLimitBytes = std::uint64_t{4} << 30;

/// The largest mesh file LoadMesh reads, of any format: 256 MiB. BOP's object
/// models are a few MiB; the cap keeps a mistaken or hostile file from taking
/// all memory (the PLY reader holds the file and needs a small multiple of
/// its size besides, about 3 times for a binary mesh with normals; the
/// vertex and triangle caps of render/ply_reader.h bound a crafted one).
inline constexpr std::uint64_t kMaxMeshFileBytes = std::uint64_t{256} << 20;

/// Limits of one assimp read in its child process.
struct MeshLoadLimits {
  double seconds = kAssimpTimeLimitSeconds;
  std::uint64_t memory_bytes = kAssimpMemoryLimitBytes;  ///< 0: no limit
};

/// Whether LoadMeshWithAssimp applies MeshLoadLimits::memory_bytes: not in a
/// build with AddressSanitizer (or ThreadSanitizer, MemorySanitizer).
bool AssimpMemoryLimitApplies();

/// Loads a triangle mesh, scaling its coordinates by `scale` (0.001 for a
/// BOP mesh in millimetres): a PLY file (named .ply, or whose first line is
/// `ply`) with ParsePly, any other with LoadMeshWithAssimp and the default
/// limits. Throws MeshError naming the file and what went wrong (missing, not
/// a regular file, larger than kMaxMeshFileBytes, unreadable, no triangles,
/// more than kMaxMeshVertices vertices or kMaxMeshTriangles triangles
/// (render/ply_reader.h),
/// non-finite coordinates, assimp out of time or memory or crashed).
TriangleMesh LoadMesh(const std::string& path, double scale = 0.001);

/// Loads a mesh with assimp (aiProcess_Triangulate |
/// aiProcess_JoinIdenticalVertices; every node's meshes in the root's frame)
/// in a child process under `limits`, whatever the file's format. LoadMesh
/// uses it for the formats other than PLY; it is public so that tests can run
/// any file, a PLY included, through the sandbox. Throws MeshError, e.g.
/// "mesh 'F': assimp did not finish reading it within 20 s" or "mesh 'F':
/// assimp crashed reading it (signal 11)".
///
/// It forks without exec: call it while no other thread of the process holds
/// a lock the child could need (glibc's malloc stays usable in the child).
TriangleMesh LoadMeshWithAssimp(const std::string& path, double scale, const MeshLoadLimits& limits = {});

/// Writes an ASCII PLY mesh, coordinates multiplied by `scale` (1000 to write
/// millimetres). Throws MeshError when the file cannot be written.
void WritePlyMesh(const std::string& path, const TriangleMesh& mesh, double scale = 1000.0);

/// The text WritePlyMesh writes. Throws MeshError (naming `name`) when a
/// triangle refers to a vertex the mesh does not have.
std::string PlyMeshText(const TriangleMesh& mesh, double scale = 1000.0, const std::string& name = "mesh");

}  // namespace motive
