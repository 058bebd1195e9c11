// The store's queries for which run covers a demo: the newest complete run
// with a goal or decisions for it (ReadLatestRunCovering, filtered by method),
// and the demos a run covers (ReadRunDemoNames).
#include "store/database.h"

#include "common/mini_bundle.h"
#include "common/one_box_domain.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

DemoRecord Demo(const std::string& name) {
  DemoRecord demo = testing::StoredDemoRecord(name, 50);
  demo.source_sha256 = "abc" + name;
  return demo;
}

int64_t NewRun(Database& db, const std::string& method, const std::string& status = "complete") {
  RunRecord run;
  run.method = method;
  run.seed = 1;
  run.program_version = "test";
  run.status = status;
  return db.WriteRun(run);
}

class RunCoverageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = Database::Open((testing::MakeTempDir("run_coverage") / "p.db").string());
    Transaction tx(*db_);
    db_->WriteDomain(testing::OneBoxDomain(), "{}", "sha");
    for (const char* name : {"000002", "000001", "000003"}) {
      const int64_t id = db_->WriteDemo(Demo(name));
      demo_[name] = id;
      db_->ReplaceAutomaticSegments(id, {{0, 2, 10, 20}});
      segment_[name] = db_->ReadSegments(id).at(0).id;
    }
    tx.Commit();
  }
  void Decide(int64_t run, const std::string& demo) {
    SegmentDecision d;
    d.decision = "task";
    db_->WriteDecision(run, segment_[demo], 1, d, {segment_[demo]});
  }
  int64_t Latest(const std::string& demo, RunCoverage coverage, const std::string& method = "") {
    const auto run = db_->ReadLatestRunCovering(demo.empty() ? 0 : demo_[demo], coverage, method);
    return run ? run->id : 0;
  }

  std::unique_ptr<Database> db_;
  std::map<std::string, int64_t> demo_, segment_;
};

TEST_F(RunCoverageTest, TheNewestCompleteRunWithWhatTheCommandNeeds) {
  Transaction tx(*db_);
  const int64_t ours = NewRun(*db_, "ours");          // decisions and goals of 000001 and 000002
  const int64_t goals = NewRun(*db_, "final-state");  // goals only, of 000001
  const int64_t failed = NewRun(*db_, "ours", "failed");
  const int64_t other = NewRun(*db_, "ours");  // decisions and goal of 000002
  for (const char* demo : {"000001", "000002"}) {
    Decide(ours, demo);
    db_->WriteGoal(ours, demo_[demo], {});
  }
  db_->WriteGoal(goals, demo_["000001"], {"a"});
  Decide(failed, "000001");
  db_->WriteGoal(failed, demo_["000001"], {});
  Decide(other, "000002");
  db_->WriteGoal(other, demo_["000002"], {});
  tx.Commit();

  EXPECT_EQ(Latest("000001", RunCoverage::kAny), goals);
  EXPECT_EQ(Latest("000001", RunCoverage::kGoal), goals);
  EXPECT_EQ(Latest("000001", RunCoverage::kDecisions), ours) << "final-state has no decisions; run 3 failed";
  EXPECT_EQ(Latest("000001", RunCoverage::kAny, "ours"), ours);
  EXPECT_EQ(Latest("000002", RunCoverage::kDecisions), other);
  EXPECT_EQ(Latest("000002", RunCoverage::kGoal, "final-state"), 0);
  EXPECT_EQ(Latest("000003", RunCoverage::kAny), 0);
  EXPECT_EQ(Latest("", RunCoverage::kDecisions), other) << "any demo";
  EXPECT_EQ(Latest("", RunCoverage::kGoal, "final-state"), goals);

  EXPECT_EQ(db_->ReadRunDemoNames(ours), (std::vector<std::string>{"000001", "000002"})) << "sorted by name";
  EXPECT_EQ(db_->ReadRunDemoNames(goals), (std::vector<std::string>{"000001"}));
  EXPECT_EQ(db_->ReadRunDemoNames(other), (std::vector<std::string>{"000002"}));
  EXPECT_TRUE(db_->ReadRunDemoNames(99).empty());
}

TEST_F(RunCoverageTest, ADecisionAloneCoversADemoAndGoesWithItsSegment) {
  Transaction tx(*db_);
  const int64_t run = NewRun(*db_, "ours");
  Decide(run, "000003");
  tx.Commit();
  EXPECT_EQ(Latest("000003", RunCoverage::kAny), run);
  EXPECT_EQ(Latest("000003", RunCoverage::kGoal), 0);
  EXPECT_EQ(db_->ReadRunDemoNames(run), (std::vector<std::string>{"000003"}));
  Transaction remove(*db_);
  db_->DeleteSegment(segment_["000003"]);
  remove.Commit();
  EXPECT_EQ(Latest("000003", RunCoverage::kAny), 0);
  EXPECT_TRUE(db_->ReadRunDemoNames(run).empty());
}

}  // namespace
}  // namespace motive
