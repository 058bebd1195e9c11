// Hostile bundles that misbehaved: a FIFO for a file (import hung), link
// loops and dangling links, a folder for a file, duplicate and non-canonical
// JSON keys, absurd magnitudes, image sizes cast with undefined behaviour,
// empty paths, names with control characters. Each must fail with exit 1,
// one line on stderr naming the file and the key/frame, and leave the
// project file byte for byte as it was.
#include "common/mini_bundle.h"
#include "common/mini_import_fixture.h"
#include "common/run_motive.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::EditJson;
using testing::ReadFile;
using testing::RunInProcess;
using testing::WriteFile;

void MakeFifo(const fs::path& path) {
  fs::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
}

void MakeLink(const fs::path& target, const fs::path& link) {
  fs::remove_all(link);
  fs::create_symlink(target, link);
}

/// Replaces the first line of `path` that starts with `start` by `line`.
void ReplaceLine(const fs::path& path, const std::string& start, const std::string& line) {
  std::string text = ReadFile(path);
  const auto at = text.find("\n" + start);
  ASSERT_NE(at, std::string::npos) << start;
  const auto end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, line);
  WriteFile(path, text);
}

struct HardeningCase {
  std::string name;
  std::function<void(const fs::path& bundle)> damage;
  std::vector<std::string> expected;  // substrings of the one error line
  std::vector<std::string> extra_args = {};
};

const char* const kDemoFolder = "demos/000002/";

