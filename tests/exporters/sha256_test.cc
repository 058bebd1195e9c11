// SHA-256 (exporters/sha256.h), the digest a project file keeps of every file
// it imported: FIPS 180-4's test vectors, on the x86 SHA extensions where the
// CPU has them and on the portable rounds elsewhere, whole or in pieces.
#include "exporters/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace motive {
namespace {

std::string HexOf(const std::string& bytes, Sha256::Rounds rounds) {
  Sha256 hash(rounds);
  hash.Update(bytes);
  return hash.HexDigest();
}

// Both compressions, whichever the CPU would pick.
TEST(Sha256Test, TheStandardsVectors) {
  for (const auto rounds : {Sha256::Rounds::kFastest, Sha256::Rounds::kPortable}) {
    EXPECT_EQ(HexOf("", rounds), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(HexOf("abc", rounds), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(HexOf("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", rounds),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(HexOf(std::string(1000000, 'a'), rounds),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  }
  EXPECT_EQ(Sha256Hex("abc"), HexOf("abc", Sha256::Rounds::kFastest));
}

TEST(Sha256Test, PiecesOfAnySizeGiveTheDigestOfTheWhole) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += static_cast<char>((i * 7919) % 251);
  const std::string whole = Sha256Hex(text);
  for (const auto rounds : {Sha256::Rounds::kFastest, Sha256::Rounds::kPortable})
    for (const size_t piece : {1u, 3u, 63u, 64u, 65u, 200u, 4096u}) {
      Sha256 hash(rounds);
      for (size_t at = 0; at < text.size(); at += piece) hash.Update(std::string_view(text).substr(at, piece));
      EXPECT_EQ(hash.HexDigest(), whole) << "pieces of " << piece;
    }
}

}  // namespace
}  // namespace motive
