// `motive import BOP_ROOT --split SPLIT --domain FILE [--demos FILE]`: a BOP
// dataset read as the BOP toolkit lays it out (docs/formats-extra.md). The
// dataset is made here from the mini bundle: demos/ID/ moved to test/ID/,
// the demo.json files gathered into demos.json, domain.json put beside the
// root; what it imports must equal the bundle's import.
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "exporters/png_io.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <vector>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;
using testing::ReadFile;
using testing::RunInProcess;
using testing::WriteFile;
namespace fs = std::filesystem;

constexpr int kFrames = 30;
const std::vector<std::string> kScenes = {"000001", "000002"};

std::vector<double> RowMajor(const Eigen::Matrix3d& R) {
  std::vector<double> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(R(r, c));
  return out;
}
std::vector<double> Millimetres(const Eigen::Vector3d& t) { return {t.x() * 1e3, t.y() * 1e3, t.z() * 1e3}; }

Eigen::Isometry3d PoseOf(const json& R, const json& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 9; ++i) X.linear()(i / 3, i % 3) = R[i].get<double>();
  for (int i = 0; i < 3; ++i) X.translation()(i) = t[i].get<double>() * 1e-3;
  return X;
}

/// A camera that moves with the frame: turned about the vertical and shifted.
Eigen::Isometry3d MovingX_CW(int frame) {
  Eigen::Isometry3d X_WC = testing::MiniX_CW().inverse();
  X_WC.prerotate(Eigen::AngleAxisd(0.02 * frame, Eigen::Vector3d::UnitZ()));
  X_WC.pretranslate(Eigen::Vector3d(0.004 * frame, -0.002 * frame, 0.001 * frame));
  return X_WC.inverse();
}

class BopLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("bop_layout");
    bundle_ = dir_ / "bundle";
    testing::WriteMiniBundle(bundle_, 2, kFrames);
    // The bowl is rotationally symmetric (BOP symmetries in models_info.json), in both datasets.
    json info = json::parse(ReadFile(bundle_ / "models" / "models_info.json"));
    info["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}};
    WriteFile(bundle_ / "models" / "models_info.json", info.dump(2));
    bop_ = dir_ / "bop";
    domain_ = (dir_ / "domain.json").string();
    demos_ = (dir_ / "demos.json").string();
    MakeBopLayout();
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// bop/ from bundle/: scenes under test/, every frame listed in scene_camera.json (as BOP does).
  void MakeBopLayout() {
    fs::create_directories(bop_);
    fs::copy(bundle_ / "models", bop_ / "models", fs::copy_options::recursive);
    fs::copy_file(bundle_ / "camera.json", bop_ / "camera.json");
    fs::copy_file(bundle_ / "domain.json", domain_);
    json demos = json::object();
    for (const auto& id : kScenes) {
      fs::create_directories(bop_ / "test");
      fs::copy(bundle_ / "demos" / id, Scene(id), fs::copy_options::recursive);
      demos[id] = json::parse(ReadFile(Scene(id) / "demo.json"));
      fs::remove(Scene(id) / "demo.json");
      const json camera = json::parse(ReadFile(Scene(id) / "scene_camera.json"));
      json every = json::object();
      for (int f = 0; f < kFrames; ++f) every[std::to_string(f)] = camera["0"];
      WriteFile(Scene(id) / "scene_camera.json", every.dump());
    }
    WriteFile(demos_, demos.dump(2));
  }

  /// bop/, domain.json and demos.json made afresh (after a test's edits).
  void MakeBopLayoutAgain() {
    fs::remove_all(bop_);
    fs::remove(domain_);
    fs::remove(demos_);
    MakeBopLayout();
  }

  fs::path Scene(const std::string& id) const { return bop_ / "test" / id; }

  CommandResult ImportBundle(const std::string& db, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"import", bundle_.string(), "--db", db};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunInProcess(args);
  }
  CommandResult ImportBop(const std::string& db, std::vector<std::string> extra = {}, bool with_demos = true) {
    std::vector<std::string> args = {"import", bop_.string(), "--split", "test", "--domain", domain_, "--db", db};
    if (with_demos) args.insert(args.end(), {"--demos", demos_});
    args.insert(args.end(), extra.begin(), extra.end());
    return RunInProcess(args);
  }

  /// `info --json` without the project file's name.
  json Info(const std::string& db) {
    const CommandResult r = RunInProcess({"info", "--json", "--db", db});
    EXPECT_EQ(r.code, 0) << r.err;
    json info = json::parse(r.out);
    info.erase("db");
    return info;
  }
  json Demos(const std::string& db) {
    const CommandResult r = RunInProcess({"ls", "demos", "--json", "--db", db});
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }

  /// Every stored pose sample of both projects agrees (status, score, X_WO within 1e-9).
  void ExpectSameTracks(const std::string& a, const std::string& b, double tolerance = 1e-9) {
    auto da = Database::Open(a, Database::Mode::kReadOnly);
    auto db = Database::Open(b, Database::Mode::kReadOnly);
    for (const auto& id : kScenes) {
      const auto ra = da->ReadDemo(id), rb = db->ReadDemo(id);
      ASSERT_TRUE(ra && rb) << id;
      const DemoTracks ta = da->ReadTracks(ra->id), tb = db->ReadTracks(rb->id);
      ASSERT_EQ(ta.num_frames, tb.num_frames) << id;
      ASSERT_EQ(ta.tracks.size(), tb.tracks.size()) << id;
      for (size_t k = 0; k < ta.tracks.size(); ++k) {
        ASSERT_EQ(ta.tracks[k].obj_id, tb.tracks[k].obj_id);
        for (size_t f = 0; f < ta.tracks[k].samples.size(); ++f) {
          const PoseSample &sa = ta.tracks[k].samples[f], &sb = tb.tracks[k].samples[f];
          ASSERT_EQ(sa.status, sb.status) << id << " obj " << ta.tracks[k].obj_id << " frame " << f;
          EXPECT_NEAR(sa.score, sb.score, 1e-12);
          EXPECT_LT((sa.X_WO.matrix() - sb.X_WO.matrix()).cwiseAbs().maxCoeff(), tolerance)
              << id << " obj " << ta.tracks[k].obj_id << " frame " << f;
        }
      }
    }
  }

  /// `args` (a BOP import) fails with exit 1 and exactly `message` (one
  /// line), leaving a project imported before byte for byte as it was.
  void ExpectRefused(const std::function<CommandResult(const std::string&)>& import, const std::string& message,
                     const std::function<void()>& damage) {
    const std::string db = (dir_ / "refused.db").string();
    fs::remove(db);
    ASSERT_EQ(ImportBop(db).code, 0);
    const std::string before = ReadFile(db);
    damage();
    const CommandResult r = import(db);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(r.err, "error: " + message + "\n");
    EXPECT_EQ(ReadFile(db), before) << "the project changed";
  }

  /// Rewrites a scene's scene_camera.json and scene_gt.json for a camera
  /// X_CW(frame) (the same world poses), keeping only the frames `keep` says.
  void RewriteScene(const std::string& id, const std::function<Eigen::Isometry3d(int)>& X_CW,
                    const std::function<bool(int)>& keep = [](int) { return true; }) {
    const json camera = json::parse(ReadFile(Scene(id) / "scene_camera.json"));
    const json gt = json::parse(ReadFile(Scene(id) / "scene_gt.json"));
    json new_camera = json::object(), new_gt = json::object();
    for (int f = 0; f < kFrames; ++f) {
      if (!keep(f)) continue;
      const std::string key = std::to_string(f);
      const Eigen::Isometry3d old_X_CW = PoseOf(camera[key]["cam_R_w2c"], camera[key]["cam_t_w2c"]);
      json entry = camera[key];
      entry["cam_R_w2c"] = RowMajor(X_CW(f).linear());
      entry["cam_t_w2c"] = Millimetres(X_CW(f).translation());
      new_camera[key] = entry;
      json list = json::array();
      for (const auto& pose : gt[key]) {
        const Eigen::Isometry3d X_WO = old_X_CW.inverse() * PoseOf(pose["cam_R_m2c"], pose["cam_t_m2c"]);
        list.push_back(testing::PoseJson(X_CW(f) * X_WO, pose["obj_id"].get<int>()));
      }
      new_gt[key] = list;
    }
    WriteFile(Scene(id) / "scene_camera.json", new_camera.dump());
    WriteFile(Scene(id) / "scene_gt.json", new_gt.dump());
  }

  fs::path dir_, bundle_, bop_;
  std::string domain_, demos_;
};

