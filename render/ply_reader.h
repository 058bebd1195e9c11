// A strict reader of PLY meshes (the Stanford polygon format; BOP's object
// models are PLY), our own rather than assimp's: assimp's PLY reader spins
// forever on a file whose header does not end, and its readers in general
// are not written for hostile input. This one reads any bytes in time linear
// in their size and memory bounded by it, and refuses whatever it cannot
// read with one line naming the file, the line (ASCII) or byte (binary) and
// the element, and what is wrong.
//
// What it reads:
//   * `format ascii 1.0`, `binary_little_endian 1.0`, `binary_big_endian 1.0`;
//     ASCII lines may end in LF or CRLF;
//   * `comment` and `obj_info` lines anywhere in the header;
//   * any elements, in any order; those other than `vertex` and `face` (edge,
//     material, ...) are skipped, their list properties included;
//   * `vertex`: properties `x`, `y`, `z` of any scalar type (char, uchar,
//     short, ushort, int, uint, float, double, or int8 ... float64); the
//     others (normals, colours, texture coordinates) are skipped;
//   * `face`: the list `vertex_indices` (or `vertex_index`), any integer count
//     and index types; a quad is split into two triangles along the diagonal
//     from its reflex corner (the first corner when it is convex), a larger
//     polygon into a fan from its first corner; faces of one or two vertices
//     (points and lines) make no triangle.
//
// The mesh it returns is the one assimp (aiProcess_Triangulate |
// aiProcess_JoinIdenticalVertices) returned for the same file, as far as
// geometry goes: the vertices that a face refers to, those at the same
// position merged into the first of them, in file order, scaled; the
// triangles in file order. Two differences: vertices at one position are
// merged even when their normals or texture coordinates differ (assimp kept
// them apart), and `double` coordinates keep their precision (assimp rounded
// them to float). ASCII `float` values are read as the nearest float, as the
// binary ones are stored.
//
// What it refuses (each a MeshError, "mesh 'FILE': ..."): a first line other
// than `ply`; a header without `end_header` in its first kMaxPlyHeaderBytes;
// an unknown format, version, keyword or type; a vertex element without x, y
// or z, or a face element without its index list; a list whose count or
// index type is not an integer type; counts that the bytes after the header
// cannot hold (checked before anything is allocated), more than
// kMaxMeshVertices vertices or kMaxMeshTriangles triangles; a value that does not parse or the file ending inside an element; a
// vertex index out of range; a coordinate that is not finite; a mesh without
// triangles. Data after the last declared element is ignored, as assimp did
// (some writers pad binary files): it cannot change what was read.
#pragma once

#include "reasoning/types.h"
#include "render/mesh_error.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace motive {

/// The header, `end_header` line included, must end within this many bytes.
inline constexpr std::size_t kMaxPlyHeaderBytes = 64 * 1024;

/// The most vertices and triangles a mesh may have, of any format (LoadMesh
/// refuses larger ones whoever reads them): 2^24, far more than an object
/// model needs, and few enough that a file crafted to be all polygons or all
/// vertices reads in seconds and a few hundred MiB (a 256-corner polygon
/// makes 254 triangles of 12 bytes from 257 bytes of file).
inline constexpr std::size_t kMaxMeshVertices = std::size_t{1} << 24;
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 24;

/// Whether `bytes` (a file, or its first few bytes) begin with the line
/// `ply`, the PLY magic.
bool LooksLikePly(std::string_view bytes);

/// The mesh in the PLY file whose contents are `bytes`, its coordinates
/// multiplied by `scale` (0.001 for a BOP mesh in millimetres). `file` only
/// names the file in messages. Throws MeshError.
TriangleMesh ParsePly(std::string_view bytes, const std::string& file, double scale);

}  // namespace motive
