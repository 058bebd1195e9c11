// SHA-256 of files and byte strings (FIPS 180-4), hex-encoded: how the store
// recognizes an input file it has already imported.
#pragma once

#include <string>
#include <string_view>

namespace motive {

/// Incremental SHA-256.
class Sha256 {
 public:
  /// Which compression runs: the fastest the CPU has (the x86 SHA extensions where present), or the
  /// portable rounds (for tests: the same digests either way).
  enum class Rounds { kFastest, kPortable };
  explicit Sha256(Rounds rounds = Rounds::kFastest);
  void Update(const void* data, size_t bytes);
  void Update(std::string_view text) { Update(text.data(), text.size()); }
  /// The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string HexDigest();

 private:
  void Block(const unsigned char* block);
  /// `count` 64-byte blocks: with the x86 SHA extensions where the CPU has them, else PortableBlock.
  void Blocks(const unsigned char* data, size_t count);
  void PortableBlock(const unsigned char* block);
  unsigned int state_[8];
  unsigned char buffer_[64];
  size_t buffered_ = 0;
  unsigned long long total_bytes_ = 0;
  bool portable_ = false;
};

std::string Sha256Hex(std::string_view bytes);
/// SHA-256 of a file's contents; throws std::runtime_error naming the file
/// when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace motive
