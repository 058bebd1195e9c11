// Import and info on tracker-like bundles (issue 14): symmetries declared in
// models_info.json, gross outliers the track filter rejects (stored as
// rejected, interpolated over, counted), the filter's parameters
// (--set filter_NAME=VALUE, stored per demo, a change refused unless
// --replace), objects absent from a scene (not missing poses), and the
// measured tracking noise in info.
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/mini_import_fixture.h"
#include "common/run_motive.h"
#include "common/sqlite_query.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <random>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::ReadFile;
using testing::RunInProcess;
using testing::WriteFile;

/// Everything a user could observe in a project file.
std::string TrackerFingerprint(const std::string& db_path) {
  if (!fs::exists(db_path)) return "<no file>";
  auto db = Database::Open(db_path, Database::Mode::kReadOnly);
  std::ostringstream s;
  s << (db->HasDomain() ? db->ReadDomainSha256() : "-") << "|" << db->NumPoses() << "|" << db->NumRejectedPoses();
  if (db->HasDomain())
    for (const auto& o : db->ReadDomain().objects) s << "|" << SymmetriesToJson(o.symmetries);
  for (const auto& demo : db->ReadAllDemos()) {
    s << "|" << demo.info.id << ":" << demo.source_sha256 << ":" << demo.track_filter_json;
    const auto tracks = db->ReadTracks(demo.id);
    for (const auto& t : tracks.tracks) {
      for (const auto& p : t.samples) s << (p.known() ? p.X_WO.translation().sum() : -7.0) << ",";
      for (const auto& r : t.rejected) s << "r" << r.frame << ",";
    }
  }
  return s.str();
}

std::string QueryFile(const std::string& db_path, const std::string& sql) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const std::string out = testing::QueryText(raw, sql);
  sqlite3_close(raw);
  return out;
}

/// Moves `obj_id`'s reported pose in `frames` of a demo's scene_gt.json by
/// `offset` (world frame, metres): a gross tracker error.
void Displace(const fs::path& scene_gt, int obj_id, const std::vector<int>& frames, const Eigen::Vector3d& offset) {
  json gt = json::parse(ReadFile(scene_gt));
  const Eigen::Matrix3d R_CW = testing::MiniX_CW().linear();
  for (int f : frames)
    for (auto& entry : gt[std::to_string(f)])
      if (entry["obj_id"] == obj_id) {
        const Eigen::Vector3d delta_mm = R_CW * offset * 1000.0;
        for (int k = 0; k < 3; ++k) entry["cam_t_m2c"][k] = entry["cam_t_m2c"][k].get<double>() + delta_mm(k);
      }
  WriteFile(scene_gt, gt.dump());
}

/// Drops `obj_id` from every frame of a demo's scene_gt.json: not in the scene.
void Remove(const fs::path& scene_gt, int obj_id) {
  json gt = json::parse(ReadFile(scene_gt));
  for (auto& [frame, list] : gt.items()) {
    json kept = json::array();
    for (const auto& entry : list)
      if (entry["obj_id"] != obj_id) kept.push_back(entry);
    list = kept;
  }
  WriteFile(scene_gt, gt.dump());
}

/// Declares the cylinders' and the box's symmetries as BOP datasets do.
void DeclareSymmetries(const fs::path& bundle) {
  json info = json::parse(ReadFile(bundle / "models/models_info.json"));
  info["4"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}};
  info["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}}};
  info["2"]["symmetries_discrete"] = {{-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
  WriteFile(bundle / "models/models_info.json", info.dump(2));
}

class TrackerOutput : public testing::MiniImportTest {
 protected:
  TrackerOutput() : MiniImportTest("tracker_output") {}
  json Info(bool noise = false) {
    std::vector<std::string> args = {"info", "--db", db_, "--json"};
    if (noise) args.push_back("--noise");
    const CommandResult r = RunInProcess(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }
};

TEST_F(TrackerOutput, SymmetriesAreImportedStoredAndShownByInfo) {
  DeclareSymmetries(bundle_);
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const Domain domain = db->ReadDomain();
    const ObjectModel* can = domain.FindObject("tomato_soup_can");
    ASSERT_NE(can, nullptr);
    ASSERT_EQ(can->symmetries.continuous.size(), 1u);
    EXPECT_TRUE(can->symmetries.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ()));
    const ObjectModel* box = domain.FindObject("cracker_box");
    ASSERT_EQ(box->symmetries.discrete.size(), 1u);
    EXPECT_TRUE(box->symmetries.discrete[0].linear().isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  }
  const json info = Info();
  ASSERT_EQ(info["object_list"].size(), 3u);
  for (const auto& o : info["object_list"]) {
    SCOPED_TRACE(o.dump());
    if (o["name"] == "cracker_box") {
      ASSERT_EQ(o["symmetries"]["symmetries_discrete"].size(), 1u);
      EXPECT_EQ(o["symmetries"]["symmetries_discrete"][0].size(), 16u);
      EXPECT_FALSE(o["symmetries"].contains("symmetries_continuous"));
    } else {
      EXPECT_EQ(o["symmetries"]["symmetries_continuous"][0]["axis"], json({0.0, 0.0, 1.0}));
      EXPECT_EQ(o["symmetries"]["symmetries_continuous"][0]["offset"], json({0.0, 0.0, 0.0}));
    }
    EXPECT_FALSE(o["symmetries_text"].get<std::string>().empty());
  }
  const CommandResult text = RunInProcess({"info", "--db", db_});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("symmetries"), std::string::npos) << text.out;

  // Imported again: nothing changes.
  const std::string before = TrackerFingerprint(db_);
  const CommandResult again = Import();
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 demos added, 0 replaced, 2 unchanged"), std::string::npos) << again.out;
  EXPECT_EQ(TrackerFingerprint(db_), before);
}

TEST_F(TrackerOutput, AProjectImportedBeforeSymmetriesWereReadGetsThemFromTheSameFiles) {
  DeclareSymmetries(bundle_);
  ASSERT_EQ(Import().code, 0);
  // As a version-2 project migrated to 3 holds them: none.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db_.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE objects SET symmetries = '{}'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  const CommandResult again = Import();
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("2 unchanged"), std::string::npos) << again.out;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadDomain().FindObject("bowl")->symmetries.continuous.size(), 1u);
}

