// motive import on a hand-built bundle: what lands in the store, idempotence,
// and every kind of bad input: exit code 1, one line naming the file and the
// frame/line/key, and the project file exactly as it was.
#include "app/cli.h"
#include "common/hostile_ply.h"
#include "common/mini_bundle.h"
#include "common/mini_import_fixture.h"
#include "common/run_motive.h"
#include "store/database.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::EditJson;
using testing::ReadFile;
using testing::RunInProcess;
using testing::WriteFile;

/// Everything a user could observe in a project file.
std::string ImportFingerprint(const std::string& db_path) {
  if (!fs::exists(db_path)) return "<no file>";
  auto db = Database::Open(db_path, Database::Mode::kReadOnly);
  std::ostringstream s;
  s << (db->HasDomain() ? db->ReadDomainSha256() : "-") << "|" << db->NumPoses() << "|" << db->NumRuns();
  for (const auto& demo : db->ReadAllDemos()) {
    s << "|" << demo.info.id << ":" << demo.source_sha256 << ":" << demo.pose_source;
    const auto tracks = db->ReadTracks(demo.id);
    for (const auto& t : tracks.tracks)
      for (const auto& p : t.samples) s << (p.known() ? p.X_WO.translation().sum() : -7.0) << ",";
  }
  return s.str();
}

class ImportTest : public testing::MiniImportTest {
 protected:
  ImportTest() : MiniImportTest("import") {}
};

TEST_F(ImportTest, ImportsDomainDemosAndWorldFramePoses) {
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 demos added"), std::string::npos) << r.out;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const Domain domain = db->ReadDomain();
  ASSERT_EQ(domain.objects.size(), 3u);
  EXPECT_NEAR(domain.objects[0].size.z(), 0.21, 1e-6);  // mm → m
  const auto demos = db->ReadAllDemos();
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[0].info.goal, (std::vector<std::string>{"in_storage(cracker_box)", "in_workspace(bowl)"}));
  EXPECT_EQ(demos[0].width, 640);
  const DemoTracks tracks = db->ReadTracks(demos[0].id);
  const ObjectTrack* box = tracks.Find(2);
  ASSERT_NE(box, nullptr);
  // X_WO = X_CW⁻¹ · X_CO recovers the world positions the bundle was made from.
  EXPECT_TRUE(box->samples[20].X_WO.translation().isApprox(testing::MiniPosition(2, 20, 30), 1e-9))
      << box->samples[20].X_WO.translation().transpose();
  EXPECT_TRUE(box->samples[20].X_WO.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9));
  // Frame 7 of the can was not observed: interpolated and flagged.
  const ObjectTrack* can = tracks.Find(4);
  EXPECT_EQ(can->samples[7].status, PoseStatus::kInterpolated);
  EXPECT_EQ(can->samples[8].status, PoseStatus::kObserved);
  const PoseCounts counts = db->CountPoses(demos[0].id);
  EXPECT_EQ(counts.expected, 90);
  EXPECT_EQ(counts.observed, 89);
  EXPECT_EQ(counts.interpolated, 1);
}

TEST_F(ImportTest, ReimportChangesNothingAndNewDemosAreAdded) {
  ASSERT_EQ(Import().code, 0);
  const std::string before = ImportFingerprint(db_);
  const CommandResult again = Import();
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 demos added, 0 replaced, 2 unchanged"), std::string::npos) << again.out;
  EXPECT_EQ(ImportFingerprint(db_), before);
  testing::WriteMiniBundle(dir_ / "bigger", 3);
  const CommandResult more = RunInProcess({"import", (dir_ / "bigger").string(), "--db", db_});
  ASSERT_EQ(more.code, 0) << more.err;
  EXPECT_NE(more.out.find("1 demo added, 0 replaced, 2 unchanged"), std::string::npos) << more.out;
}

TEST_F(ImportTest, ChangedDemoIsRefusedUnlessReplace) {
  ASSERT_EQ(Import().code, 0);
  const std::string before = ImportFingerprint(db_);
  auto demo = nlohmann::json::parse(ReadFile(bundle_ / "demos/000002/demo.json"));
  demo["task"] = "changed";
  WriteFile(bundle_ / "demos/000002/demo.json", demo.dump());
  const CommandResult refused = Import();
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("demos/000002"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--replace"), std::string::npos) << refused.err;
  EXPECT_EQ(ImportFingerprint(db_), before);
  const CommandResult replaced = Import({"--replace"});
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  EXPECT_NE(replaced.out.find("1 replaced"), std::string::npos) << replaced.out;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadDemo("000002")->info.task, "changed");
}

