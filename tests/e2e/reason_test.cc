// The method end to end on a small generated sample: import, reason,
// explain, goal, export; incremental re-runs and determinism.
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "samples/kitchen.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Cat;
using testing::CommandResult;
using testing::RunInProcess;

class ReasonE2E : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("reason_e2e"));
    KitchenOptions options;
    options.out_dir = (*dir_ / "kitchen").string();
    options.demos_per_task = 1;
    options.max_demos = 3;
    options.no_video = true;
    GenerateKitchen(options);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  std::string NewDb(const std::string& name) {
    const std::string db = (*dir_ / name).string();
    fs::remove(db);
    EXPECT_EQ(RunInProcess({"import", (*dir_ / "kitchen").string(), "--db", db}).code, 0);
    return db;
  }
  static fs::path* dir_;
};
fs::path* ReasonE2E::dir_ = nullptr;

const std::vector<std::string> kFast = {"--set", "planner_iterations=400"};

TEST_F(ReasonE2E, ReasonStoresARunWithADecisionPerSegmentAndAGoalPerDemo) {
  const std::string db = NewDb("a.db");
  const CommandResult r = RunInProcess(Cat({"reason", "--all", "--db", db, "--json"}, kFast));
  ASSERT_EQ(r.code, 0) << r.err;
  const json report = json::parse(r.out);
  EXPECT_FALSE(report["reused_run"].get<bool>());
  EXPECT_GT(report["segments_recomputed"].get<int>(), 0);
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  const auto run = store->ReadLatestRun("ours");
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ(run->seed, 1u);
  EXPECT_EQ(json::parse(run->params_json)["planner_iterations"].get<double>(), 400.0);
  for (const auto& demo : store->ReadAllDemos()) {
    const auto segments = store->ReadSegments(demo.id);
    EXPECT_GE(segments.size(), 3u) << demo.info.id;  // at least: blocker, pour, bowl to the stove
    EXPECT_EQ(store->ReadDecisions(run->id, demo.id).size(), segments.size());
    const auto goal = store->ReadGoal(run->id, demo.id);
    ASSERT_TRUE(goal.has_value());
    EXPECT_FALSE(goal->atoms.empty());
  }
  EXPECT_TRUE(store->CheckIntegrity().empty());
}

TEST_F(ReasonE2E, SameConfigurationRecomputesNothingAndANewSeedStartsANewRun) {
  const std::string db = NewDb("b.db");
  ASSERT_EQ(RunInProcess(Cat({"reason", "--all", "--db", db}, kFast)).code, 0);
  const CommandResult again = RunInProcess(Cat({"reason", "--all", "--db", db, "--json"}, kFast));
  ASSERT_EQ(again.code, 0) << again.err;
  const json report = json::parse(again.out);
  EXPECT_TRUE(report["reused_run"].get<bool>());
  EXPECT_EQ(report["segments_recomputed"].get<int>(), 0);
  EXPECT_EQ(report["planner_queries"].get<int>(), 0);
  const CommandResult other = RunInProcess(Cat({"reason", "--all", "--db", db, "--seed", "2", "--json"}, kFast));
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(json::parse(other.out)["run"], report["run"]);
}