std::vector<HardeningCase> HardeningCases() {
  const std::string demo = kDemoFolder;
  return {
      // 1. Symmetries that overflow or are no rotations.
      {"DiscreteSymmetryOfHugeNumbers",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) {
           j["13"]["symmetries_discrete"] = {{1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1}};
         });
       },
       {"models/models_info.json: obj_id 13: symmetries_discrete[0] (its 3×3 part) is not a rotation"}},
      {"SymmetryOffsetHuge",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) {
           j["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 1e300}}}};
         });
       },
       {"models/models_info.json: obj_id 13: symmetries_continuous[0].offset[2] is 1e+300, beyond ±1e+07 mm"}},
      // 2. A FIFO in place of a file: refused before opening it (reading it would block forever).
      {"FifoSceneGt", [demo](const fs::path& b) { MakeFifo(b / (demo + "scene_gt.json")); },
       {demo + "scene_gt.json: not a regular file (a FIFO)"}},
      {"FifoDemoJson", [demo](const fs::path& b) { MakeFifo(b / (demo + "demo.json")); },
       {demo + "demo.json: not a regular file (a FIFO)"}},
      {"FifoVideo", [demo](const fs::path& b) { MakeFifo(b / (demo + "rgb.mp4")); },
       {demo + "rgb.mp4: not a regular file (a FIFO)"}},
      {"FifoMesh", [](const fs::path& b) { MakeFifo(b / "models/obj_000004.ply"); },
       {"models/obj_000004.ply: not a regular file (a FIFO)"}},
      // 3. Link loops.
      {"DemoJsonLinkedToItself",
       [demo](const fs::path& b) { MakeLink("demo.json", b / (demo + "demo.json")); },
       {demo + "demo.json: cannot be read: Too many levels of symbolic links"}},
      {"CameraJsonLinkedToItself", [](const fs::path& b) { MakeLink("camera.json", b / "camera.json"); },
       {"camera.json: cannot be read: Too many levels of symbolic links"}},
      // 5. Dangling links are errors, not "absent".
      {"DanglingSceneGtDoesNotFallBackToPosesCsv",
       [demo](const fs::path& b) { MakeLink("nowhere.json", b / (demo + "scene_gt.json")); },
       {demo + "scene_gt.json: is a link to \"nowhere.json\", which does not exist"}},
      {"DanglingMesh", [](const fs::path& b) { MakeLink("gone.ply", b / "models/obj_000013.ply"); },
       {"models/obj_000013.ply: is a link to \"gone.ply\", which does not exist"}},
      // 7. Image sizes.
      {"CameraWidthNegative", [](const fs::path& b) { WriteFile(b / "camera.json", R"({"width": -5, "height": 480})"); },
       {"camera.json: width is -5, expected a whole number of pixels in 1..65536"}},
      {"CameraWidthFraction",
       [](const fs::path& b) { WriteFile(b / "camera.json", R"({"width": 640.7, "height": 480})"); },
       {"camera.json: width is 640.7, expected"}},
      {"CameraHeightHuge", [](const fs::path& b) { WriteFile(b / "camera.json", R"({"width": 640, "height": 1e20})"); },
       {"camera.json: height is 1e+20, expected"}},
      {"NoCameraJsonAndNegativeCx",
       [demo](const fs::path& b) {
         fs::remove(b / "camera.json");
         EditJson(b / (demo + "scene_camera.json"), [](auto& j) { j["0"]["cam_K"][2] = -320.0; });
       },
       {demo + "scene_camera.json: frame \"0\": cam_K's cx -320 and cy 240 make an image of 2·cx × 2·cy"}},
      // 8. Duplicate keys.
      {"DuplicateFps",
       [demo](const fs::path& b) {
         WriteFile(b / (demo + "demo.json"), R"({"fps": -1, "fps": 30, "num_frames": 30})");
       },
       {demo + "demo.json: key \"fps\" appears twice"}},
      {"DuplicateFrameKey",
       [demo](const fs::path& b) { WriteFile(b / (demo + "scene_gt.json"), R"({"0": [], "1": [], "0": []})"); },
       {demo + "scene_gt.json: key \"0\" appears twice"}},
      {"DuplicateNestedKey",
       [](const fs::path& b) {
         std::string text = testing::MiniDomainJson();
         const std::string from = "\"bowl\":            {\"obj_id\": 13,";
         text.replace(text.find(from), from.size(), "\"bowl\": {\"obj_id\": 13, \"obj_id\": 14,");
         WriteFile(b / "domain.json", text);
       },
       {"domain.json: objects.bowl: key \"obj_id\" appears twice"}},
      // 9. Non-canonical keys.
      {"FrameKeyWithLeadingZero",
       [demo](const fs::path& b) { WriteFile(b / (demo + "scene_gt.json"), R"({"05": []})"); },
       {demo + "scene_gt.json: frame key \"05\" is not a frame index"}},
      {"FrameKeyWithPlus",
       [demo](const fs::path& b) { WriteFile(b / (demo + "scene_gt.json"), R"({"+5": []})"); },
       {demo + "scene_gt.json: frame key \"+5\" is not a frame index"}},
      {"ObjIdKeyWithLeadingZero",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) { j["013"] = j["13"]; });
       },
       {"models/models_info.json: key \"013\" is not an obj_id"}},
      // 4. A folder for a file, a file for a folder.
      {"DemoJsonIsAFolder",
       [demo](const fs::path& b) {
         fs::remove(b / (demo + "demo.json"));
         fs::create_directory(b / (demo + "demo.json"));
       },
       {demo + "demo.json: is a folder, not a file"}},
      {"DemosIsAFile",
       [](const fs::path& b) {
         fs::remove_all(b / "demos");
         WriteFile(b / "demos", "x");
       },
       {"demos: not a folder"}},
      // 6. Names.
      {"DemoFolderWithNewline",
       [](const fs::path& b) { fs::rename(b / "demos/000002", b / "demos/0000\n02"); },
       {"demos/0000\\x0A02: the folder name \"0000\\n02\" is no demo id"}},
      {"DemoFolderStartingWithDash",
       [](const fs::path& b) { fs::rename(b / "demos/000002", b / "demos/-2"); },
       {"demos/-2: the folder name \"-2\" is no demo id: it starts with '-'"}},
      {"RegionNameWithSpace",
       [](const fs::path& b) {
         std::string text = testing::MiniDomainJson();
         text.replace(text.find("\"workspace\":"), 12, "\"work space\":");
         WriteFile(b / "domain.json", text);
       },
       {"domain.json: regions: \"work space\" is not a region name"}},
      // 10. Absurd magnitudes.
      {"FpsHuge", [demo](const fs::path& b) { EditJson(b / (demo + "demo.json"), [](auto& j) { j["fps"] = 1e300; }); },
       {demo + "demo.json: fps is 1e+300, expected 0.001..10000"}},
      {"FpsTiny", [demo](const fs::path& b) { EditJson(b / (demo + "demo.json"), [](auto& j) { j["fps"] = 1e-300; }); },
       {demo + "demo.json: fps is 1e-300, expected 0.001..10000"}},
      {"TableHuge",
       [](const fs::path& b) { EditJson(b / "domain.json", [](auto& j) { j["table"]["max"][0] = 1e300; }); },
       {"domain.json: table: max[0] is 1e+300, beyond ±10000 m"}},
      {"CookSecondsHuge",
       [](const fs::path& b) { EditJson(b / "domain.json", [](auto& j) { j["cook_seconds"] = 1e300; }); },
       {"domain.json: cook_seconds is 1e+300, expected 0..1e+06 s"}},
      {"DiameterHuge",
       [](const fs::path& b) { EditJson(b / "models/models_info.json", [](auto& j) { j["4"]["diameter"] = 1e300; }); },
       {"models/models_info.json: obj_id 4: diameter is 1e+300"}},
      {"CameraTranslationHuge",
       [demo](const fs::path& b) {
         EditJson(b / (demo + "scene_camera.json"), [](auto& j) { j["0"]["cam_t_w2c"][1] = 1e300; });
       },
       {demo + "scene_camera.json: frame \"0\": cam_t_w2c[1] is 1e+300, beyond ±1e+07 mm"}},
      // 11. Empty paths.
      {"EmptyVideo", [demo](const fs::path& b) { EditJson(b / (demo + "demo.json"), [](auto& j) { j["video"] = ""; }); },
       {demo + "demo.json: video is empty"}},
      {"EmptyMesh",
       [](const fs::path& b) { EditJson(b / "domain.json", [](auto& j) { j["objects"]["bowl"]["mesh"] = ""; }); },
       {"domain.json: objects.bowl.mesh is empty"}},
      // poses.csv numbers.
      {"CsvHexInteger",
       [demo](const fs::path& b) {
         ReplaceLine(b / (demo + "poses.csv"), "2,0,2,", "2,0x0,2,0.95,1 0 0 0 -1 0 0 0 -1,0 200 1500,-1");
       },
       {demo + "poses.csv: line 2: im_id \"0x0\" is not a decimal integer"},
       {"--poses", "csv"}},
      {"CsvOverflowingNumber",
       [demo](const fs::path& b) {
         ReplaceLine(b / (demo + "poses.csv"), "2,0,2,", "2,0,2,0.95,1 0 0 0 -1 0 0 0 -1,1e999 200 1500,-1");
       },
       {demo + "poses.csv: line 2: t: \"1e999\" is out of range"},
       {"--poses", "csv"}},
  };
}

