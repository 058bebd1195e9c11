// Replays the fuzzers' seed corpora and every input a fuzzer ever crashed on
// (tests/fuzz/corpus/TARGET, tests/fuzz/regressions/TARGET) through the same
// readers in the ordinary build, so that CI keeps each fixed crash fixed
// without a clang build: each input must parse or be refused with the
// reader's own error (BundleError, CommandError), never anything else.
#include "app/shell.h"
#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace motive {
namespace {

namespace fs = std::filesystem;

/// The first byte of a framed input picks 1..64 frames (tests/fuzz/fuzz_input.h).
int FramesOf(const std::string& input) { return input.empty() ? 1 : 1 + static_cast<unsigned char>(input[0]) % 64; }
std::string TextOf(const std::string& input) { return input.empty() ? input : input.substr(1); }

const Domain& MiniDomain() {
  static const Domain domain = ParseDomainJson(testing::MiniDomainJson(), "domain.json");
  return domain;
}

DemoCamera MiniCamera() {
  DemoCamera camera;
  camera.frames.push_back({Eigen::Matrix3d::Identity(), testing::MiniX_CW()});
  return camera;
}

/// The same call each fuzz target makes.
const std::map<std::string, std::function<void(const std::string&)>>& Readers() {
  static const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"domain_json", [](const std::string& in) { (void)ParseDomainJson(in, "domain.json"); }},
      {"demo_json",
       [](const std::string& in) {
         (void)ParseDemoJson(in, "demo.json", "000001");
         (void)ParseDemoJson(in, "demo.json", "000001", &MiniDomain());
       }},
      {"scene_camera",
       [](const std::string& in) { (void)ParseSceneCamera(TextOf(in), "scene_camera.json", FramesOf(in)); }},
      {"scene_gt",
       [](const std::string& in) {
         const auto poses = ParseSceneGt(TextOf(in), "scene_gt.json", FramesOf(in), MiniDomain());
         (void)ToWorldTracks(poses, nullptr, MiniCamera(), MiniDomain(), 30.0);
       }},
      {"poses_csv",
       [](const std::string& in) {
         FrameScores scores;
         const auto poses = ParsePosesCsv(TextOf(in), "poses.csv", FramesOf(in), MiniDomain(), 1, &scores);
         (void)ToWorldTracks(poses, &scores, MiniCamera(), MiniDomain(), 30.0);
       }},
      {"models_info",
       [](const std::string& in) { (void)ParseModelsInfo(in, "models/models_info.json", MiniDomain()); }},
      {"shell_tokenizer", [](const std::string& in) { (void)SplitCommandLine(in); }},
  };
  return readers;
}

TEST(FuzzCorpus, EverySeedAndEveryFormerCrashIsReadOrRefusedCleanly) {
  int inputs = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path root = fs::path(MOTIVE_SOURCE_DIR) / "tests" / "fuzz" / kind;
    for (const auto& [target, read] : Readers()) {
      const fs::path folder = root / target;
      if (!fs::is_directory(folder)) continue;
      for (const auto& entry : fs::directory_iterator(folder)) {
        if (!entry.is_regular_file()) continue;
        const std::string input = testing::ReadFile(entry.path());
        ++inputs;
        try {
          read(input);
        } catch (const BundleError&) {
        } catch (const CommandError&) {
        } catch (const std::exception& e) {
          ADD_FAILURE() << entry.path() << ": " << typeid(e).name() << ": " << e.what();
        }
      }
    }
  }
  EXPECT_GE(inputs, 7);  // at least one seed per target
}

TEST(FuzzCorpus, SeedsOfTheBundleReadersParse) {
  // The seeds are valid files (from the samples), so that the fuzzers start
  // from inputs that reach deep into the readers.
  const fs::path root = fs::path(MOTIVE_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  EXPECT_NO_THROW(Readers().at("domain_json")(testing::ReadFile(root / "domain_json" / "kitchen.json")));
  EXPECT_NO_THROW(Readers().at("demo_json")(testing::ReadFile(root / "demo_json" / "demo1.json")));
  EXPECT_NO_THROW(Readers().at("scene_camera")(testing::ReadFile(root / "scene_camera" / "static.bin")));
  EXPECT_NO_THROW(Readers().at("scene_gt")(testing::ReadFile(root / "scene_gt" / "four_frames.bin")));
  EXPECT_NO_THROW(Readers().at("poses_csv")(testing::ReadFile(root / "poses_csv" / "four_frames.bin")));
  EXPECT_NO_THROW(Readers().at("models_info")(testing::ReadFile(root / "models_info" / "symmetric.json")));
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// Found by fuzz_poses_csv: an obj_id (or scene_id) too large for an int was
// cast to one (undefined behaviour; UBSan: "outside the range of
// representable values of type 'int'"). Now it is an unknown obj_id.
TEST(FuzzRegressions, PosesCsvWithAnObjIdBeyondIntIsAnUnknownObject) {
  const std::string csv = "scene_id,im_id,obj_id,score,R,t,time\n1,0," + std::string(50, '1') +
                          ",0.9,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n";
  FrameScores scores;
  try {
    (void)ParsePosesCsv(csv, "poses.csv", 4, MiniDomain(), 1, &scores);
    FAIL() << "accepted";
  } catch (const BundleError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: unknown obj_id 1111"), std::string::npos) << e.what();
  }
  const std::string huge_scene = "scene_id,im_id,obj_id,score,R,t,time\n1e300,0,2,0.9,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n";
  EXPECT_THROW((void)ParsePosesCsv(huge_scene, "poses.csv", 4, MiniDomain(), 1, &scores), BundleError);
}

// Found by review after it: a JSON obj_id beyond int was narrowed, so
// 4294967298 became obj_id 2 and was accepted as the cracker box.
TEST(FuzzRegressions, JsonObjIdsBeyondIntAreRefusedNotNarrowed) {
  const std::string gt =
      R"({"0": [{"obj_id": 4294967298, "cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [0,0,1000]}]})";
  EXPECT_THROW((void)ParseSceneGt(gt, "scene_gt.json", 1, MiniDomain()), BundleError);
  std::string domain = testing::MiniDomainJson();
  domain.replace(domain.find("\"obj_id\": 2"), 11, "\"obj_id\": 4294967298");
  EXPECT_THROW((void)ParseDomainJson(domain, "domain.json"), BundleError);
}

}  // namespace
}  // namespace motive
