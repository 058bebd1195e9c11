// The mesh file of the hostile-mesh issue: a PLY whose first lines are valid
// and whose header never ends, on which assimp's PLY reader spins forever.
// The same bytes are the seed tests/fuzz/corpus/mesh_ply/hanging_header.ply.
#pragma once

#include <random>
#include <string>

namespace motive::testing {

/// "ply\nformat ascii 1.0\nelement vertex 3\n" and then 512 bytes: the low
/// byte of each of the first 512 outputs of std::mt19937 seeded with 1.
inline std::string HangingPlyBytes() {
  std::string bytes = "ply\nformat ascii 1.0\nelement vertex 3\n";
  std::mt19937 generator(1);
  for (int i = 0; i < 512; ++i) bytes += static_cast<char>(generator() & 0xff);
  return bytes;
}

}  // namespace motive::testing
