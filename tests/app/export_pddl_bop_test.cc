// export pddl, plan and export bop as a user runs them: on two generated
// mockup-kitchen demos, imported from their tracker poses and reasoned, the goal goes to another kitchen and `plan` solves it;
// a goal the other kitchen cannot express fails naming the atom; poses go
// back to BOP files that read back as the stored poses.
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "common/suite_project.h"
#include "exporters/bundle_reader.h"
#include "samples/kitchen.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

const char* kOtherKitchen = R"js({
  "name": "kitchen_b",
  "table": {"min": [0.0, 0.0], "max": [2.0, 1.0]},
  "regions": {
    "counter": [[0.0, 0.0], [1.2, 0.0], [1.2, 0.4], [0.0, 0.4]],
    "shelf":   [[0.0, 0.7], [2.0, 0.7], [2.0, 1.0], [0.0, 1.0]],
    "hob_1":   [[1.4, 0.0], [1.7, 0.0], [1.7, 0.3], [1.4, 0.3]]
  },
  "region_predicates": {"in_workspace": ["counter"], "in_storage": ["shelf"], "on_stove": ["hob_1"]},
  "objects": {
    "cracker_box": {"obj_id": 2},
    "tomato_soup_can": {"obj_id": 4, "ingredient": true},
    "bowl": {"obj_id": 13, "container": true}
  }
})js";

class ExportCommands : public testing::SuiteProject<ExportCommands> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("export_cmds"));
    KitchenOptions options;
    options.out_dir = (*dir_ / "kitchen").string();
    options.max_demos = 2;  // both of the first task: the box belongs in storage
    options.no_video = true;
    GenerateKitchen(options);
    db_ = new std::string((*dir_ / "motive.db").string());
    testing::WriteFile(*dir_ / "other" / "domain.json", kOtherKitchen);
    // The tracker's poses have dropouts, so that some poses are interpolated.
    const CommandResult imported = RunInProcess({"import", options.out_dir, "--poses", "csv", "--db", *db_});
    ASSERT_EQ(imported.code, 0) << imported.err;
    const CommandResult reasoned = RunInProcess({"reason", "--all", "--db", *db_, "--set", "planner_iterations=300"});
    ASSERT_EQ(reasoned.code, 0) << reasoned.err;
  }
};

std::vector<std::string> RecognizedGoal(const std::string& db, const std::string& demo) {
  const CommandResult goal = RunInProcess({"goal", demo, "--db", db, "--json"});
  EXPECT_EQ(goal.code, 0) << goal.err;
  return json::parse(goal.out)["goal"].get<std::vector<std::string>>();
}

TEST_F(ExportCommands, PddlForAnotherKitchenIsSolvedByPlan) {
  const std::string out = (*dir_ / "pddl").string();
  const std::string state = (*dir_ / "state.json").string();
  testing::WriteFile(state, R"js({"format": "motive.state/1", "objects": {"bowl": {"region": "shelf"},
      "cracker_box": {"xy": [1.5, 0.1]}}})js");
  const CommandResult exported = RunInProcess({"export", "pddl", "000001", "--env",
                                               (*dir_ / "other" / "domain.json").string(), "--state", state, "-o", out,
                                               "--db", *db_});
  ASSERT_EQ(exported.code, 0) << exported.err;
  EXPECT_NE(exported.err.find("reaches the goal"), std::string::npos) << exported.err;
  ASSERT_TRUE(fs::exists(fs::path(out) / "domain.pddl"));
  ASSERT_TRUE(fs::exists(fs::path(out) / "problem.pddl"));
  const std::string problem = testing::ReadFile(fs::path(out) / "problem.pddl");
  EXPECT_NE(problem.find("(at bowl shelf)"), std::string::npos);
  EXPECT_NE(problem.find("(at cracker_box hob_1)"), std::string::npos);

  const CommandResult plan = RunInProcess({"plan", out, "--json"});
  ASSERT_EQ(plan.code, 0) << plan.err;
  const json j = json::parse(plan.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["length"].get<size_t>(), j["plan"].size());
  // Every recognized region goal names a move in the plan or already held:
  // the bowl starts on the shelf, so in_workspace(bowl) needs a move to the counter.
  const auto goal = RecognizedGoal(*db_, "000001");
  if (std::find(goal.begin(), goal.end(), "in_workspace(bowl)") != goal.end()) {
    bool moved = false;
    for (const auto& step : j["plan"]) moved = moved || step.get<std::string>().find("bowl shelf counter") != std::string::npos;
    EXPECT_TRUE(moved) << plan.out;
  }
  const CommandResult text = RunInProcess({"plan", out});
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("reach the goal"), std::string::npos) << text.out;

  // Written again: refused without --force, accepted with it.
  const std::vector<std::string> again = {"export", "pddl", "000001", "--env",
                                          (*dir_ / "other" / "domain.json").string(), "-o", out, "--db", *db_};
  const CommandResult refused = RunInProcess(again);
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  std::vector<std::string> forced = again;
  forced.push_back("--force");
  EXPECT_EQ(RunInProcess(forced).code, 0);
}

