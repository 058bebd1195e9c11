// `motive import DATASET --poses FILE.csv`: one BOP19 results file for the
// whole dataset, as pose estimators write it (FORMATS.md). The real file is
// tests/data/bop19-results/cnos-fastsammegapose_ycbv-test.csv (CNOS +
// MegaPose on YCB-Video: 12 scenes 48..59, 75 sparse im_ids a scene, obj_ids
// 1..21 of which 2, 3, 4, 5, 9 and 13 are our domain's). The bundle around
// it is built here; what the import must keep is counted here from the CSV
// text, independently of the reader.
#include "common/mini_bundle.h"
#include "common/run_motive.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

using testing::CommandResult;
using testing::RunInProcess;
using testing::ReadFile;
using testing::WriteFile;
using nlohmann::json;
namespace fs = std::filesystem;

fs::path RealResultsFile() {
  return fs::path(MOTIVE_SOURCE_DIR) / "tests" / "data" / "bop19-results" / "cnos-fastsammegapose_ycbv-test.csv";
}

constexpr int kNumFrames = 2197;  // im_ids reach 2196
const std::set<int> kOurObjects = {2, 3, 4, 5, 9, 13};

/// What the import must keep of one scene, from the CSV text alone.
struct Expected {
  int rows = 0;                          ///< every row of the scene
  int our_rows = 0;                      ///< of our objects
  std::map<std::pair<int, int>, double> best;  ///< (im_id, obj_id) of our objects → the highest score
  std::set<int> frames;                  ///< im_ids with a row of one of our objects
};

std::map<int, Expected> ExpectedFromCsv(const std::string& text) {
  std::map<int, Expected> scenes;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream split(line);
    std::string field;
    while (std::getline(split, field, ',')) fields.push_back(field);
    const int scene = std::stoi(fields[0]), im = std::stoi(fields[1]), obj = std::stoi(fields[2]);
    const double score = std::strtod(fields[3].c_str(), nullptr);
    Expected& e = scenes[scene];
    ++e.rows;
    if (!kOurObjects.count(obj)) continue;
    ++e.our_rows;
    e.frames.insert(im);
    auto [it, inserted] = e.best.emplace(std::make_pair(im, obj), score);
    if (!inserted && score > it->second) it->second = score;
  }
  return scenes;
}

std::string DemoId(int scene) {
  char id[16];
  std::snprintf(id, sizeof(id), "%06d", scene);
  return id;
}

/// A bundle of demos 000048..000059 (num_frames 2197, a static camera, no
/// pose files of their own) with the six YCB objects of our domain.
void WriteYcbBundle(const fs::path& root) {
  const std::vector<testing::MiniObject> objects = {{"cracker_box", 2, {0.06, 0.158, 0.21}, nullptr},
                                                    {"sugar_box", 3, {0.038, 0.089, 0.175}, nullptr},
                                                    {"tomato_soup_can", 4, {0.066, 0.066, 0.101}, "ingredient"},
                                                    {"mustard_bottle", 5, {0.058, 0.095, 0.19}, "ingredient"},
                                                    {"potted_meat_can", 9, {0.05, 0.097, 0.082}, "ingredient"},
                                                    {"bowl", 13, {0.159, 0.159, 0.053}, "container"}};
  json domain = json::parse(testing::MiniDomainJson());
  domain["name"] = "ycb_kitchen";
  domain["objects"] = json::object();
  json info = json::object();
  fs::create_directories(root / "models");
  for (const auto& o : objects) {
    json entry = {{"obj_id", o.obj_id}};
    if (o.flag != nullptr) entry[o.flag] = true;
    domain["objects"][o.name] = entry;
    char name[32];
    std::snprintf(name, sizeof(name), "obj_%06d.ply", o.obj_id);
    WritePlyMesh((root / "models" / name).string(), testing::BoxMesh(o.size.x(), o.size.y(), o.size.z()), 1000.0);
    info[std::to_string(o.obj_id)] = {{"diameter", o.size.norm() * 1000.0}};
  }
  WriteFile(root / "domain.json", domain.dump(2));
  WriteFile(root / "models" / "models_info.json", info.dump(2));
  WriteFile(root / "camera.json", R"({"width": 640, "height": 480})");
  const Eigen::Isometry3d X_CW = testing::MiniX_CW();
  std::vector<double> R_w2c, t_w2c;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_w2c.push_back(X_CW.linear()(r, c));
  for (int i = 0; i < 3; ++i) t_w2c.push_back(X_CW.translation()(i) * 1000.0);
  const json camera = {{"0", {{"cam_K", {600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0}},
                              {"cam_R_w2c", R_w2c}, {"cam_t_w2c", t_w2c}}}};
  for (int scene = 48; scene <= 59; ++scene) {
    const fs::path folder = root / "demos" / DemoId(scene);
    WriteFile(folder / "demo.json", json{{"fps", 30.0}, {"num_frames", kNumFrames}, {"task", "ycbv"}}.dump(2));
    WriteFile(folder / "scene_camera.json", camera.dump(2));
  }
}

class BopResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("bop_results");
    bundle_ = dir_ / "ycbv";
    WriteYcbBundle(bundle_);
    db_ = (dir_ / "p.db").string();
    csv_text_ = ReadFile(RealResultsFile());
    expected_ = ExpectedFromCsv(csv_text_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CommandResult Import(const std::string& poses, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"import", bundle_.string(), "--poses", poses, "--db", db_};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunInProcess(args);
  }
  json InfoJson() {
    const CommandResult info = RunInProcess({"info", "--json", "--db", db_});
    EXPECT_EQ(info.code, 0) << info.err;
    return json::parse(info.out);
  }
  /// A copy of the real file with `edit` applied to its text, in the test folder.
  std::string EditedCopy(const std::function<void(std::string&)>& edit) {
    std::string text = csv_text_;
    edit(text);
    const fs::path path = dir_ / "edited.csv";
    WriteFile(path, text);
    return path.string();
  }
  /// Imports the real file, applies `damage` to the bundle, then checks that
  /// `poses` fails with exit 1, one line naming `names`, and leaves the
  /// project byte for byte as it was.
  void ExpectRefused(const std::string& poses, const std::vector<std::string>& names,
                     const std::function<void()>& damage = [] {}) {
    ASSERT_EQ(Import(RealResultsFile().string()).code, 0);
    damage();
    const std::string before = ReadFile(db_);
    const CommandResult r = Import(poses, {"--replace"});
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const auto& name : names) EXPECT_NE(r.err.find(name), std::string::npos) << r.err << "\nexpected: " << name;
    EXPECT_EQ(ReadFile(db_), before) << "the project changed";
  }

  fs::path dir_, bundle_;
  std::string db_, csv_text_;
  std::map<int, Expected> expected_;
};

