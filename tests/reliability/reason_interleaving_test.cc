// What `reason` does when another command writes between its read and its
// write: reason reads in a snapshot, computes with no lock held and checks,
// inside its short write transaction, that nothing it read has changed
// (Database::ReadDemoFingerprint). The other command runs here in the
// BeforeWriteHook, that is exactly between the computation and the write, so
// each case is deterministic. The result must equal that of the same
// commands run one after the other (the other command first), and a reason
// that gives up must have written nothing.
#include "app/pipeline.h"
#include "reliability/reliability_common.h"
#include "store/database.h"

#include <memory>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::Cat;
using testing::RunInProcess;

const std::vector<std::string> kFastOneJob = {"--set", "planner_iterations=300", "--jobs", "1"};

class ReasonInterleaving : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("interleaving"));
    testing::WriteSmallKitchen(*dir_ / "kitchen", 3);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string File(const std::string& name) { return (*dir_ / name).string(); }
  /// A new project file with the sample, segmented unless asked not to.
  static std::string Project(const std::string& name, bool segmented = true) {
    const std::string db = File(name);
    fs::remove(db);
    const auto imported = RunInProcess({"import", (*dir_ / "kitchen").string(), "--db", db});
    EXPECT_EQ(imported.code, 0) << imported.err;
    if (segmented) {
      EXPECT_EQ(RunInProcess({"segment", "--all", "--db", db}).code, 0);
    }
    return db;
  }
  /// `motive reason --all` in this process, with `hook` between computing and writing.
  static ReasonReport Reason(const std::string& db, const std::string& method, const BeforeWriteHook& hook) {
    auto store = Database::Open(db, Database::Mode::kReadWrite);
    const auto demos = SelectDemos(*store, "", true, "reason");
    MethodConfig config = MethodConfig::Defaults(method);
    config.seed = 1;
    config.Apply({"planner_iterations=300"});
    return RunMethod(*store, demos, config, 1, false, hook);
  }
  /// The last frame of a demo's segment.
  static int EndFrame(const std::string& db, const std::string& demo, int index) {
    auto store = Database::Open(db, Database::Mode::kReadOnly);
    return store->ReadSegments(store->ReadDemo(demo)->id).at(static_cast<size_t>(index)).end_frame;
  }
  static void Run(const std::vector<std::string>& args) {
    const auto r = RunInProcess(args);
    ASSERT_EQ(r.code, 0) << args[0] << ": " << r.err;
  }
  static fs::path* dir_;
};
fs::path* ReasonInterleaving::dir_ = nullptr;

TEST_F(ReasonInterleaving, AnEditBetweenReadAndWriteIsReadAgainAndTheRunEqualsEditThenReason) {
  const std::string db = Project("edit.db");
  const std::vector<std::string> edit = {"segment", "set", "000002", "0", "--end",
                                         std::to_string(EndFrame(db, "000002", 0) - 4), "--db"};
  std::vector<int> attempts_seen;
  const ReasonReport report = Reason(db, "ours", [&](int attempt) {
    attempts_seen.push_back(attempt);
    if (attempt == 1) Run(Cat(edit, {db}));
  });
  EXPECT_EQ(report.attempts, 2);
  EXPECT_EQ(attempts_seen, (std::vector<int>{1, 2}));

  const std::string serial = Project("edit_serial.db");
  Run(Cat(edit, {serial}));
  Run(Cat({"reason", "--all", "--db", serial}, kFastOneJob));
  EXPECT_EQ(testing::ExportDecisions(db, "1", File("a.json")), testing::ExportDecisions(serial, "1", File("b.json")));
  // Nothing is stale: the run was computed on the edited segments.
  const auto again = RunInProcess(Cat({"reason", "--all", "--json", "--db", db}, kFastOneJob));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["segments_recomputed"], 0);
}

TEST_F(ReasonInterleaving, ALabelBetweenReadAndWriteIsNoInputAndLandsBesideTheRun) {
  const std::string db = Project("label.db");
  const ReasonReport report = Reason(db, "ours", [&](int attempt) {
    if (attempt == 1) Run({"label", "000001", "0", "unintended", "--note", "meanwhile", "--db", db});
  });
  EXPECT_EQ(report.attempts, 1);
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  const auto demo = store->ReadDemo("000001");
  const auto label = store->ReadLabel(store->ReadSegments(demo->id).front().id);
  ASSERT_TRUE(label.has_value());
  EXPECT_EQ(label->note, "meanwhile");
  EXPECT_EQ(store->NumRuns(), 1);
}

TEST_F(ReasonInterleaving, TheSameRunFinishedMeanwhileIsReusedAsIfItHadComeFirst) {
  const std::string db = Project("same.db");
  const ReasonReport report = Reason(db, "ours", [&](int attempt) {
    if (attempt == 1) Run(Cat({"reason", "--all", "--db", db}, kFastOneJob));
  });
  EXPECT_EQ(report.attempts, 2);
  EXPECT_TRUE(report.reused_run);
  EXPECT_EQ(report.run_id, 1);
  EXPECT_EQ(report.segments_recomputed, 0);
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  EXPECT_EQ(store->NumRuns(), 1);
}

