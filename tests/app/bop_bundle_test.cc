// `export bop` writes a bundle that `motive import` reads back as the
// project it came from: import(export(P)) has P's poses with their statuses
// (observed, interpolated, rejected with their reasons, corrected by hand), scores, cameras,
// demo metadata and domain, and reasons to the same decisions. Bad
// pose_status.json files are refused naming the file, the key and the frame.
#include "common/files.h"
#include "common/run_motive.h"
#include "common/suite_project.h"
#include "samples/kitchen.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

class BopBundle : public testing::SuiteProject<BopBundle> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("bop_bundle"));
    KitchenOptions options;
    options.out_dir = (*dir_ / "kitchen").string();
    options.max_demos = 2;
    options.no_video = true;
    options.outliers = 0.03;  // gross errors, so that some observations are rejected
    options.dropout = 0.08;   // gaps, so that some poses are interpolated
    GenerateKitchen(options);
    db_ = new std::string((*dir_ / "p.db").string());
    const CommandResult imported = RunInProcess({"import", options.out_dir, "--poses", "csv", "--db", *db_});
    ASSERT_EQ(imported.code, 0) << imported.err;
    // Corrections by hand, which the bundle keeps too.
    for (const std::vector<std::string>& edit :
         {std::vector<std::string>{"pose", "set", "000001", "cracker_box", "--frame", "5", "--xyz", "0.5,0.3,0.05"},
          {"pose", "interpolate", "000001", "sugar_box", "--frames", "100-110"},
          {"pose", "reject", "000001", "bowl", "--frames", "50-52"}}) {
      std::vector<std::string> args = edit;
      args.insert(args.end(), {"--db", *db_});
      const CommandResult corrected = RunInProcess(args);
      ASSERT_EQ(corrected.code, 0) << corrected.err;
    }
    const CommandResult exported =
        RunInProcess({"export", "bop", "--all", "-o", (*dir_ / "bundle").string(), "--db", *db_});
    ASSERT_EQ(exported.code, 0) << exported.err;
  }

  /// The bundle copied to `name`, for a test that damages it.
  static fs::path CopyOfBundle(const std::string& name) {
    const fs::path copy = *dir_ / name;
    fs::remove_all(copy);
    fs::copy(*dir_ / "bundle", copy, fs::copy_options::recursive);
    return copy;
  }
};