TEST_F(ImportTest, CsvPosesAreUsedOnRequest) {
  const CommandResult r = Import({"--poses", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo("000001");
  EXPECT_EQ(demo->pose_source, "csv");
  const DemoTracks tracks = db->ReadTracks(demo->id);
  EXPECT_NEAR(tracks.Find(2)->samples[3].score, 0.9, 1e-12);
}

TEST_F(ImportTest, VideoMetadataIsStoredAndFrameCountChecked) {
  const fs::path video = bundle_ / "demos/000001/rgb.mp4";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0, cv::Size(64, 48));
    ASSERT_TRUE(writer.isOpened());
    for (int f = 0; f < 30; ++f) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(f, 2 * f, 3 * f)));
  }
  ASSERT_EQ(Import().code, 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo("000001");
  const auto record = db->ReadVideo(demo->id);
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->frame_count, 30);
  EXPECT_EQ(record->width, 64);
  EXPECT_EQ(demo->width, 64);  // the video's size wins over camera.json
  EXPECT_EQ(record->sha256.size(), 64u);
}

// A demo whose video is a folder of PNG frames, rgb/000000.png, ...
TEST_F(ImportTest, AnImageSequenceIsTheDemosVideo) {
  const fs::path frames = bundle_ / "demos/000001/rgb";
  fs::create_directories(frames);
  for (int f = 0; f < 30; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    ASSERT_TRUE(cv::imwrite((frames / name).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(f, 2 * f, 3 * f))));
  }
  ASSERT_EQ(Import().code, 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo("000001");
  const auto record = db->ReadVideo(demo->id);
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->codec, "images");
  EXPECT_EQ(record->frame_count, 30);
  EXPECT_EQ(record->width, 64);
  EXPECT_EQ(record->height, 48);
  EXPECT_EQ(demo->width, 64);
}

TEST_F(ImportTest, ForeignProjectFileIsRefusedUntouched) {
  WriteFile(db_, "not a database at all, definitely not SQLite, but long enough to look like a file......");
  const std::string before = ReadFile(db_);
  const CommandResult r = Import();
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(db_), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(db_), before);
}

// ------------------------------------------------------------- bad input

struct BadInputCase {
  std::string name;
  std::function<void(const fs::path& bundle)> damage;
  std::vector<std::string> expected;  // substrings of the error line
  std::vector<std::string> extra_args = {};
};

void ReplaceInFile(const fs::path& path, const std::string& from, const std::string& to) {
  std::string text = ReadFile(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  WriteFile(path, text);
}

// A demo's ground truth (goal, blocking_object) is checked against the
// domain: the error is one line naming the file, the key and the atom.
TEST_F(ImportTest, GroundTruthOutsideTheDomainIsRefusedWithOneLine) {
  const fs::path demo = bundle_ / "demos/000002/demo.json";
  const std::string good_demo = ReadFile(demo);
  const std::string root = bundle_.string() + "/";
  const struct {
    std::function<void(nlohmann::json&)> edit;
    std::string line;
  } cases[] = {
      {[](auto& j) { j["goal"].push_back("in_storage(cracker_box"); },
       "demos/000002/demo.json: goal[2] \"in_storage(cracker_box\": malformed atom: expected name(arg) or name(a,b)"},
      {[](auto& j) { j["goal"].push_back("in_storage(toaster)"); },
       "demos/000002/demo.json: goal[2] \"in_storage(toaster)\": toaster is not an object of domain.json"},
      {[](auto& j) { j["blocking_object"] = "toaster"; },
       "demos/000002/demo.json: blocking_object \"toaster\" is not an object of domain.json"},
  };
  ASSERT_EQ(Import().code, 0);  // an existing project
  const std::string bytes_before = ReadFile(db_);
  const std::string fresh = (dir_ / "fresh.db").string();
  for (const auto& c : cases) {
    WriteFile(demo, good_demo);
    EditJson(demo, c.edit);
    for (const std::string& db : {db_, fresh}) {
      const CommandResult r = RunInProcess({"import", bundle_.string(), "--db", db, "--replace"});
      EXPECT_EQ(r.code, 1) << c.line;
      EXPECT_EQ(r.err, "error: " + root + c.line + "\n");
      EXPECT_EQ(r.out, "");
    }
    EXPECT_TRUE(ReadFile(db_) == bytes_before) << c.line << ": the project file's bytes changed";
    EXPECT_FALSE(fs::exists(fresh)) << c.line;
  }
}

TEST_F(ImportTest, AGoalAtomListedTwiceCountsOnce) {
  EditJson(bundle_ / "demos/000001/demo.json", [](auto& j) {
    j["goal"] = {"in_workspace(bowl)", "in_storage(cracker_box)", "in_workspace(bowl)"};
  });
  const CommandResult r = Import();
  ASSERT_EQ(r.code, 0) << r.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadDemo("000001")->info.goal,
            (std::vector<std::string>{"in_storage(cracker_box)", "in_workspace(bowl)"}));
}