TEST_F(TrackerOutput, GrossOutliersAreRejectedStoredAsRejectedAndInterpolatedOver) {
  // The resting bowl jumps 25 cm for two frames; the box is reported 30 cm
  // under the table once.
  Displace(bundle_ / "demos/000002/scene_gt.json", 13, {20, 21}, Eigen::Vector3d(0.25, 0.0, 0.0));
  Displace(bundle_ / "demos/000002/scene_gt.json", 2, {25}, Eigen::Vector3d(0.0, 0.0, -0.3));
  const CommandResult r = Import({"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["rejected"], 3) << r.out;
  EXPECT_EQ(summary["track_filter"]["filter_enabled"], 1.0) << r.out;

  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo("000002");
  ASSERT_TRUE(demo.has_value());
  const DemoTracks tracks = db->ReadTracks(demo->id);
  const ObjectTrack* bowl = tracks.Find(13);
  ASSERT_EQ(bowl->rejected.size(), 2u);
  EXPECT_EQ(bowl->rejected[0].frame, 20);
  EXPECT_EQ(bowl->rejected[1].frame, 21);
  EXPECT_FALSE(bowl->rejected[0].reason.empty());
  // As reported, not as believed.
  EXPECT_NEAR(bowl->rejected[0].X_WO.translation().x(), 0.8 + 0.25, 1e-6);
  for (int f : {20, 21}) {
    EXPECT_EQ(bowl->samples[static_cast<size_t>(f)].status, PoseStatus::kInterpolated) << f;
    EXPECT_NEAR(bowl->samples[static_cast<size_t>(f)].X_WO.translation().x(), 0.8, 1e-6) << f;
  }
  const ObjectTrack* box = tracks.Find(2);
  ASSERT_EQ(box->rejected.size(), 1u);
  EXPECT_EQ(box->rejected[0].frame, 25);
  EXPECT_EQ(box->samples[25].status, PoseStatus::kInterpolated);
  const PoseCounts counts = db->CountPoses(demo->id);
  EXPECT_EQ(counts.rejected, 3);
  EXPECT_EQ(counts.expected, 90);
  EXPECT_EQ(counts.observed, 86);  // 89 reported, 3 rejected
  EXPECT_EQ(db->CountPoses(db->ReadDemo("000001")->id).rejected, 0);
  EXPECT_EQ(QueryFile(db_, "SELECT COUNT(*) FROM pose_view WHERE status = 'rejected' AND demo = '000002'"), "3");
  EXPECT_EQ(QueryFile(db_, "SELECT rejected_poses FROM demo_view WHERE demo = '000002'"), "3");

  const json info = Info();
  EXPECT_EQ(info["rejected_poses"], 3);
  EXPECT_EQ(info["per_demo"][1]["rejected_poses"], 3);
  EXPECT_EQ(info["per_demo"][0]["rejected_poses"], 0);
  const CommandResult text = RunInProcess({"info", "--db", db_});
  EXPECT_NE(text.out.find("3 observations rejected as gross errors"), std::string::npos) << text.out;
}

TEST_F(TrackerOutput, ImportTextSaysHowManyObservationsWereRejected) {
  Displace(bundle_ / "demos/000001/scene_gt.json", 13, {12}, Eigen::Vector3d(0.0, 0.3, 0.0));
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1 observation rejected as gross errors"), std::string::npos) << r.out;
}

TEST_F(TrackerOutput, FilterParametersAreStoredAndAChangeIsRefusedUnlessReplace) {
  Displace(bundle_ / "demos/000002/scene_gt.json", 13, {20, 21}, Eigen::Vector3d(0.25, 0.0, 0.0));
  const CommandResult first = Import({"--set", "filter_outlier_sigmas=8", "--set", "filter_max_speed=2.5"});
  ASSERT_EQ(first.code, 0) << first.err;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const json stored = json::parse(db->ReadDemo("000001")->track_filter_json);
    EXPECT_EQ(stored["filter_outlier_sigmas"], 8.0);
    EXPECT_EQ(stored["filter_max_speed"], 2.5);
    EXPECT_EQ(stored["filter_enabled"], 1.0);
  }
  // The same files and the same parameters: nothing changes.
  const std::string before = TrackerFingerprint(db_);
  const CommandResult same = Import({"--set", "filter_max_speed=2.5", "--set", "filter_outlier_sigmas=8"});
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_NE(same.out.find("2 unchanged"), std::string::npos) << same.out;
  EXPECT_EQ(TrackerFingerprint(db_), before);

  // Other parameters: refused, naming the difference, the project unchanged.
  const CommandResult other = Import({"--set", "filter_enabled=0"});
  EXPECT_EQ(other.code, 1);
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1) << other.err;
  EXPECT_NE(other.err.find("demos/000001"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("track filter parameters differ"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("filter_enabled 1 then, 0 now"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("--replace"), std::string::npos) << other.err;
  EXPECT_EQ(TrackerFingerprint(db_), before);

  // With --replace: the unfiltered observations, the outliers kept as poses.
  const CommandResult replaced = Import({"--set", "filter_enabled=0", "--replace", "--json"});
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  const json summary = json::parse(replaced.out);
  EXPECT_EQ(summary["replaced"], 2);
  EXPECT_EQ(summary["rejected"], 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(json::parse(db->ReadDemo("000002")->track_filter_json)["filter_enabled"], 0.0);
  EXPECT_EQ(db->NumRejectedPoses(), 0);
  const DemoTracks tracks = db->ReadTracks(db->ReadDemo("000002")->id);
  EXPECT_EQ(tracks.Find(13)->samples[20].status, PoseStatus::kObserved);
}

TEST_F(TrackerOutput, ADemoImportedWithoutFilteringIsRefusedUnlessReplace) {
  ASSERT_EQ(Import().code, 0);
  // As a version-2 project holds it.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db_.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "UPDATE demos SET track_filter = '{}'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  const std::string before = TrackerFingerprint(db_);
  const CommandResult r = Import();
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("imported without track filtering"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--replace"), std::string::npos) << r.err;
  EXPECT_EQ(TrackerFingerprint(db_), before);
  EXPECT_EQ(Import({"--replace"}).code, 0);
}

TEST_F(TrackerOutput, BadFilterAssignmentsNameTheAssignmentAndChangeNothing) {
  const fs::path good = dir_ / "good";
  testing::WriteMiniBundle(good, 1);
  ASSERT_EQ(RunInProcess({"import", good.string(), "--db", db_}).code, 0);
  const std::string before = TrackerFingerprint(db_);
  struct Case {
    std::string assignment;
    int code;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"filter_bogus=1", 2, "unknown track filter parameter \"filter_bogus\""},
      {"beta=10", 2, "unknown track filter parameter \"beta\""},
      {"filter_max_speed", 2, "expected NAME=VALUE"},
      {"filter_outlier_sigmas=0", 2, "--set filter_outlier_sigmas=0"},
      {"filter_fit_half_window=2.5", 2, "--set filter_fit_half_window=2.5"},
      {"filter_max_speed=fast", 2, "--set filter_max_speed=fast"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.assignment);
    const CommandResult r = Import({"--set", c.assignment});
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--set " + c.assignment), std::string::npos) << r.err;
    // A usage error: its line, and the one that points to import's help.
    EXPECT_EQ(r.err.rfind("motive: --set " + c.assignment, 0), 0u) << r.err;
    EXPECT_NE(r.err.find("\nRun 'motive import --help' for usage.\n"), std::string::npos) << r.err;
    EXPECT_EQ(TrackerFingerprint(db_), before);
    const std::string fresh = (dir_ / "fresh.db").string();
    EXPECT_NE(RunInProcess({"import", bundle_.string(), "--db", fresh, "--set", c.assignment}).code, 0);
    EXPECT_FALSE(fs::exists(fresh));
  }
}

TEST_F(TrackerOutput, AnObjectAbsentFromASceneIsNotMissingPoses) {
  Remove(bundle_ / "demos/000002/scene_gt.json", 13);
  ASSERT_EQ(Import().code, 0);
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const auto demo = db->ReadDemo("000002");
    const PoseCounts counts = db->CountPoses(demo->id);
    EXPECT_EQ(counts.objects_present, 2);
    EXPECT_EQ(counts.expected, 60);
    EXPECT_EQ(counts.observed, 59);
    EXPECT_EQ(db->ReadPresentObjects(demo->id), (std::vector<int>{2, 4}));
    EXPECT_EQ(db->ReadTracks(demo->id).FindPresent(13), nullptr);
  }
  const json info = Info();
  EXPECT_EQ(info["per_demo"][0]["absent"], json::array());
  EXPECT_EQ(info["per_demo"][1]["absent"], json({"bowl"}));
  EXPECT_NEAR(info["per_demo"][1]["missing_pose_fraction"].get<double>(), 1.0 / 60.0, 1e-12);
  EXPECT_NEAR(info["missing_pose_fraction"].get<double>(), 2.0 / 150.0, 1e-12);
  for (const auto& o : info["object_list"])
    EXPECT_EQ(o["demos_present"], o["name"] == "bowl" ? 1 : 2) << o.dump();
  const CommandResult text = RunInProcess({"info", "--db", db_});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("bowl"), std::string::npos);
  const CommandResult ls = RunInProcess({"ls", "demos", "--db", db_, "--json"});
  ASSERT_EQ(ls.code, 0) << ls.err;
  EXPECT_NEAR(json::parse(ls.out)[1]["missing_pose_fraction"].get<double>(), 1.0 / 60.0, 1e-12);
}

// FORMATS.md: a scene holding a subset of the domain's objects imports and
// evaluates (with the absent ones counted as missing, every demo had a third
// of its poses missing and eval refused: "0 task(s) with usable demos").
TEST_F(TrackerOutput, AProjectWhoseScenesHoldASubsetOfTheObjectsEvaluates) {
  fs::remove_all(bundle_);
  testing::WriteMiniBundle(bundle_, 4);
  for (const char* demo : {"000001", "000002", "000003", "000004"})
    Remove(bundle_ / "demos" / demo / "scene_gt.json", 13);
  for (const char* demo : {"000003", "000004"}) {
    json d = json::parse(ReadFile(bundle_ / "demos" / demo / "demo.json"));
    d["task"] = "other/task";
    WriteFile(bundle_ / "demos" / demo / "demo.json", d.dump());
  }
  ASSERT_EQ(Import().code, 0);
  const CommandResult r = RunInProcess(
      {"eval", "--db", db_, "--methods", "final-state", "--splits", "1", "--format", "json", "--jobs", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["left_out"]["missing_poses"], 0) << r.out;
}

TEST_F(TrackerOutput, InfoReportsTheTrackingNoiseMeasuredAtRest) {
  fs::remove_all(bundle_);
  testing::WriteMiniBundle(bundle_, 2, 120);
  // The resting can's reported positions scatter by 3 mm per axis.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise_mm(0.0, 3.0);
  for (const char* demo : {"000001", "000002"}) {
    const fs::path file = bundle_ / "demos" / demo / "scene_gt.json";
    json gt = json::parse(ReadFile(file));
    for (auto& [frame, list] : gt.items())
      for (auto& entry : list)
        if (entry["obj_id"] == 4)
          for (int k = 0; k < 3; ++k) entry["cam_t_m2c"][k] = entry["cam_t_m2c"][k].get<double>() + noise_mm(rng);
    WriteFile(file, gt.dump());
  }
  ASSERT_EQ(Import().code, 0);
  for (const auto& o : Info()["object_list"]) EXPECT_FALSE(o.contains("noise")) << "only with --noise";
  const json info = Info(true);
  bool seen = false;
  for (const auto& o : info["object_list"]) {
    ASSERT_TRUE(o["noise"].contains("position_sigma_mm")) << o.dump();
    ASSERT_TRUE(o["noise"].contains("rotation_sigma_deg")) << o.dump();
    if (o["name"] != "tomato_soup_can") continue;
    seen = true;
    EXPECT_EQ(o["noise"]["demos_measured"], 2) << o.dump();
    ASSERT_TRUE(o["noise"]["position_sigma_mm"].is_number()) << o.dump();
    EXPECT_NEAR(o["noise"]["position_sigma_mm"].get<double>(), 3.0, 1.0) << o.dump();
  }
  EXPECT_TRUE(seen);
  const CommandResult text = RunInProcess({"info", "--db", db_, "--noise"});
  EXPECT_NE(text.out.find("noise σ mm"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace motive