TEST_F(BopLayoutTest, ImportsAsTheBundleDoes) {
  const std::string a = (dir_ / "bundle.db").string(), b = (dir_ / "bop.db").string();
  const CommandResult plain = ImportBundle(a);
  ASSERT_EQ(plain.code, 0) << plain.err;
  const CommandResult r = ImportBop(b);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // every scene has its entry in demos.json: nothing to say
  std::string expected = plain.out;
  expected.replace(expected.find(bundle_.string()), bundle_.string().size(), bop_.string());
  expected.replace(expected.find(a), a.size(), b);
  EXPECT_EQ(r.out, expected);
  EXPECT_NE(r.out.find(": 2 demos added, 0 replaced, 0 unchanged; 180 poses written (2 interpolated)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(Info(a), Info(b));
  EXPECT_EQ(Demos(a), Demos(b));  // fps, task, goal from demos.json; ids the folder names
  ExpectSameTracks(a, b);
  // The bowl's symmetry comes from models/models_info.json.
  const json objects = Info(b)["object_list"];
  const auto bowl = std::find_if(objects.begin(), objects.end(), [](const json& o) { return o["obj_id"] == 13; });
  ASSERT_NE(bowl, objects.end());
  EXPECT_EQ((*bowl)["symmetries"]["continuous"].size(), 1u) << *bowl;
  // Again: nothing changes.
  const CommandResult again = ImportBop(b);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 demos added, 0 replaced, 2 unchanged"), std::string::npos) << again.out;
}

TEST_F(BopLayoutTest, PosesFromCsvAndFromOneResultsFile) {
  // Each scene's poses.csv, and one results file for the whole split (the common case for BOP).
  std::string results = "scene_id,im_id,obj_id,score,R,t,time\n";
  for (const auto& id : kScenes) {
    const std::string csv = ReadFile(Scene(id) / "poses.csv");
    results += csv.substr(csv.find('\n') + 1);
  }
  const std::string results_file = (dir_ / "results.csv").string();
  WriteFile(results_file, results);
  for (const std::string& poses : {std::string("csv"), results_file}) {
    const std::string a = (dir_ / "bundle.db").string(), b = (dir_ / "bop.db").string();
    fs::remove(a), fs::remove(b);
    ASSERT_EQ(ImportBundle(a, {"--poses", poses}).code, 0);
    const CommandResult r = ImportBop(b, {"--poses", poses});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(Info(a), Info(b)) << poses;
    ExpectSameTracks(a, b);
  }
  // A row of no scene names the split's folder.
  WriteFile(results_file, results + "7,0,2,0.5,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n");
  const CommandResult r = ImportBop((dir_ / "c.db").string(), {"--poses", results_file});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(results_file + ": line 180: scene_id 7 is not a demo of the dataset (no folder under test/ has "
                                      "that number)"),
            std::string::npos)
      << r.err;
}

TEST_F(BopLayoutTest, MovingCameraGivesTheSameWorldPoses) {
  for (const auto& id : kScenes) RewriteScene(id, MovingX_CW);
  const std::string a = (dir_ / "bundle.db").string(), b = (dir_ / "bop.db").string();
  ASSERT_EQ(ImportBundle(a).code, 0);
  ASSERT_EQ(ImportBop(b).code, 0);
  EXPECT_EQ(Info(a), Info(b));
  ExpectSameTracks(a, b);
  // The camera is stored per frame, as the file says.
  auto project = Database::Open(b, Database::Mode::kReadOnly);
  const DemoCamera camera = project->ReadCamera(project->ReadDemo("000001")->id);
  ASSERT_EQ(camera.frames.size(), static_cast<size_t>(kFrames));
  EXPECT_LT((camera.frames[17].X_CW.matrix() - MovingX_CW(17).matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(BopLayoutTest, SparseImIdsFromOneAreFrames) {
  // A subsampled split: im_ids 1, 4, 7, ... with a moving camera; the frame index is the im_id.
  const auto keep = [](int f) { return f % 3 == 1; };
  for (const auto& id : kScenes) RewriteScene(id, MovingX_CW, keep);
  json demos = json::parse(ReadFile(demos_));
  for (auto& [id, entry] : demos.items()) entry.erase("num_frames");  // from the highest im_id
  WriteFile(demos_, demos.dump());
  const std::string a = (dir_ / "bundle.db").string(), b = (dir_ / "bop.db").string();
  ASSERT_EQ(ImportBundle(a, {"--max-gap", "0", "--set", "filter_enabled=0"}).code, 0);
  const CommandResult r = ImportBop(b, {"--max-gap", "0", "--set", "filter_enabled=0"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = Info(b);
  ASSERT_EQ(info["per_demo"].size(), 2u);
  for (const auto& d : info["per_demo"]) {
    EXPECT_EQ(d["frames"], 29) << d;           // im_ids up to 28
    EXPECT_EQ(d["observed_frames"], 10) << d;  // 1, 4, ..., 28
  }
  auto pa = Database::Open(a, Database::Mode::kReadOnly);
  auto pb = Database::Open(b, Database::Mode::kReadOnly);
  for (const auto& id : kScenes) {
    const DemoTracks ta = pa->ReadTracks(pa->ReadDemo(id)->id), tb = pb->ReadTracks(pb->ReadDemo(id)->id);
    for (size_t k = 0; k < tb.tracks.size(); ++k)
      for (int f = 0; f < tb.num_frames; ++f) {
        const PoseSample& sb = tb.tracks[k].samples[static_cast<size_t>(f)];
        if (!keep(f)) {
          EXPECT_FALSE(sb.known()) << id << " frame " << f;
          continue;
        }
        const PoseSample& sa = ta.tracks[k].samples[static_cast<size_t>(f)];
        ASSERT_EQ(sa.status, sb.status) << id << " obj " << tb.tracks[k].obj_id << " frame " << f;
        EXPECT_LT((sa.X_WO.matrix() - sb.X_WO.matrix()).cwiseAbs().maxCoeff(), 1e-9) << id << " frame " << f;
      }
  }
  // A results row at an im_id whose camera is not listed: the camera moves, so that is an error.
  const std::string results_file = (dir_ / "results.csv").string();
  WriteFile(results_file, "scene_id,im_id,obj_id,score,R,t,time\n1,2,2,0.5,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n");
  const CommandResult bad = ImportBop((dir_ / "c.db").string(), {"--poses", results_file});
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err, "error: " + results_file +
                         ": scene_id 000001, im_id 2 has poses, but test/000001/scene_camera.json does not list frame "
                         "\"2\" (the camera moves: each frame with poses needs its camera)\n");
}

TEST_F(BopLayoutTest, RgbImagesAreTheVideoWhenEveryFrameHasOne) {
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(40, 80, 120));
  for (const auto& id : kScenes) {
    fs::create_directories(Scene(id) / "rgb");
    for (int f = 0; f < kFrames; ++f) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", f);
      WritePng((Scene(id) / "rgb" / name).string(), image);
    }
  }
  const std::string b = (dir_ / "bop.db").string();
  const CommandResult r = ImportBop(b);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  auto project = Database::Open(b, Database::Mode::kReadOnly);
  const auto video = project->ReadVideo(project->ReadDemo("000002")->id);
  ASSERT_TRUE(video.has_value());
  EXPECT_EQ(video->codec, "images");
  EXPECT_EQ(video->frame_count, kFrames);
  EXPECT_EQ(video->width, 64);
  EXPECT_EQ(fs::path(video->path), fs::weakly_canonical(Scene("000002") / "rgb"));

  // Images for some frames only (a subsampled split, im_ids from 1): no video, and said so.
  for (const auto& id : kScenes) fs::remove(Scene(id) / "rgb" / "000000.png");
  fs::remove(Scene("000001") / "rgb" / "000013.png");
  const std::string c = (dir_ / "sparse.db").string();
  const CommandResult sparse = ImportBop(c);
  ASSERT_EQ(sparse.code, 0) << sparse.err;
  EXPECT_EQ(sparse.err, "note: 2 scenes imported without video, e.g. " + bop_.string() +
                            "/test/000001/rgb/ has images for 28 of 30 frames (im_ids 1..29): imported without video "
                            "(an image sequence has one image a frame, 000000.png on)\n");
  auto sparse_project = Database::Open(c, Database::Mode::kReadOnly);
  EXPECT_FALSE(sparse_project->ReadVideo(sparse_project->ReadDemo("000001")->id).has_value());
  EXPECT_EQ(Info(c)["poses"], Info(b)["poses"]);

  // JPEG images (some BOP datasets): no video either; the poses are imported.
  fs::remove_all(Scene("000002") / "rgb");
  fs::create_directories(Scene("000002") / "rgb");
  for (int f = 0; f < kFrames; ++f) WriteFile(Scene("000002") / "rgb" / (std::to_string(100000 + f).substr(1) + ".jpg"), "");
  fs::remove_all(Scene("000001") / "rgb");
  const std::string d = (dir_ / "jpg.db").string();
  const CommandResult jpg = ImportBop(d);
  ASSERT_EQ(jpg.code, 0) << jpg.err;
  EXPECT_EQ(jpg.err, "note: " + bop_.string() +
                         "/test/000002/rgb/ holds .jpg images: imported without video (an image sequence is PNG: "
                         "000000.png, 000001.png, ...)\n");
}

TEST_F(BopLayoutTest, StaticCameraPoseFromDemosJson) {
  // Many BOP datasets give no cam_R_w2c/cam_t_w2c: the table frame is unknown. Refused, naming the frame...
  const auto strip = [&] {
    for (const auto& id : kScenes) {
      json camera = json::parse(ReadFile(Scene(id) / "scene_camera.json"));
      for (auto& [key, entry] : camera.items()) entry.erase("cam_R_w2c"), entry.erase("cam_t_w2c");
      WriteFile(Scene(id) / "scene_camera.json", camera.dump());
    }
  };
  ExpectRefused([&](const std::string& db) { return ImportBop(db, {"--replace"}); },
                bop_.string() +
                    "/test/000001/scene_camera.json: frame \"0\": no cam_R_w2c/cam_t_w2c, so the camera's pose in the "
                    "table frame is unknown (give the scene a static camera pose, cam_R_w2c and cam_t_w2c, in "
                    "demos.json)",
                strip);
  // ... unless demos.json gives the scene's static camera pose (BOP's units: mm).
  const Eigen::Isometry3d X_CW = testing::MiniX_CW();
  json demos = json::parse(ReadFile(demos_));
  for (auto& [id, entry] : demos.items()) {
    entry["cam_R_w2c"] = RowMajor(X_CW.linear());
    entry["cam_t_w2c"] = Millimetres(X_CW.translation());
  }
  WriteFile(demos_, demos.dump());
  const std::string a = (dir_ / "bundle.db").string(), b = (dir_ / "bop.db").string();
  ASSERT_EQ(ImportBundle(a).code, 0);
  const CommandResult r = ImportBop(b);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Info(a), Info(b));
  ExpectSameTracks(a, b);
  // Given in both places: refused.
  MakeBopLayoutAgain();
  WriteFile(demos_, demos.dump());
  const CommandResult both = ImportBop((dir_ / "both.db").string());
  EXPECT_EQ(both.code, 1);
  EXPECT_EQ(both.err, "error: " + bop_.string() +
                          "/test/000001/scene_camera.json: frame \"0\": has cam_R_w2c/cam_t_w2c, and " + demos_ +
                          ": scene \"000001\" gives the scene a static camera pose too (give the camera pose in one "
                          "place)\n");
}

TEST_F(BopLayoutTest, ScenesWithoutAnEntryGetTheDefaults) {
  json demos = json::parse(ReadFile(demos_));
  demos.erase("000002");
  demos["1"] = demos["000001"];  // a scene named by its number
  demos.erase("000001");
  WriteFile(demos_, demos.dump());
  const std::string b = (dir_ / "bop.db").string();
  const CommandResult r = ImportBop(b);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "note: 1 scene of 2 not in " + demos_ + ": imported with fps 30, no task and no goal\n");
  const json listed = Demos(b);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0]["task"], "tomato_soup_can/pour/cracker_box/storage");
  EXPECT_EQ(listed[1]["demo"], "000002");
  EXPECT_EQ(listed[1]["task"], "");
  EXPECT_EQ(listed[1]["fps"], 30.0);
  EXPECT_EQ(listed[1]["frames"], kFrames);  // the highest im_id + 1
  EXPECT_TRUE(listed[1]["goal"].is_null());
  // Without --demos at all.
  const CommandResult none = ImportBop((dir_ / "none.db").string(), {}, false);
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(none.err, "note: no --demos: 2 scenes imported with fps 30, no task and no goal\n");
}