std::vector<BadInputCase> BadInputCases() {
  const std::string gt = "demos/000002/scene_gt.json";
  return {
      {"json_does_not_parse", [](const fs::path& b) { WriteFile(b / "demos/000002/demo.json", "{\"fps\": 30,"); },
       {"demos/000002/demo.json", "JSON does not parse"}},
      {"missing_required_field",
       [](const fs::path& b) { EditJson(b / "demos/000002/demo.json", [](auto& j) { j.erase("num_frames"); }); },
       {"demos/000002/demo.json", "missing required field \"num_frames\""}},
      {"wrong_type",
       [](const fs::path& b) { EditJson(b / "demos/000002/demo.json", [](auto& j) { j["fps"] = "thirty"; }); },
       {"demos/000002/demo.json", "fps must be a number, found string"}},
      {"wrong_array_length",
       [gt](const fs::path& b) {
         EditJson(b / gt, [](auto& j) { j["17"][0]["cam_R_m2c"].erase(0); });
       },
       {gt, "frame \"17\", obj_id 2: cam_R_m2c has 8 numbers, expected 9"}},
      {"not_finite",
       [gt](const fs::path& b) {
         const std::string text = ReadFile(b / gt);
         // JSON has no NaN literal: an overflowing number is how Inf arrives.
         auto j = nlohmann::json::parse(text);
         std::string t = j["3"][0]["cam_t_m2c"].dump();
         ReplaceInFile(b / gt, t, "[1e999,0,1500]");
       },
       {gt, "number 1e999 is not finite, at line 1, column"}},
      {"nan_in_csv",
       [](const fs::path& b) { ReplaceInFile(b / "demos/000002/poses.csv", "2,5,2,0.9,", "2,5,2,nan,"); },
       {"demos/000002/poses.csv", "line 17", "score is not a finite number"},
       {"--poses", "csv"}},
      {"rotation_not_orthonormal",
       [gt](const fs::path& b) { EditJson(b / gt, [](auto& j) { j["4"][1]["cam_R_m2c"][0] = 1.01; }); },
       {gt, "frame \"4\", obj_id 4", "cam_R_m2c is not a rotation"}},
      {"unknown_obj_id",
       [gt](const fs::path& b) { EditJson(b / gt, [](auto& j) { j["9"][2]["obj_id"] = 77; }); },
       {gt, "frame \"9\", obj_id 77: unknown obj_id"}},
      {"duplicate_demo_id",
       [](const fs::path& b) { fs::copy(b / "demos/000002", b / "demos/2", fs::copy_options::recursive); },
       {"duplicate demo id", "000002"}},
      {"frame_key_out_of_range",
       [gt](const fs::path& b) { EditJson(b / gt, [](auto& j) { j["30"] = j["29"]; }); },
       {gt, "frame \"30\" is outside 0..29"}},
      {"csv_wrong_field_count",
       [](const fs::path& b) { ReplaceInFile(b / "demos/000002/poses.csv", "2,5,2,0.9,", "2,5,2,0.9,extra,"); },
       {"demos/000002/poses.csv", "line 17: 8 fields, expected 7"},
       {"--poses", "csv"}},
      {"video_does_not_open",
       [](const fs::path& b) { WriteFile(b / "demos/000002/rgb.mp4", "garbage, not a video"); },
       {"demos/000002/rgb.mp4", "video does not open"}},
      {"video_frame_count_differs",
       [](const fs::path& b) {
         cv::VideoWriter w((b / "demos/000002/rgb.mp4").string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0,
                           cv::Size(64, 48));
         for (int f = 0; f < 12; ++f) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
       },
       {"demos/000002/rgb.mp4", "video has 12 frames, demo.json says num_frames 30"}},
      {"image_sequence_does_not_open",
       [](const fs::path& b) { WriteFile(b / "demos/000002/rgb/000000.png", "garbage, not a picture"); },
       {"demos/000002/rgb", "image sequence does not open"}},
      {"image_sequence_frame_count_differs",
       [](const fs::path& b) {
         fs::create_directories(b / "demos/000002/rgb");
         for (int f = 0; f < 7; ++f) {
           char name[32];
           std::snprintf(name, sizeof name, "%06d.png", f);
           cv::imwrite((b / "demos/000002/rgb" / name).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
         }
       },
       {"demos/000002/rgb", "video has 7 frames, demo.json says num_frames 30"}},
      {"path_leaves_demo_folder",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["video"] = "../000001/rgb.mp4"; });
       },
       {"demos/000002/demo.json", "video \"../000001/rgb.mp4\" leaves its folder"}},
      {"mesh_does_not_load",
       [](const fs::path& b) { WriteFile(b / "models/obj_000004.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n"); },
       {"models/obj_000004.ply", "mesh does not load"}},
      {"mesh_is_the_hanging_ply_of_the_issue",
       [](const fs::path& b) { WriteFile(b / "models/obj_000004.ply", testing::HangingPlyBytes()); },
       {"models/obj_000004.ply: mesh does not load: line 4: expected comment, element, property or end_header"}},
      {"symmetry_axis_zero",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json",
                  [](auto& j) { j["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 0}}, {"offset", {0, 0, 0}}}}; });
       },
       {"models/models_info.json: obj_id 13: symmetries_continuous[0].axis is zero"}},
      {"symmetry_axis_not_three_numbers",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) { j["4"]["symmetries_continuous"] = {{{"axis", {0, 1}}}}; });
       },
       {"models/models_info.json", "obj_id 4: symmetries_continuous[0].axis has 2 numbers, expected 3"}},
      {"symmetry_discrete_not_a_rotation",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) {
           j["2"]["symmetries_discrete"] = {{1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
         });
       },
       {"models/models_info.json", "obj_id 2: symmetries_discrete[0] (its 3×3 part) is not a rotation"}},
      {"symmetry_discrete_bad_last_row",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) {
           j["2"]["symmetries_discrete"] = {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}};
         });
       },
       {"models/models_info.json", "obj_id 2: symmetries_discrete[0]: the last row is 0 0 1 1, expected 0 0 0 1"}},
      {"symmetries_not_an_array",
       [](const fs::path& b) {
         EditJson(b / "models/models_info.json", [](auto& j) { j["13"]["symmetries_discrete"] = "none"; });
       },
       {"models/models_info.json", "obj_id 13: symmetries_discrete must be an array"}},
      {"goal_atom_does_not_parse",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"].push_back("in_storage(cracker_box"); });
       },
       {"demos/000002/demo.json: goal[2] \"in_storage(cracker_box\": malformed atom: expected name(arg) or name(a,b)"}},
      {"goal_atom_names_an_unknown_object",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"].push_back("in_storage(toaster)"); });
       },
       {"demos/000002/demo.json: goal[2] \"in_storage(toaster)\": toaster is not an object of domain.json"}},
      {"goal_atom_outside_the_vocabulary",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"][0] = "cooked(bowl)"; });
       },
       {"demos/000002/demo.json: goal[0] \"cooked(bowl)\": bowl is not an ingredient in domain.json"}},
      {"goal_atom_with_an_unknown_predicate",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"][1] = "on_table(bowl)"; });
       },
       {"demos/000002/demo.json: goal[1] \"on_table(bowl)\": on_table is not a predicate of domain.json"}},
      {"goal_atom_with_a_newline",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"][1] = "in_storage(\nbowl)"; });
       },
       {"demos/000002/demo.json: goal[1] \"in_storage(\\nbowl)\": malformed atom: unexpected character byte 0x0A"}},
      {"goal_entry_not_a_string",
       [](const fs::path& b) { EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"].push_back(7); }); },
       {"demos/000002/demo.json: goal[2] must be a string, found number"}},
      {"goal_not_an_array",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["goal"] = "in_storage(cracker_box)"; });
       },
       {"demos/000002/demo.json: goal must be an array of atoms, found string"}},
      {"blocking_object_unknown",
       [](const fs::path& b) {
         EditJson(b / "demos/000002/demo.json", [](auto& j) { j["blocking_object"] = "toaster"; });
       },
       {"demos/000002/demo.json: blocking_object \"toaster\" is not an object of domain.json"}},
      {"blocking_object_empty",
       [](const fs::path& b) { EditJson(b / "demos/000002/demo.json", [](auto& j) { j["blocking_object"] = ""; }); },
       {"demos/000002/demo.json: blocking_object is empty (name an object of domain.json, or leave the key out)"}},
      {"object_name_not_an_atom_name",
       [](const fs::path& b) {
         EditJson(b / "domain.json", [](auto& j) {
           j["objects"]["big bowl"] = j["objects"]["bowl"];
           j["objects"].erase("bowl");
         });
       },
       {"domain.json: objects: \"big bowl\" is not an object name: letters, digits"}},
      {"region_predicate_named_like_a_built_in",
       [](const fs::path& b) {
         EditJson(b / "domain.json", [](auto& j) { j["region_predicates"]["in"] = {"storage"}; });
       },
       {"domain.json: region_predicates.in: \"in\" is the built-in predicate in(X,C)"}},
      {"region_not_simple",
       [](const fs::path& b) {
         EditJson(b / "domain.json", [](auto& j) {
           j["regions"]["storage"] = {{0.3, 0.55}, {0.9, 0.8}, {0.9, 0.55}, {0.3, 0.8}};  // a bow tie
         });
       },
       {"domain.json", "regions.storage: polygon is not simple"}},
  };
}