TEST_F(ReasonE2E, SameSeedGivesAByteIdenticalDecisionsExport) {
  const std::string db1 = NewDb("c1.db");
  const std::string db2 = NewDb("c2.db");
  ASSERT_EQ(RunInProcess(Cat({"reason", "--all", "--db", db1, "--jobs", "1"}, kFast)).code, 0);
  ASSERT_EQ(RunInProcess(Cat({"reason", "--all", "--db", db2, "--jobs", "2"}, kFast)).code, 0);
  const CommandResult e1 = RunInProcess({"export", "decisions", "--db", db1});
  const CommandResult e2 = RunInProcess({"export", "decisions", "--db", db2});
  ASSERT_EQ(e1.code, 0) << e1.err;
  EXPECT_EQ(e1.out, e2.out);
  const json decisions = json::parse(e1.out);
  EXPECT_EQ(decisions["format"], "motive.decisions/1");
  ASSERT_EQ(decisions["demos"].size(), 3u);
  const json& segment = decisions["demos"][0]["segments"][0];
  for (const char* key : {"index", "start_frame", "end_frame", "object", "task_predicates", "unblocks",
                          "observed_cost", "hypotheses", "decision", "intended", "margin"})
    EXPECT_TRUE(segment.contains(key)) << key;
  const CommandResult csv = RunInProcess({"export", "decisions", "--db", db1, "--format", "csv"});
  ASSERT_EQ(csv.code, 0);
  EXPECT_EQ(csv.out.rfind("run,method,demo,task,goal,index", 0), 0u) << csv.out.substr(0, 80);
}

TEST_F(ReasonE2E, ExplainAndGoalAnswerInWordsAndJson) {
  const std::string db = NewDb("d.db");
  ASSERT_EQ(RunInProcess(Cat({"reason", "--all", "--db", db}, kFast)).code, 0);
  const CommandResult words = RunInProcess({"explain", "000001", "0", "--db", db});
  ASSERT_EQ(words.code, 0) << words.err;
  EXPECT_NE(words.out.find("Demo 000001, segment 0:"), std::string::npos) << words.out;
  EXPECT_NE(words.out.find("Decision:"), std::string::npos) << words.out;
  const CommandResult j = RunInProcess({"explain", "000001", "0", "--db", db, "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const json segment = json::parse(j.out);
  EXPECT_EQ(segment["demo"], "000001");
  EXPECT_EQ(segment["index"], 0);
  const CommandResult goal = RunInProcess({"goal", "000001", "--db", db, "--json"});
  ASSERT_EQ(goal.code, 0) << goal.err;
  const json g = json::parse(goal.out);
  EXPECT_TRUE(g["true_goal"].is_array());
  EXPECT_TRUE(g["goal"].is_array());
}

TEST_F(ReasonE2E, BadRequestsFailCleanlyAndChangeNothing) {
  const std::string db = NewDb("e.db");
  CommandResult r = RunInProcess({"explain", "000001", "0", "--db", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("has no segments yet"), std::string::npos) << r.err;
  r = RunInProcess({"goal", "000001", "--db", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no complete run"), std::string::npos) << r.err;
  r = RunInProcess({"reason", "--demo", "999999", "--db", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no demo \"999999\""), std::string::npos) << r.err;
  // Usage errors (exit 2): a parameter out of its range or unknown, no demo named.
  r = RunInProcess({"reason", "--all", "--db", db, "--set", "beta=-3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("beta"), std::string::npos) << r.err;
  r = RunInProcess({"reason", "--all", "--db", db, "--set", "no_such_param=1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_param"), std::string::npos) << r.err;
  r = RunInProcess({"reason", "--db", db});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--all"), std::string::npos) << r.err;
  r = RunInProcess({"reason", "--all", "--demo", "000001", "--db", db});
  EXPECT_EQ(r.code, 2) << r.err;
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  EXPECT_EQ(store->NumRuns(), 0);
  for (const auto& demo : store->ReadAllDemos()) EXPECT_TRUE(store->ReadSegments(demo.id).empty());
}

TEST_F(ReasonE2E, ExportRefusesToOverwriteWithoutForce) {
  const std::string db = NewDb("f.db");
  ASSERT_EQ(RunInProcess(Cat({"reason", "--all", "--db", db}, kFast)).code, 0);
  const std::string out = (*dir_ / "decisions.json").string();
  testing::WriteFile(out, "precious");
  CommandResult r = RunInProcess({"export", "decisions", "--db", db, "-o", out});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(testing::ReadFile(out), "precious");
  r = RunInProcess({"export", "decisions", "--db", db, "-o", out, "--force"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(testing::ReadFile(out))["format"], "motive.decisions/1");
}

}  // namespace
}  // namespace motive