TEST_F(BopLayoutTest, RealResultsOnASubsampledSplitWithoutCameraPoses) {
  // YCB-Video's test split as BOP19 has it: scenes 48..59, only the target im_ids (75 a scene, sparse), a
  // scene_camera.json without cam_R_w2c/cam_t_w2c; the camera pose from demos.json; the real CNOS + MegaPose
  // results for the poses. Our domain has obj_ids 2, 4 and 13 of the file's 1..21.
  const std::string csv = ReadFile(fs::path(MOTIVE_SOURCE_DIR) / "tests" / "data" / "bop19-results" /
                                   "cnos-fastsammegapose_ycbv-test.csv");
  std::map<int, std::set<int>> ims, observed;      // scene → im_ids with a row; with a row of our objects
  std::map<int, std::set<std::pair<int, int>>> pairs;  // scene → (im_id, obj_id) of our objects
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    int scene = 0, im = 0, obj = 0;
    if (std::sscanf(line.c_str(), "%d,%d,%d,", &scene, &im, &obj) != 3) continue;
    ims[scene].insert(im);
    if (obj != 2 && obj != 4 && obj != 13) continue;
    observed[scene].insert(im);
    pairs[scene].insert({im, obj});
  }
  ASSERT_EQ(ims.size(), 12u);
  for (const auto& id : kScenes) fs::remove_all(Scene(id));
  const Eigen::Isometry3d X_CW = testing::MiniX_CW();
  json demos = json::object();
  for (const auto& [scene, list] : ims) {
    char id[16];
    std::snprintf(id, sizeof(id), "%06d", scene);
    json camera = json::object();
    for (const int im : list)
      camera[std::to_string(im)] = {{"cam_K", {1066.778, 0.0, 312.9869, 0.0, 1067.487, 241.3109, 0.0, 0.0, 1.0}},
                                    {"depth_scale", 0.1}};
    WriteFile(bop_ / "test" / id / "scene_camera.json", camera.dump());
    demos[std::to_string(scene)] = {{"fps", 30.0}, {"task", "ycbv"}, {"cam_R_w2c", RowMajor(X_CW.linear())},
                                    {"cam_t_w2c", Millimetres(X_CW.translation())}};
  }
  WriteFile(demos_, demos.dump());
  const std::string db = (dir_ / "ycbv.db").string();
  const CommandResult r = ImportBop(db, {"--poses", (fs::path(MOTIVE_SOURCE_DIR) / "tests" / "data" / "bop19-results" /
                                                     "cnos-fastsammegapose_ycbv-test.csv").string(),
                                         "--max-gap", "0", "--set", "filter_enabled=0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(" of obj_ids not in " + domain_ + " (1, 3, 5, 6,"), std::string::npos) << r.err;  // other YCB objects
  EXPECT_EQ(r.err.find("no rows for"), std::string::npos) << r.err;
  const json info = Info(db);
  ASSERT_EQ(info["per_demo"].size(), 12u);
  for (const auto& d : info["per_demo"]) {
    const int scene = std::stoi(d["demo"].get<std::string>());
    SCOPED_TRACE(d["demo"].get<std::string>());
    EXPECT_EQ(d["frames"], *ims[scene].rbegin() + 1);  // frames are im_ids
    EXPECT_EQ(d["observed_frames"], observed[scene].size());
    EXPECT_EQ(d["observed_poses"], pairs[scene].size());
    EXPECT_EQ(d["task"], "ycbv");
  }
}

TEST_F(BopLayoutTest, BadInputIsRefusedNamingTheFileAndKey) {
  const auto import = [&](const std::string& db) { return ImportBop(db, {"--replace"}); };
  const auto edit_demos = [&](const std::function<void(json&)>& edit) {
    return [this, edit] {
      json demos = json::parse(ReadFile(demos_));
      edit(demos);
      WriteFile(demos_, demos.dump());
    };
  };
  ExpectRefused(import, demos_ + ": scene \"000007\" is not a scene of test/ (no folder test/000007)",
                edit_demos([](json& d) { d["000007"] = {{"fps", 30}}; }));
  MakeBopLayoutAgain();
  ExpectRefused(import, demos_ + ": scene \"000001\": fps must be positive",
                edit_demos([](json& d) { d["000001"]["fps"] = -1; }));
  MakeBopLayoutAgain();
  ExpectRefused(import,
                demos_ + ": scene \"000002\": unknown key \"fsp\" (a scene's entry has fps, num_frames, task, goal, "
                         "blocking_object, video, cam_R_w2c and cam_t_w2c)",
                edit_demos([](json& d) { d["000002"]["fsp"] = 30; }));
  MakeBopLayoutAgain();
  ExpectRefused(import, demos_ + ": \"000001\" and \"1\" both name scene test/000001",
                edit_demos([](json& d) { d["1"] = d["000001"]; }));
  MakeBopLayoutAgain();
  ExpectRefused(import,
                demos_ + ": scene \"000001\": num_frames 20 leaves out frame \"29\" of test/000001/scene_camera.json "
                         "(frames are im_ids: num_frames must exceed the highest)",
                edit_demos([](json& d) { d["000001"]["num_frames"] = 20; }));
  MakeBopLayoutAgain();
  ExpectRefused(import, demos_ + ": scene \"000002\": goal[0] \"in_storage(toaster)\": toaster is not an object of "
                                 "domain.json",
                edit_demos([](json& d) { d["000002"]["goal"] = {"in_storage(toaster)"}; }));
  MakeBopLayoutAgain();
  // The split folder must exist.
  ExpectRefused([&](const std::string& db) {
    return RunInProcess({"import", bop_.string(), "--split", "val", "--domain", domain_, "--demos", demos_, "--db", db,
                         "--replace"});
  }, bop_.string() + "/val/: missing: a BOP dataset has one folder per scene under its split, val/", [] {});
  // The domain file is named as given.
  ExpectRefused(import, domain_ + ": missing", [&] { fs::remove(domain_); });
}

TEST_F(BopLayoutTest, UsageErrors) {
  const std::string db = (dir_ / "p.db").string();
  const CommandResult no_domain = RunInProcess({"import", bop_.string(), "--split", "test", "--db", db});
  EXPECT_EQ(no_domain.code, 2);
  EXPECT_NE(no_domain.err.find("import --split test: name the domain with --domain FILE"), std::string::npos)
      << no_domain.err;
  const CommandResult no_split = RunInProcess({"import", bundle_.string(), "--demos", demos_, "--db", db});
  EXPECT_EQ(no_split.code, 2);
  EXPECT_NE(no_split.err.find("import: --domain and --demos read a BOP dataset's split: give --split SPLIT too"),
            std::string::npos)
      << no_split.err;
  const CommandResult nested = RunInProcess({"import", bop_.string(), "--split", "../x", "--domain", domain_, "--db", db});
  EXPECT_EQ(nested.code, 2);
  // A BOP root imported as a bundle: the error says how to import it.
  const CommandResult plain = RunInProcess({"import", bop_.string(), "--db", db});
  EXPECT_EQ(plain.code, 1);
  EXPECT_EQ(plain.err, "error: " + bop_.string() +
                           "/domain.json: missing (this looks like a BOP dataset, with scenes under test/: import it "
                           "with --split test --domain FILE)\n");
  EXPECT_FALSE(fs::exists(db));
}

}  // namespace
}  // namespace motive