class BadInputTest : public ImportTest, public ::testing::WithParamInterface<BadInputCase> {};

TEST_P(BadInputTest, FailsWithOneClearLineAndLeavesTheProjectAsItWas) {
  // A project that already holds a good import of demo 000001 only.
  const fs::path good = dir_ / "good";
  testing::WriteMiniBundle(good, 1);
  ASSERT_EQ(RunInProcess({"import", good.string(), "--db", db_}).code, 0);
  const std::string before = ImportFingerprint(db_);
  const std::string bytes_before = ReadFile(db_);

  GetParam().damage(bundle_);
  std::vector<std::string> args = {"import", bundle_.string(), "--db", db_};
  args.insert(args.end(), GetParam().extra_args.begin(), GetParam().extra_args.end());
  const CommandResult r = RunInProcess(args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& part : GetParam().expected) EXPECT_NE(r.err.find(part), std::string::npos) << "want \"" << part << "\" in: " << r.err;
  EXPECT_EQ(ImportFingerprint(db_), before);
  EXPECT_TRUE(ReadFile(db_) == bytes_before) << "the project file's bytes changed";

  // And into a project file that does not exist yet: none is created.
  const std::string fresh = (dir_ / "fresh.db").string();
  args[3] = fresh;
  EXPECT_EQ(RunInProcess(args).code, 1);
  EXPECT_FALSE(fs::exists(fresh));
}

