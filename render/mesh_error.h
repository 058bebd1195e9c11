// The one error of the mesh readers (render/mesh_io.h, render/ply_reader.h):
// a MeshError's message is one line, "mesh 'FILE': what is wrong".
#pragma once

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace motive {

struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws MeshError("mesh 'FILE': WHAT").
[[noreturn]] inline void ThrowMeshError(const std::string& file, const std::string& what) {
  throw MeshError("mesh '" + file + "': " + what);
}

/// `text` fit for a one-line message: bytes outside printable ASCII are
/// written \xNN, and it is cut after `max_chars` characters ("..." added).
/// For quoting what a file contains, which may be anything.
inline std::string PrintableExcerpt(std::string_view text, std::size_t max_chars = 40) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == max_chars) {
      out += "...";
      break;
    }
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte < 0x7f) {
      out += static_cast<char>(byte);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", byte);
      out += escaped;
    }
  }
  return out;
}

}  // namespace motive