TEST_F(BopResultsTest, RealFileImportsEveryScene) {
  ASSERT_EQ(expected_.size(), 12u);
  // No track filter and no interpolation: what is stored is what the file says.
  const CommandResult r =
      Import(RealResultsFile().string(), {"--max-gap", "0", "--set", "filter_enabled=0", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["added"], 12);
  size_t kept = 0, rows = 0;
  for (const auto& [scene, e] : expected_) kept += e.best.size(), rows += static_cast<size_t>(e.rows);
  EXPECT_EQ(out["poses"], kept);
  EXPECT_EQ(out["interpolated"], 0);
  // Rows of YCB objects the domain lacks are skipped and said so; every demo has rows, so no warning.
  size_t ours = 0;
  for (const auto& [scene, e] : expected_) ours += static_cast<size_t>(e.our_rows);
  EXPECT_NE(r.err.find("skipped " + std::to_string(rows - ours) + " rows of obj_ids not in domain.json (1, 6, 7, 8,"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("no rows for"), std::string::npos) << r.err;

  const json info = InfoJson();
  EXPECT_EQ(info["demos"], 12);
  EXPECT_EQ(info["frames"], 12 * kNumFrames);
  EXPECT_EQ(info["poses"], kept);
  ASSERT_EQ(info["per_demo"].size(), 12u);
  int observed_frames = 0;
  double min_score = 1e9, max_score = -1e9;
  for (const auto& d : info["per_demo"]) {
    const int scene = std::stoi(d["demo"].get<std::string>());
    ASSERT_TRUE(expected_.count(scene)) << d["demo"];
    const Expected& e = expected_.at(scene);
    SCOPED_TRACE("demo " + d["demo"].get<std::string>());
    EXPECT_EQ(d["frames"], kNumFrames);
    EXPECT_EQ(d["pose_source"], "csv");
    EXPECT_EQ(d["observed_poses"], e.best.size());
    EXPECT_EQ(d["observed_frames"], e.frames.size());
    observed_frames += static_cast<int>(e.frames.size());
    // Every (object, frame) pair of an object in the scene without a row is missing.
    std::set<int> objects;
    for (const auto& [key, score] : e.best) objects.insert(key.second);
    const double expected_pairs = static_cast<double>(objects.size()) * kNumFrames;
    EXPECT_DOUBLE_EQ(d["missing_pose_fraction"].get<double>(),
                     objects.empty() ? 0.0 : 1.0 - static_cast<double>(e.best.size()) / expected_pairs);
    EXPECT_EQ(d["absent"].size(), 6 - objects.size());
    if (e.best.empty()) {
      // Scenes 48 and 56 show none of our objects: every object is absent, no score.
      EXPECT_TRUE(d["score_min"].is_null());
      continue;
    }
    double lo = 1e9, hi = -1e9;
    for (const auto& [key, score] : e.best) lo = std::min(lo, score), hi = std::max(hi, score);
    EXPECT_DOUBLE_EQ(d["score_min"].get<double>(), lo);
    EXPECT_DOUBLE_EQ(d["score_max"].get<double>(), hi);
    min_score = std::min(min_score, lo);
    max_score = std::max(max_score, hi);
  }
  EXPECT_EQ(info["observed_frames"], observed_frames);
  EXPECT_DOUBLE_EQ(info["score_min"].get<double>(), min_score);
  EXPECT_DOUBLE_EQ(info["score_max"].get<double>(), max_score);
  EXPECT_LT(min_score, 1e-3);  // the file's scores in exponent notation came through

  // The text form says the same.
  const CommandResult text = RunInProcess({"info", "--db", db_});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("observed " + std::to_string(observed_frames) + " of " + std::to_string(12 * kNumFrames) +
                          " frames have an observed pose"),
            std::string::npos)
      << text.out;

  // The same file again: nothing changes.
  const CommandResult again = Import(RealResultsFile().string(), {"--max-gap", "0", "--set", "filter_enabled=0"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 demos added, 0 replaced, 12 unchanged"), std::string::npos) << again.out;
}

TEST_F(BopResultsTest, DefaultFilterKeepsOrRejectsEveryRow) {
  // With the track filter on, each kept row is either observed or rejected.
  const CommandResult r = Import(RealResultsFile().string(), {"--max-gap", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& d : InfoJson()["per_demo"]) {
    const Expected& e = expected_.at(std::stoi(d["demo"].get<std::string>()));
    EXPECT_EQ(d["observed_poses"].get<size_t>() + d["rejected_poses"].get<size_t>(), e.best.size()) << d["demo"];
  }
}

TEST_F(BopResultsTest, DemosWithoutRowsAreImportedWithAWarning) {
  // Two more demos the estimator was not run on.
  for (int scene : {60, 61}) {
    const fs::path folder = bundle_ / "demos" / DemoId(scene);
    fs::create_directories(folder);
    fs::copy_file(bundle_ / "demos" / "000048" / "demo.json", folder / "demo.json");
    fs::copy_file(bundle_ / "demos" / "000048" / "scene_camera.json", folder / "scene_camera.json");
  }
  const CommandResult r = Import(RealResultsFile().string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + RealResultsFile().string() + " has no rows for 2 demos of 14; imported without "
                       "observations"),
            std::string::npos)
      << r.err;
  const json info = InfoJson();
  EXPECT_EQ(info["demos"], 14);
  EXPECT_EQ(info["per_demo"][13]["observed_frames"], 0);
  EXPECT_EQ(info["per_demo"][13]["absent"].size(), 6u);
}

TEST_F(BopResultsTest, GtAndCsvStillMeanTheDemoFiles) {
  // --poses csv reads each demo's poses.csv, which this bundle has not: the error names it, not the results file.
  const CommandResult r = Import("csv");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("demos/000048/poses.csv: missing"), std::string::npos) << r.err;
}

TEST_F(BopResultsTest, UnknownSceneIsRefusedNamingTheLine) {
  // The first data row again at the end, for scene 2.
  const size_t first = csv_text_.find('\n') + 1;
  const std::string row = csv_text_.substr(first, csv_text_.find('\n', first) - first);
  const std::string path = EditedCopy([&](std::string& text) {
    if (text.back() != '\n') text += '\n';  // the real file ends without one
    text += "2" + row.substr(row.find(',')) + "\n";
  });
  const int lines = static_cast<int>(std::count(csv_text_.begin(), csv_text_.end(), '\n')) +
                    (csv_text_.back() == '\n' ? 0 : 1);
  const int line = lines + 1;
  ExpectRefused(path, {path + ": line " + std::to_string(line) + ": scene_id 2 is not a demo of the dataset"});
}

TEST_F(BopResultsTest, MalformedRowIsRefusedNamingTheLine) {
  // The third data row's R loses its last number.
  std::string path = EditedCopy([&](std::string& text) {
    size_t at = 0;
    for (int k = 0; k < 3; ++k) at = text.find('\n', at) + 1;
    const size_t comma = text.find(',', text.find(',', text.find(',', text.find(',', at) + 1) + 1) + 1);
    const size_t end = text.find(',', comma + 1);
    const size_t last_space = text.rfind(' ', end);
    text.erase(last_space, end - last_space);
  });
  ExpectRefused(path, {path + ": line 4: R has 8 numbers, expected 9"});
}

TEST_F(BopResultsTest, MissingFileIsRefusedNamingIt) {
  const std::string path = (dir_ / "no-such-results.csv").string();
  ExpectRefused(path, {path + ": missing"});
}

TEST_F(BopResultsTest, ImIdBeyondTheDemoIsRefusedNamingTheLine) {
  // Scene 52's demo becomes shorter than the estimator's im_ids; the first line with its highest im_id is named.
  int highest = -1, line = 0, n = 0;
  std::istringstream in(csv_text_);
  for (std::string text; std::getline(in, text);) {
    ++n;
    if (text.rfind("52,", 0) != 0) continue;
    const int im = std::stoi(text.substr(3));
    if (im > highest) highest = im, line = n;
  }
  ASSERT_GE(highest, 500);
  const std::string path = RealResultsFile().string();
  ExpectRefused(path,
                {path + ": line " + std::to_string(line) + ": im_id " + std::to_string(highest) +
                 " is outside 0..499 (demos/000052/demo.json: num_frames 500)"},
                [&] {
                  WriteFile(bundle_ / "demos" / "000052" / "demo.json",
                            json{{"fps", 30.0}, {"num_frames", 500}, {"task", "ycbv"}}.dump(2));
                });
}

TEST_F(BopResultsTest, NegativeImIdIsRefusedNamingTheLine) {
  const std::string path = EditedCopy([&](std::string& text) { text.replace(text.find(",1034,"), 6, ",-3,"); });
  ExpectRefused(path, {path + ": line 2: im_id -3 is negative"});
}

TEST_F(BopResultsTest, TwoFoldersOfOneSceneAreRefused) {
  // "000048" and "48" are both scene 48; the bundle's own check (ListDemos) says so first.
  ExpectRefused(RealResultsFile().string(), {"demos/48: duplicate demo id: scene 48 is also demos/000048"}, [&] {
    fs::create_directories(bundle_ / "demos" / "48");
    fs::copy_file(bundle_ / "demos" / "000048" / "demo.json", bundle_ / "demos" / "48" / "demo.json");
    fs::copy_file(bundle_ / "demos" / "000048" / "scene_camera.json", bundle_ / "demos" / "48" / "scene_camera.json");
  });
}

TEST_F(BopResultsTest, AFolderForTheFileIsRefused) {
  ExpectRefused(dir_.string(), {dir_.string() + ": is a folder, not a file"});
}

}  // namespace
}  // namespace motive