/// Every file directly in `folder`, by name, with its bytes.
std::map<std::string, std::string> FilesIn(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file()) files[entry.path().filename().string()] = ReadFile(entry.path());
  return files;
}

// The hostile-mesh issue: a mesh whose header never ends made import spin
// forever in assimp. Now it ends at once with one line naming the mesh, and
// neither the project file (byte for byte, its -wal and -shm included) nor
// the folder changes.
TEST_F(ImportTest, TheHangingMeshOfTheIssueFailsAtOnceAndTouchesNoProjectFile) {
  const fs::path good = dir_ / "good";
  testing::WriteMiniBundle(good, 1);
  ASSERT_EQ(RunInProcess({"import", good.string(), "--db", db_}).code, 0);
  const auto before = FilesIn(dir_);
  ASSERT_EQ(before.count("motive.db"), 1u);

  WriteFile(bundle_ / "models/obj_000004.ply", testing::HangingPlyBytes());
  const auto start = std::chrono::steady_clock::now();
  const CommandResult r = Import();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(bundle_.string() + "/models/obj_000004.ply: mesh does not load: line 4: "), std::string::npos)
      << r.err;
  EXPECT_LT(seconds, 5.0);
  EXPECT_EQ(FilesIn(dir_), before);

  const std::string fresh = (dir_ / "fresh.db").string();
  EXPECT_EQ(RunInProcess({"import", bundle_.string(), "--db", fresh}).code, 1);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(FilesIn(dir_), before);
}

INSTANTIATE_TEST_SUITE_P(Import, BadInputTest, ::testing::ValuesIn(BadInputCases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace motive
