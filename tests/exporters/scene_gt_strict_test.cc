// scene_gt.json's two readers (bundle_reader.h, detail::): the strict one,
// which builds no JSON document, reads a valid file to the same poses, bit
// for bit, as the document reader; anything it does not take goes to the
// document reader, so that every message stays the one it was.
#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace motive {
namespace {

const Domain& MiniDomain() {
  static const Domain domain = ParseDomainJson(testing::MiniDomainJson(), "domain.json");
  return domain;
}

/// Whether two readings are the same poses in the same frames, every double the same bits.
void ExpectSameBits(const CameraFramePoses& a, const CameraFramePoses& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t frame = 0; frame < a.size(); ++frame) {
    ASSERT_EQ(a[frame].size(), b[frame].size()) << "frame " << frame;
    for (const auto& entry : a[frame]) {
      const auto found = b[frame].find(entry.first);
      ASSERT_NE(found, b[frame].end()) << "frame " << frame << ", obj_id " << entry.first;
      EXPECT_EQ(std::memcmp(entry.second.matrix().data(), found->second.matrix().data(), 16 * sizeof(double)), 0)
          << "frame " << frame << ", obj_id " << entry.first;
    }
  }
}

const char* const kIdentityR = "[1, 0, 0, 0, 1, 0, 0, 0, 1]";

TEST(SceneGtStrictTest, ReadsTheMiniBundlesFilesToTheSameBits) {
  const auto dir = testing::MakeTempDir("scene_gt_strict");
  testing::WriteMiniBundle(dir, 1, 30);
  const std::string text = testing::ReadFile(dir / "demos" / "000001" / "scene_gt.json");
  const auto strict = detail::ParseSceneGtStrict(text, 30, MiniDomain());
  ASSERT_TRUE(strict.has_value());
  const CameraFramePoses document = detail::ParseSceneGtDocument(text, "scene_gt.json", 30, MiniDomain());
  ExpectSameBits(*strict, document);
  // Frame 7 lacks the can.
  EXPECT_EQ((*strict)[7].count(4), 0u);
  EXPECT_EQ((*strict)[8].count(4), 1u);
}

TEST(SceneGtStrictTest, NumbersInEveryFormAreTheDocumentReadersDoubles) {
  // Integers (nlohmann's: -0 is the integer 0), signed zeros, exponents, long fractions, an integer past
  // int64, whitespace of every kind, fields in another order, an unobserved entry with a bogus rotation.
  const std::string text =
      "{\t\"0\" : [ {\"cam_t_m2c\": [-0, 1E+2, 12.5e-1], \"obj_id\": 2,\r\n \"cam_R_m2c\": "
      "[1.00000000000000000000000000001, -0.0, 0e0, 0, 0.99999999999999999, 0.0000000000000000001, -0, 0, 1]},\n"
      "{\"obj_id\": 4, \"cam_R_m2c\": [0.7071067811865476, -0.7071067811865475, 0, 0.7071067811865475, "
      "0.7071067811865476, 0, 0, 0, 1], \"cam_t_m2c\": [12345678.9e-3, -9999999, 0.1]}],\n"
      " \"2\": [{\"obj_id\": 13, \"cam_R_m2c\": [5, 5, 5, 5, 5, 5, 5, 5, 5], \"cam_t_m2c\": [-1, -1.0, -1e0]}],"
      " \"1\": [], \"3\": [{\"obj_id\": 2, \"cam_R_m2c\": " +
      std::string(kIdentityR) + ", \"cam_t_m2c\": [18446744073709551615, 0, 0]}]}  \n";
  const auto strict = detail::ParseSceneGtStrict(text, 4, MiniDomain());
  // 18446744073709551615 mm is beyond the table: refused by both, the document reader saying why.
  EXPECT_FALSE(strict.has_value());
  EXPECT_THROW(detail::ParseSceneGtDocument(text, "scene_gt.json", 4, MiniDomain()), BundleError);

  std::string valid = text;
  valid.replace(valid.find("18446744073709551615"), 20, "9223372036854775807e-12");
  const auto strict_valid = detail::ParseSceneGtStrict(valid, 4, MiniDomain());
  ASSERT_TRUE(strict_valid.has_value());
  const CameraFramePoses document = detail::ParseSceneGtDocument(valid, "scene_gt.json", 4, MiniDomain());
  ExpectSameBits(*strict_valid, document);
  EXPECT_EQ((*strict_valid)[0].size(), 2u);
  EXPECT_TRUE((*strict_valid)[2].empty());  // all -1: not observed, its rotation never looked at
  EXPECT_EQ((*strict_valid)[3].size(), 1u);
  // -0 is nlohmann's integer 0: +0.0 in metres as in the document, not -0.0.
  EXPECT_FALSE(std::signbit((*strict_valid)[0].at(2).translation().x()));
}