class BundleHardeningTest : public testing::MiniImportTest, public ::testing::WithParamInterface<HardeningCase> {
 protected:
  BundleHardeningTest() : MiniImportTest("hardening") {}
};

TEST_P(BundleHardeningTest, FailsWithOneLineAndLeavesTheProjectFileAsItWas) {
  // A project that already holds a good import of demo 000001.
  const fs::path good = dir_ / "good";
  testing::WriteMiniBundle(good, 1);
  ASSERT_EQ(RunInProcess({"import", good.string(), "--db", db_}).code, 0);
  const std::string bytes_before = ReadFile(db_);

  GetParam().damage(bundle_);
  std::vector<std::string> args = {"import", bundle_.string(), "--db", db_};
  args.insert(args.end(), GetParam().extra_args.begin(), GetParam().extra_args.end());
  const CommandResult r = RunInProcess(args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& part : GetParam().expected)
    EXPECT_NE(r.err.find(part), std::string::npos) << "want \"" << part << "\" in: " << r.err;
  EXPECT_TRUE(ReadFile(db_) == bytes_before) << "the project file's bytes changed";
}

INSTANTIATE_TEST_SUITE_P(Import, BundleHardeningTest, ::testing::ValuesIn(HardeningCases()),
                         [](const auto& info) { return info.param.name; });

class BundleHardeningAccepts : public testing::MiniImportTest {
 protected:
  BundleHardeningAccepts() : MiniImportTest("hardening_ok") {}
};

// [0, 0, 1e300] is a direction like any other: normalized without overflow
// (norm() would be Inf and the stored axis zero), stored as the unit z axis.
TEST_F(BundleHardeningAccepts, HugeSymmetryAxisIsNormalizedWithoutOverflow) {
  EditJson(bundle_ / "models/models_info.json", [](auto& j) {
    j["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 1e300}}, {"offset", {0, 0, 0}}}};
  });
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const Domain domain = db->ReadDomain();
  const ObjectModel* bowl = domain.FindObjectById(13);
  ASSERT_NE(bowl, nullptr);
  ASSERT_EQ(bowl->symmetries.continuous.size(), 1u);
  EXPECT_TRUE(bowl->symmetries.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-12))
      << bowl->symmetries.continuous[0].axis.transpose();
}

// Hidden folders under demos/ (a notebook's checkpoints) are no demos: skipped.
TEST_F(BundleHardeningAccepts, HiddenFoldersUnderDemosAreSkipped) {
  fs::create_directories(bundle_ / "demos/.ipynb_checkpoints");
  WriteFile(bundle_ / "demos/.ipynb_checkpoints/junk.json", "{");
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 demos added"), std::string::npos) << r.out;
}

// A tiny number in poses.csv underflows to what it rounds to, as in JSON.
TEST_F(BundleHardeningAccepts, UnderflowingCsvNumberIsItsValue) {
  ReplaceLine(bundle_ / kDemoFolder / "poses.csv", "2,0,2,", "2,0,2,0.95,1 1e-320 0 0 -1 0 0 0 -1,0 200 1500,-1");
  const CommandResult r = Import({"--poses", "csv"});
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace motive