TEST_F(ExportCommands, GoalTheOtherKitchenCannotExpressFailsNamingTheAtom) {
  std::string kitchen = kOtherKitchen;
  const std::string storage = R"("in_storage": ["shelf"], )";
  kitchen.replace(kitchen.find(storage), storage.size(), "");
  testing::WriteFile(*dir_ / "no_storage" / "domain.json", kitchen);
  const auto goal = RecognizedGoal(*db_, "000001");
  const CommandResult r = RunInProcess({"export", "pddl", "000001", "--env",
                                        (*dir_ / "no_storage" / "domain.json").string(), "-o",
                                        (*dir_ / "pddl_refused").string(), "--db", *db_});
  const bool needs_storage = std::any_of(goal.begin(), goal.end(),
                                         [](const std::string& a) { return a.rfind("in_storage(", 0) == 0; });
  ASSERT_TRUE(needs_storage) << "the first task's goal puts the box into storage";
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("in_storage("), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(*dir_ / "pddl_refused" / "problem.pddl"));
}

TEST_F(ExportCommands, PlanWithoutAPlanExitsOneWithTheReason) {
  // Storage exists as a predicate but lists no region: in_storage(...) can be
  // written down but never achieved.
  std::string kitchen = kOtherKitchen;
  const std::string storage = R"("in_storage": ["shelf"])";
  kitchen.replace(kitchen.find(storage), storage.size(), R"("in_storage": [])");
  testing::WriteFile(*dir_ / "empty_storage" / "domain.json", kitchen);
  const fs::path out = *dir_ / "pddl_unreachable";
  const CommandResult exported = RunInProcess({"export", "pddl", "000002", "--env",
                                               (*dir_ / "empty_storage" / "domain.json").string(), "-o", out.string(),
                                               "--db", *db_});
  ASSERT_EQ(exported.code, 0) << exported.err;
  EXPECT_NE(exported.err.find("warning: no plan"), std::string::npos) << exported.err;
  const CommandResult plan = RunInProcess({"plan", out.string()});
  EXPECT_EQ(plan.code, 1);
  EXPECT_NE(plan.err.find("no action can achieve (in_storage cracker_box)"), std::string::npos) << plan.err;
  const CommandResult missing = RunInProcess({"plan", (*dir_ / "nowhere").string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("domain.pddl"), std::string::npos) << missing.err;
}

TEST_F(ExportCommands, BopFilesReadBackAsTheStoredPoses) {
  const fs::path out = *dir_ / "bop";
  const CommandResult r = RunInProcess({"export", "bop", "--all", "-o", out.string(), "--db", *db_});
  ASSERT_EQ(r.code, 0) << r.err;
  auto db = Database::Open(*db_, Database::Mode::kReadOnly);
  const Domain domain = db->ReadDomain();
  const auto demo = db->ReadDemo("000001");
  ASSERT_TRUE(demo);
  const DemoTracks stored = db->ReadTracks(demo->id);
  const fs::path folder = out / "demos" / "000001";
  const DemoCamera camera =
      ParseSceneCamera(testing::ReadFile(folder / "scene_camera.json"), "scene_camera.json", stored.num_frames);
  for (bool observed_only : {false, true}) {
    fs::path scene = folder / "scene_gt.json";
    if (observed_only) {
      const fs::path observed = *dir_ / "bop_observed";
      ASSERT_EQ(
          RunInProcess({"export", "bop", "000001", "--observed-only", "-o", observed.string(), "--db", *db_}).code, 0);
      scene = observed / "demos" / "000001" / "scene_gt.json";
    }
    const CameraFramePoses poses = ParseSceneGt(testing::ReadFile(scene), "scene_gt.json", stored.num_frames, domain);
    const DemoTracks back = ToWorldTracks(poses, nullptr, camera, domain, stored.fps);
    int interpolated = 0;
    for (const auto& track : stored.tracks) {
      for (int f = 0; f < stored.num_frames; ++f) {
        const PoseSample& s = track.samples[static_cast<size_t>(f)];
        const PoseSample& b = back.Find(track.obj_id)->samples[static_cast<size_t>(f)];
        interpolated += s.status == PoseStatus::kInterpolated ? 1 : 0;
        const bool exported = observed_only ? s.status == PoseStatus::kObserved : s.known();
        ASSERT_EQ(b.known(), exported) << track.obj_id << " " << f;
        if (exported) {
          EXPECT_LT((b.X_WO.translation() - s.X_WO.translation()).norm(), 1e-6);
        }
      }
    }
    EXPECT_GT(interpolated, 0) << "the tracker's dropouts are interpolated on import";
  }
  // The combined BOP19 results: a header and one row per known pose of both demos.
  int64_t known = 0;
  for (const auto& d : db->ReadAllDemos())
    for (const auto& track : db->ReadTracks(d.id).tracks)
      for (const auto& sample : track.samples) known += sample.known() ? 1 : 0;
  const std::string results = testing::ReadFile(out / "results.csv");
  EXPECT_EQ(results.rfind("scene_id,im_id,obj_id,score,R,t,time\n", 0), 0u);
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 1 + known);
  // Existing files are kept without --force.
  EXPECT_EQ(RunInProcess({"export", "bop", "--all", "-o", out.string(), "--db", *db_}).code, 1);
  // The other exports still work beside the new ones.
  EXPECT_EQ(RunInProcess({"export", "goals", "--db", *db_, "--format", "csv"}).code, 0);
}

}  // namespace
}  // namespace motive