/// Files the strict reader leaves to the document reader, with what that says (as before the strict reader).
struct Refused {
  const char* name;
  std::string text;
  std::string message;  ///< a part of ParseSceneGt's message; empty: the file is valid
};

std::string Entry(const std::string& obj_id, const std::string& extra = "") {
  return "{\"obj_id\": " + obj_id + ", \"cam_R_m2c\": " + kIdentityR + ", \"cam_t_m2c\": [1, 2, 3]" + extra + "}";
}

TEST(SceneGtStrictTest, AnythingElseGoesToTheDocumentReaderAndItsMessage) {
  const std::vector<Refused> cases = {
      {"escape in a key", "{\"\\u0030\": [" + Entry("2") + "]}", ""},
      {"another field", "{\"0\": [" + Entry("2", ", \"score\": 1") + "]}", ""},
      {"a byte order mark", "\xEF\xBB\xBF{\"0\": [" + Entry("2") + "]}", ""},
      {"a field twice", "{\"0\": [" + Entry("2", ", \"obj_id\": 2") + "]}", "key \"obj_id\" appears twice"},
      {"a frame twice", "{\"0\": [" + Entry("2") + "], \"0\": []}", "key \"0\" appears twice"},
      {"an object twice", "{\"0\": [" + Entry("2") + ", " + Entry("2") + "]}", "listed twice in the frame"},
      {"a frame outside", "{\"5\": [" + Entry("2") + "]}", "frame \"5\" is outside 0..3"},
      {"a frame key with a zero", "{\"01\": [" + Entry("2") + "]}", "is not a frame index"},
      {"an obj_id of 2.0", "{\"0\": [" + Entry("2.0") + "]}", "obj_id must be an integer"},
      {"an unknown obj_id", "{\"0\": [" + Entry("7") + "]}", "unknown obj_id"},
      {"a trailing comma", "{\"0\": [" + Entry("2") + ",]}", "JSON does not parse"},
      {"text after the object", "{\"0\": []} x", "JSON does not parse"},
      {"a number overflowing", "{\"0\": [{\"obj_id\": 2, \"cam_R_m2c\": " + std::string(kIdentityR) +
                                   ", \"cam_t_m2c\": [1e999, 2, 3]}]}",
       "is not finite"},
      {"a number then a letter", "{\"0\": [{\"obj_id\": 2x}]}", "JSON does not parse"},
      {"a reflection",
       "{\"0\": [{\"obj_id\": 2, \"cam_R_m2c\": [1, 0, 0, 0, 1, 0, 0, 0, -1], \"cam_t_m2c\": [1, 2, 3]}]}",
       "is a reflection"},
      {"an array at the top", "[]", "expected an object"},
  };
  for (const Refused& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_FALSE(detail::ParseSceneGtStrict(c.text, 4, MiniDomain()).has_value());
    if (c.message.empty()) {
      EXPECT_NO_THROW(ParseSceneGt(c.text, "scene_gt.json", 4, MiniDomain()));
      continue;
    }
    try {
      ParseSceneGt(c.text, "scene_gt.json", 4, MiniDomain());
      ADD_FAILURE() << "accepted";
    } catch (const BundleError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("scene_gt.json: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace motive