TEST_F(ReasonInterleaving, SegmentsStoredMeanwhileForADemoWithoutAreTheOnesReasonedAbout) {
  // The demos have no segments: reason segments them itself, unless another
  // command stored some first (with other parameters here).
  const std::string db = Project("unsegmented.db", false);
  const std::vector<std::string> segment = {"segment", "--demo", "000003", "--set", "seg_min_segment_frames=62", "--db"};
  const ReasonReport report = Reason(db, "ours", [&](int attempt) {
    if (attempt == 1) Run(Cat(segment, {db}));
  });
  EXPECT_EQ(report.attempts, 2);

  const std::string serial = Project("unsegmented_serial.db", false);
  Run(Cat(segment, {serial}));
  Run(Cat({"reason", "--all", "--db", serial}, kFastOneJob));
  EXPECT_EQ(testing::ExportDecisions(db, "1", File("a.json")), testing::ExportDecisions(serial, "1", File("b.json")));
}

TEST_F(ReasonInterleaving, AReimportMeanwhileIsReadAgainUnderTheNewDemoIds) {
  const std::string other = File("kitchen_seed2");
  KitchenOptions options;
  options.out_dir = other;
  options.seed = 2;
  options.demos_per_task = 1;
  options.max_demos = 3;
  options.no_video = true;
  GenerateKitchen(options);
  const std::vector<std::string> reimport = {"import", other, "--replace", "--db"};
  const std::string db = Project("reimport.db");
  const ReasonReport report = Reason(db, "ours", [&](int attempt) {
    if (attempt == 1) Run(Cat(reimport, {db}));
  });
  EXPECT_EQ(report.attempts, 2);

  const std::string serial = Project("reimport_serial.db");
  Run(Cat(reimport, {serial}));
  Run(Cat({"reason", "--all", "--db", serial}, kFastOneJob));
  EXPECT_EQ(testing::ExportDecisions(db, "1", File("a.json")), testing::ExportDecisions(serial, "1", File("b.json")));
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  EXPECT_TRUE(store->CheckIntegrity().empty());
}

TEST_F(ReasonInterleaving, ABaselineSeesAnEditMeanwhileToo) {
  const std::string db = Project("baseline.db");
  const std::vector<std::string> edit = {"segment", "set", "000001", "1", "--end",
                                         std::to_string(EndFrame(db, "000001", 1) - 4), "--db"};
  const ReasonReport report = Reason(db, "task-predicates", [&](int attempt) {
    if (attempt == 1) Run(Cat(edit, {db}));
  });
  EXPECT_EQ(report.attempts, 2);

  const std::string serial = Project("baseline_serial.db");
  Run(Cat(edit, {serial}));
  Run(Cat({"reason", "--all", "--method", "task-predicates", "--db", serial}, kFastOneJob));
  EXPECT_EQ(testing::ExportDecisions(db, "1", File("a.json")), testing::ExportDecisions(serial, "1", File("b.json")));
}

TEST_F(ReasonInterleaving, InputsThatKeepChangingFailWithOneLineAndReasonWritesNothing) {
  const std::string db = Project("churn.db");
  const int end = EndFrame(db, "000002", 0);
  int edits = 0;
  try {
    Reason(db, "ours", [&](int attempt) {
      Run({"segment", "set", "000002", "0", "--end", std::to_string(end - 1 - attempt % 2), "--db", db});
      ++edits;
    });
    ADD_FAILURE() << "reason wrote although its inputs changed before every write";
  } catch (const CommandError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("000002"), std::string::npos) << what;
    EXPECT_NE(what.find("nothing was written"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_EQ(edits, 4);
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  // No run means no decision and no goal either (they belong to a run).
  EXPECT_EQ(store->NumRuns(), 0);
  EXPECT_TRUE(store->CheckIntegrity().empty());
}

TEST(ReadSnapshot, SeesOneCommitWhileAnotherConnectionWritesUnblocked) {
  const fs::path dir = testing::MakeTempDir("snapshot");
  const std::string db = (dir / "snapshot.db").string();
  testing::WriteMiniBundle(dir / "bundle");
  ASSERT_EQ(RunInProcess({"import", (dir / "bundle").string(), "--db", db}).code, 0);
  auto reader = Database::Open(db, Database::Mode::kReadWrite);
  auto writer = Database::Open(db, Database::Mode::kReadWrite);
  {
    ReadSnapshot snapshot(*reader);
    EXPECT_EQ(reader->NumRuns(), 0);
    // The writer commits while the snapshot is open (it would wait, then
    // fail with "database is locked", were the snapshot a lock writers wait for).
    Transaction tx(*writer);
    RunRecord run;
    run.method = "ours";
    run.status = "complete";
    writer->WriteRun(run);
    tx.Commit();
    EXPECT_EQ(reader->NumRuns(), 0) << "a snapshot sees the file as one commit left it";
    snapshot.End();
  }
  EXPECT_EQ(reader->NumRuns(), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motive
