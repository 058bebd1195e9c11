// motive eval and the baselines through `motive reason --method`, on a small
// generated sample: 24 tasks with one demo each.
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "store/database.h"
#include "tests/app/kitchen_project.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sqlite3.h>

#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::RunInProcess;

class EvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("eval");
    db_ = testing::TwentyFourTaskProject(dir_);
  }
  std::vector<std::string> Args(std::vector<std::string> args) const {
    args.insert(args.end(), {"--db", db_, "--set", "planner_iterations=300", "--jobs", "2"});
    return args;
  }
  fs::path dir_;
  std::string db_;
};

TEST_F(EvalTest, PrintsTheTableForAllSixMethodsAndDrawsTheChart) {
  const std::string chart = (dir_ / "chart.png").string();
  const auto r = RunInProcess(Args({"eval", "--splits", "2", "--chart", chart}));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"Final State", "Task Pred.", "RNN", "DGM", "Ours w/o m", "Ours"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name << " missing from\n" << r.out;
  EXPECT_NE(r.out.find("F1_blk"), std::string::npos);
  EXPECT_NE(r.out.find("2 splits of the tasks (seed 0): 12 for training, 12 for testing; 24 demos"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("left out:"), std::string::npos);
  const cv::Mat image = cv::imread(chart);
  ASSERT_FALSE(image.empty()) << chart;
  EXPECT_GT(image.cols, 400);
  // A second run refuses to overwrite the chart without --force.
  const auto again = RunInProcess(Args({"eval", "--splits", "1", "--methods", "final-state", "--chart", chart}));
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
}

TEST_F(EvalTest, JsonFollowsTheFormat) {
  const auto r = RunInProcess(Args({"eval", "--splits", "3", "--seed", "5", "--methods", "task-predicates,final-state,dgm",
                                    "--format", "json"}));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "motive.eval/1");
  EXPECT_EQ(j["splits"], 3);
  EXPECT_EQ(j["train_tasks"], 12);
  EXPECT_EQ(j["test_tasks"], 12);
  EXPECT_EQ(j["seed"], 5);
  ASSERT_EQ(j["methods"].size(), 3u);
  for (const char* m : {"final-state", "task-predicates", "dgm"}) {
    const auto& entry = j["methods"][m];
    for (const char* metric : {"precision", "recall", "f1", "f1_blk", "success"}) {
      ASSERT_TRUE(entry.contains(metric)) << m << " " << metric;
      EXPECT_GE(entry[metric].get<double>(), 0.0);
      EXPECT_LE(entry[metric].get<double>(), 1.0);
    }
    EXPECT_EQ(entry["per_split"].size(), 3u);
  }
  // Final State keeps every atom of the last frame, so it never misses one.
  EXPECT_DOUBLE_EQ(j["methods"]["final-state"]["recall"].get<double>(), 1.0);
  // Every split cuts the 24 tasks in halves.
  for (const auto& split : j["task_splits"]) {
    EXPECT_EQ(split["train"].size(), 12u);
    EXPECT_EQ(split["test"].size(), 12u);
  }
  // Same seed, same numbers.
  const auto again = RunInProcess(Args({"eval", "--splits", "3", "--seed", "5", "--methods", "dgm,task-predicates,final-state",
                                        "--format", "json"}));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["methods"], j["methods"]);
}

TEST_F(EvalTest, RefusesUnknownMethods) {
  const auto r = RunInProcess(Args({"eval", "--methods", "ours,oracle"}));
  EXPECT_EQ(r.code, 2) << "a usage error";
  EXPECT_NE(r.err.find("oracle"), std::string::npos) << r.err;
}

TEST_F(EvalTest, ReasonRunsABaselineAndExportsItsDecisions) {
  const auto r = RunInProcess(Args({"reason", "--all", "--method", "dgm", "--json"}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dgm: trained on 24 demos"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["training_demos"], 24);
  const std::string run = std::to_string(report["run"].get<int64_t>());
  const auto exported = RunInProcess({"export", "decisions", "--db", db_, "--run", run});
  ASSERT_EQ(exported.code, 0) << exported.err;
  const auto j = nlohmann::json::parse(exported.out);
  EXPECT_EQ(j["run"]["method"], "dgm");
  EXPECT_TRUE(j["run"]["params"]["learned"].contains("counts"));
  ASSERT_EQ(j["demos"].size(), 24u);
  EXPECT_FALSE(j["demos"][0]["goal"].empty());
  EXPECT_FALSE(j["demos"][0]["segments"].empty());

  // The rnn trains on the tasks named, and its runs export goals without segments.
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const std::string task = db->ReadAllDemos().front().info.task;
  db.reset();
  const auto rnn = RunInProcess(Args({"reason", "--demo", "000001", "--method", "rnn", "--train-tasks", task, "--json"}));
  ASSERT_EQ(rnn.code, 0) << rnn.err;
  EXPECT_NE(rnn.err.find("rnn: trained on 1 demo"), std::string::npos) << rnn.err;
  EXPECT_NE(rnn.err.find("--train-tasks"), std::string::npos) << rnn.err;
  const auto rnn_export = RunInProcess({"export", "goals", "--db", db_, "--run",
                                        std::to_string(nlohmann::json::parse(rnn.out)["run"].get<int64_t>())});
  ASSERT_EQ(rnn_export.code, 0) << rnn_export.err;
  EXPECT_EQ(nlohmann::json::parse(rnn_export.out)["demos"].size(), 1u);
  const auto bad = RunInProcess(Args({"reason", "--all", "--method", "rnn", "--train-tasks", "no/such/task"}));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("no/such/task"), std::string::npos) << bad.err;
}

// A project whose stored ground truth the domain does not have (imported by
// a motive that did not check it): eval refuses it at once, naming the demo.
TEST_F(EvalTest, GroundTruthOutsideTheDomainIsRefusedBeforeAnyWork) {
  std::string demo;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    demo = db->ReadAllDemos().front().info.id;
  }
  const auto update = [&](const std::string& set) {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db_.c_str(), &raw), SQLITE_OK);
    const std::string sql = "UPDATE demos SET " + set + " WHERE name = '" + demo + "'";
    EXPECT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
    sqlite3_close(raw);
  };
  const std::string prefix = "error: eval: demo " + demo + ": ";
  const std::string advice = " (correct its demo.json and import it again with --replace)\n";
  update("blocking_object = 'toaster'");
  auto r = RunInProcess(Args({"eval", "--splits", "1", "--methods", "final-state"}));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, prefix + "blocking object 'toaster' is not an object of domain mockup_kitchen" + advice);
  update("goal = '[\"in_storage(cracker_box\"]'");
  r = RunInProcess(Args({"eval", "--splits", "1", "--methods", "final-state"}));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err,
            prefix + "goal atom 'in_storage(cracker_box': malformed atom: expected name(arg) or name(a,b)" + advice);
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace motive