TEST_F(BopBundle, ImportsAsTheProjectItCameFrom) {
  const std::string back = (*dir_ / "back.db").string();
  const CommandResult imported =
      RunInProcess({"import", (*dir_ / "bundle").string(), "--poses", "csv", "--db", back});
  ASSERT_EQ(imported.code, 0) << imported.err;
  auto p = Database::Open(*db_, Database::Mode::kReadOnly);
  auto q = Database::Open(back, Database::Mode::kReadOnly);

  // The domain: objects, their flags, symmetries and meshes (written as PLY in mm, float precision).
  const Domain dp = p->ReadDomain(), dq = q->ReadDomain();
  EXPECT_EQ(dp.name, dq.name);
  EXPECT_EQ(dp.regions.size(), dq.regions.size());
  ASSERT_EQ(dp.objects.size(), dq.objects.size());
  for (size_t i = 0; i < dp.objects.size(); ++i) {
    const ObjectModel &a = dp.objects[i], &b = dq.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.obj_id, b.obj_id);
    EXPECT_EQ(a.ingredient, b.ingredient);
    EXPECT_EQ(a.container, b.container);
    EXPECT_NEAR(a.diameter, b.diameter, 1e-6) << a.name;
    EXPECT_EQ(a.symmetries.continuous.size(), b.symmetries.continuous.size()) << a.name;
    EXPECT_EQ(a.symmetries.discrete.size(), b.symmetries.discrete.size()) << a.name;
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size()) << a.name;
    ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size()) << a.name;
    for (size_t v = 0; v < a.mesh.vertices.size(); ++v)
      ASSERT_LT((a.mesh.vertices[v] - b.mesh.vertices[v]).norm(), 1e-6) << a.name << " vertex " << v;
  }

  int64_t interpolated = 0, rejected = 0, corrected = 0;
  const auto demos = p->ReadAllDemos();
  ASSERT_EQ(demos.size(), 2u);
  for (const auto& demo : demos) {
    const auto other = q->ReadDemo(demo.info.id);
    ASSERT_TRUE(other) << demo.info.id;
    // demo.json's metadata, the image size and the track filter the statuses came from.
    EXPECT_EQ(other->info.fps, demo.info.fps);
    EXPECT_EQ(other->info.num_frames, demo.info.num_frames);
    EXPECT_EQ(other->info.task, demo.info.task);
    EXPECT_EQ(other->info.goal, demo.info.goal);
    EXPECT_EQ(other->info.has_goal, demo.info.has_goal);
    EXPECT_EQ(other->info.blocking_object, demo.info.blocking_object);
    EXPECT_EQ(other->width, demo.width);
    EXPECT_EQ(other->height, demo.height);
    EXPECT_EQ(json::parse(other->track_filter_json), json::parse(demo.track_filter_json));
    const DemoCamera cp = p->ReadCamera(demo.id), cq = q->ReadCamera(other->id);
    ASSERT_EQ(cp.frames.size(), cq.frames.size());
    for (size_t f = 0; f < cp.frames.size(); ++f) {
      EXPECT_LT((cp.frames[f].K - cq.frames[f].K).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((cp.frames[f].X_CW.matrix() - cq.frames[f].X_CW.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
    // Every pose, with its status and score; every rejected observation, with its reason.
    const DemoTracks tp = p->ReadTracks(demo.id), tq = q->ReadTracks(other->id);
    ASSERT_EQ(tp.num_frames, tq.num_frames);
    for (const auto& track : tp.tracks) {
      const ObjectTrack* twin = tq.Find(track.obj_id);
      ASSERT_NE(twin, nullptr);
      for (size_t f = 0; f < track.samples.size(); ++f) {
        const PoseSample &a = track.samples[f], &b = twin->samples[f];
        ASSERT_EQ(static_cast<int>(a.status), static_cast<int>(b.status)) << track.obj_id << " frame " << f;
        ASSERT_EQ(a.corrected, b.corrected) << track.obj_id << " frame " << f;
        interpolated += a.status == PoseStatus::kInterpolated ? 1 : 0;
        corrected += a.corrected ? 1 : 0;
        if (!a.known()) continue;
        EXPECT_NEAR(a.score, b.score, 1e-9) << track.obj_id << " frame " << f;
        EXPECT_LT((a.X_WO.matrix() - b.X_WO.matrix()).cwiseAbs().maxCoeff(), 1e-6) << track.obj_id << " frame " << f;
      }
      ASSERT_EQ(track.rejected.size(), twin->rejected.size()) << track.obj_id;
      for (size_t r = 0; r < track.rejected.size(); ++r) {
        EXPECT_EQ(track.rejected[r].frame, twin->rejected[r].frame);
        EXPECT_EQ(track.rejected[r].reason, twin->rejected[r].reason);
        EXPECT_NEAR(track.rejected[r].score, twin->rejected[r].score, 1e-9);
        EXPECT_LT((track.rejected[r].X_WO.matrix() - twin->rejected[r].X_WO.matrix()).cwiseAbs().maxCoeff(), 1e-6);
        ++rejected;
      }
    }
  }
  EXPECT_GT(interpolated, 0) << "the tracker's gaps were interpolated in P";
  EXPECT_GT(rejected, 0) << "the tracker's gross errors were rejected in P";
  EXPECT_EQ(corrected, 1 + 11) << "the pose set by hand and the 11 interpolated by hand";
  // The import says so, and importing the same bundle again changes nothing.
  EXPECT_NE(imported.out.find(std::to_string(rejected) + " observations rejected"), std::string::npos) << imported.out;
  const CommandResult again = RunInProcess({"import", (*dir_ / "bundle").string(), "--poses", "csv", "--db", back});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("0 demos added, 0 replaced, 2 unchanged"), std::string::npos) << again.out;
}

TEST_F(BopBundle, ReasonsToTheSameDecisions) {
  const std::string back = (*dir_ / "reasoned.db").string();
  ASSERT_EQ(RunInProcess({"import", (*dir_ / "bundle").string(), "--poses", "csv", "--db", back}).code, 0);
  json decisions[2];
  int k = 0;
  for (const std::string& db : {*db_ + ".copy", back}) {
    if (k == 0) fs::copy_file(*db_, db, fs::copy_options::overwrite_existing);
    const CommandResult reasoned = RunInProcess({"reason", "--all", "--db", db, "--set", "planner_iterations=300"});
    ASSERT_EQ(reasoned.code, 0) << reasoned.err;
    const CommandResult exported = RunInProcess({"export", "decisions", "--db", db});
    ASSERT_EQ(exported.code, 0) << exported.err;
    decisions[k++] = json::parse(exported.out);
  }
  ASSERT_EQ(decisions[0]["demos"].size(), 2u);
  for (size_t d = 0; d < 2; ++d) {
    const json& a = decisions[0]["demos"][d];
    const json& b = decisions[1]["demos"][d];
    // The poses come back to 1e-10 m and the meshes to float precision: the same decisions, their costs
    // equal to far below a millimetre.
    EXPECT_EQ(a["demo"], b["demo"]);
    ASSERT_EQ(a["segments"].size(), b["segments"].size()) << a["demo"];
    for (size_t i = 0; i < a["segments"].size(); ++i) {
      const json &x = a["segments"][i], &y = b["segments"][i];
      for (const char* key : {"object", "start_frame", "end_frame", "decision", "intended", "task_predicates"})
        EXPECT_EQ(x[key], y[key]) << a["demo"] << " segment " << i << " " << key;
      if (x["margin"].is_number()) {
        EXPECT_NEAR(x["margin"].get<double>(), y["margin"].get<double>(), 1e-6);
      }
      EXPECT_NEAR(x["observed_cost"].get<double>(), y["observed_cost"].get<double>(), 1e-9);
    }
    EXPECT_EQ(a["goal"], b["goal"]) << a["demo"];
  }
}

TEST_F(BopBundle, WritesDomainModelsAndDemoFiles) {
  const fs::path bundle = *dir_ / "bundle";
  for (const char* file : {"domain.json", "models/models_info.json", "camera.json", "results.csv",
                           "demos/000001/demo.json", "demos/000001/pose_status.json", "demos/000001/scene_gt.json",
                           "demos/000001/scene_camera.json", "demos/000001/poses.csv"})
    EXPECT_TRUE(fs::is_regular_file(bundle / file)) << file;
  const json domain = testing::ReadJson(bundle / "domain.json");
  for (const auto& [name, object] : domain["objects"].items()) {
    char mesh[32];
    std::snprintf(mesh, sizeof(mesh), "models/obj_%06d.ply", object["obj_id"].get<int>());
    EXPECT_TRUE(fs::is_regular_file(bundle / mesh)) << name;
    EXPECT_FALSE(object.contains("mesh")) << name << ": meshes are found by obj_id";
  }
  const json status = testing::ReadJson(bundle / "demos" / "000001" / "pose_status.json");
  EXPECT_EQ(status["format"], "motive.pose_status/1");
  // --observed-only writes a plain bundle: its import filters and interpolates again.
  const fs::path observed = *dir_ / "observed";
  ASSERT_EQ(RunInProcess({"export", "bop", "--all", "--observed-only", "-o", observed.string(), "--db", *db_}).code, 0);
  EXPECT_FALSE(fs::exists(observed / "demos" / "000001" / "pose_status.json"));
  EXPECT_TRUE(fs::is_regular_file(observed / "domain.json"));
  EXPECT_EQ(RunInProcess({"import", observed.string(), "--db", (*dir_ / "observed.db").string()}).code, 0);
}

/// `import` of a bundle whose pose_status.json says `text`: refused with `message`, the project unchanged.
void ExpectRefused(const fs::path& bundle, const std::string& db, const std::string& text, const std::string& message) {
  testing::WriteFile(bundle / "demos" / "000001" / "pose_status.json", text);
  const CommandResult r = RunInProcess({"import", bundle.string(), "--poses", "csv", "--db", db});
  EXPECT_EQ(r.code, 1) << text;
  EXPECT_EQ(r.err, "error: " + bundle.string() + "/demos/000001/pose_status.json: " + message + "\n") << text;
  EXPECT_FALSE(fs::exists(db)) << "a failed import leaves no project behind";
}

TEST_F(BopBundle, RefusesAPoseStatusFileThatDoesNotFitThePoses) {
  const fs::path bundle = CopyOfBundle("damaged");
  const fs::path folder = bundle / "demos" / "000001";
  const std::string db = (*dir_ / "damaged.db").string();
  const int num_frames = testing::ReadJson(folder / "demo.json")["num_frames"].get<int>();
  // An object of demo 000001 with an observation rejected inside a gap that was interpolated over.
  const json status = testing::ReadJson(folder / "pose_status.json");
  std::string obj_id;
  int covered = -1, covered_index = -1, first_interpolated = -1;
  for (const auto& [id, entry] : status["objects"].items()) {
    if (!entry.contains("rejected") || !entry.contains("interpolated") || !obj_id.empty()) continue;
    for (size_t r = 0; r < entry["rejected"].size(); ++r)
      for (const auto& range : entry["interpolated"]) {
        const json& frame = entry["rejected"][r]["frame"];
        if (covered < 0 && frame >= range[0] && frame <= range[1]) {
          covered = frame.get<int>();
          covered_index = static_cast<int>(r);
        }
      }
    if (covered >= 0) {
      obj_id = id;
      first_interpolated = entry["interpolated"][0][0].get<int>();
    }
  }
  ASSERT_FALSE(obj_id.empty()) << "an object with a rejected observation interpolated over";
  const std::string object = "objects.\"" + obj_id + "\"";
  const std::string head = R"({"format": "motive.pose_status/1", "objects": {")" + obj_id + R"(": )";
  ExpectRefused(bundle, db, R"({"format": "motive.pose_status/9"})",
                "format \"motive.pose_status/9\" is not one this motive reads (motive.pose_status/1)");
  ExpectRefused(bundle, db, head + R"({"interpolated": [[3, 2]]}}})",
                object + ".interpolated[0]: first frame 3 is after last 2");
  ExpectRefused(bundle, db, head + R"({"interpolated": [[0, 100000]]}}})",
                object + ".interpolated[0][1] is frame 100000, outside 0.." + std::to_string(num_frames - 1) +
                    " (num_frames " + std::to_string(num_frames) + " in demo.json)");
  ExpectRefused(bundle, db, R"({"format": "motive.pose_status/1", "objects": {"77": {}}})",
                "objects.\"77\": unknown obj_id (not in domain.json)");
  // A rejected observation where the pose file has a pose the statuses leave observed.
  json without = status;
  without["objects"][obj_id].erase("interpolated");
  ExpectRefused(bundle, db, without.dump(),
                object + ".rejected[" + std::to_string(covered_index) + "]: frame " + std::to_string(covered) +
                    " also has an observed pose in poses.csv");
  // An interpolated frame without a pose in the pose file: its row taken out of poses.csv.
  std::string csv, line;
  std::istringstream in(testing::ReadFile(folder / "poses.csv"));
  const std::string row = "1," + std::to_string(first_interpolated) + "," + obj_id + ",";
  while (std::getline(in, line))
    if (line.rfind(row, 0) != 0) csv += line + "\n";
  testing::WriteFile(folder / "poses.csv", csv);
  ExpectRefused(bundle, db, status.dump(),
                object + ".interpolated[0]: frame " + std::to_string(first_interpolated) + " has no pose in poses.csv");
}

TEST(BopBundleVideo, CopiesTheVideoThatImportsAgain) {
  const fs::path dir = testing::MakeTempDir("bop_bundle_video");
  KitchenOptions options;
  options.out_dir = (dir / "kitchen").string();
  options.max_demos = 1;
  options.width = 64;
  options.height = 48;
  GenerateKitchen(options);
  const std::string db = (dir / "p.db").string();
  ASSERT_EQ(RunInProcess({"import", options.out_dir, "--db", db}).code, 0);
  const fs::path bundle = dir / "bundle";
  const CommandResult exported = RunInProcess({"export", "bop", "000001", "-o", bundle.string(), "--db", db});
  ASSERT_EQ(exported.code, 0) << exported.err;
  EXPECT_NE(exported.err.find("1 video)"), std::string::npos) << exported.err;
  EXPECT_EQ(testing::ReadFile(bundle / "demos" / "000001" / "rgb.mp4"),
            testing::ReadFile(fs::path(options.out_dir) / "demos" / "000001" / "rgb.mp4"));
  EXPECT_EQ(testing::ReadJson(bundle / "demos" / "000001" / "demo.json")["video"], "rgb.mp4");
  const std::string back = (dir / "back.db").string();
  const CommandResult imported = RunInProcess({"import", bundle.string(), "--db", back});
  ASSERT_EQ(imported.code, 0) << imported.err;
  auto q = Database::Open(back, Database::Mode::kReadOnly);
  const auto demo = q->ReadDemo("000001");
  ASSERT_TRUE(demo);
  const auto video = q->ReadVideo(demo->id);
  ASSERT_TRUE(video);
  EXPECT_EQ(video->width, 64);
  EXPECT_EQ(video->frame_count, demo->info.num_frames);
  // --no-video leaves it out; a video gone since the import is refused, naming it, and nothing is written.
  const fs::path without = dir / "without";
  ASSERT_EQ(RunInProcess({"export", "bop", "000001", "--no-video", "-o", without.string(), "--db", db}).code, 0);
  EXPECT_FALSE(fs::exists(without / "demos" / "000001" / "rgb.mp4"));
  EXPECT_FALSE(testing::ReadJson(without / "demos" / "000001" / "demo.json").contains("video"));
  const fs::path video_file = fs::path(options.out_dir) / "demos" / "000001" / "rgb.mp4";
  fs::rename(video_file, dir / "moved.mp4");
  const fs::path gone = dir / "gone";
  const CommandResult refused = RunInProcess({"export", "bop", "000001", "-o", gone.string(), "--db", db});
  EXPECT_EQ(refused.code, 1);
  EXPECT_EQ(refused.err, "error: export bop: demo 000001: its video " + fs::weakly_canonical(video_file).string() +
                             " is gone (export bop --no-video leaves the videos out)\n");
  EXPECT_FALSE(fs::exists(gone));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motive
