// Concurrency: readers (commands and the shell) while `reason --all` writes,
// and two writers at once. SQLite in WAL mode lets readers go on beside a
// writer, and a writer waits for another up to the busy timeout (10 s): no
// "database is locked" may reach the user, and the results must equal
// those of the same commands run one after the other.
#include "reliability/reliability_common.h"
#include "store/database.h"

#include <memory>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Cat;
using testing::Child;
using testing::ChildResult;

const std::vector<std::string> kFast = {"--set", "planner_iterations=300", "--jobs", "1"};

bool MentionsLocking(const std::string& text) {
  return text.find("locked") != std::string::npos || text.find("busy") != std::string::npos;
}

bool HasRunOfSeed(const std::string& db, uint64_t seed) {
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  for (const auto& run : store->ReadRuns())
    if (run.seed == seed && run.method == "ours") return true;
  return false;
}

std::string RunIdOfMethod(const std::string& db, const std::string& method) {
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  for (const auto& run : store->ReadRuns())
    if (run.method == method) return std::to_string(run.id);
  ADD_FAILURE() << db << ": no run of " << method;
  return "0";
}

std::string RunIdOfSeed(const std::string& db, uint64_t seed) {
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  for (const auto& run : store->ReadRuns())
    if (run.seed == seed && run.method == "ours") return std::to_string(run.id);
  ADD_FAILURE() << db << ": no run with seed " << seed;
  return "0";
}

class Concurrency : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("concurrency"));
    testing::WriteSmallKitchen(*dir_ / "kitchen", 3);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Bundle() { return (*dir_ / "kitchen").string(); }
  static std::string Imported(const std::string& name) {
    const std::string db = (*dir_ / name).string();
    EXPECT_EQ(testing::RunInProcess({"import", Bundle(), "--db", db}).code, 0);
    return db;
  }
  static std::string File(const std::string& name) { return (*dir_ / name).string(); }
  static fs::path* dir_;
};
fs::path* Concurrency::dir_ = nullptr;

TEST_F(Concurrency, ReadersGoOnWhileReasonWrites) {
  const std::string db = Imported("readers.db");
  testing::WriteFile(File("script.txt"), "info\nls demos\nls runs\nls segments 000002\n");
  Child writer(Cat({"reason", "--all", "--db", db}, kFast), File("writer.err"));
  int reads = 0;
  // Readers one after another for as long as the writer runs (at least one round).
  do {
    for (const auto& args : std::vector<std::vector<std::string>>{{"info", "--db", db},
                                                                  {"ls", "demos", "--db", db},
                                                                  {"ls", "segments", "000001", "--db", db},
                                                                  {"shell", "--db", db}}) {
      const ChildResult r = testing::RunChild(args, File("reader.err"), args[0] == "shell" ? File("script.txt") : "");
      EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
      EXPECT_FALSE(MentionsLocking(r.err)) << args[0] << ": " << r.err;
      ++reads;
    }
  } while (writer.Running());
  const ChildResult w = writer.Wait();
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_FALSE(MentionsLocking(w.err)) << w.err;
  // The readers saw either nothing or the whole run: explain works now.
  const ChildResult explain = testing::RunChild({"explain", "000001", "0", "--db", db}, File("explain.err"));
  EXPECT_EQ(explain.exit_code, 0) << explain.err;
  std::cout << "[          ] " << reads << " reads while reason wrote for " << w.seconds << " s\n";
}

TEST_F(Concurrency, TwoReasonRunsAtOnceEqualTheSameRunsOneAfterTheOther) {
  const std::string together = Imported("together.db");
  Child first(Cat({"reason", "--all", "--db", together, "--seed", "1"}, kFast), File("first.err"));
  Child second(Cat({"reason", "--all", "--db", together, "--seed", "2"}, kFast), File("second.err"));
  const ChildResult a = first.Wait();
  const ChildResult b = second.Wait();
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(b.exit_code, 0) << b.err;
  EXPECT_FALSE(MentionsLocking(a.err + b.err)) << a.err << b.err;

  const std::string serial = Imported("serial.db");
  ASSERT_EQ(testing::RunInProcess(Cat({"reason", "--all", "--db", serial, "--seed", "1"}, kFast)).code, 0);
  ASSERT_EQ(testing::RunInProcess(Cat({"reason", "--all", "--db", serial, "--seed", "2"}, kFast)).code, 0);
  for (uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_EQ(testing::ExportDecisions(together, RunIdOfSeed(together, seed), File("t.json")),
              testing::ExportDecisions(serial, RunIdOfSeed(serial, seed), File("s.json")));
  }
  auto store = Database::Open(together, Database::Mode::kReadOnly);
  EXPECT_TRUE(store->CheckIntegrity().empty());
}

TEST_F(Concurrency, TwoImportsIntoANewFileAtOnceBothSucceed) {
  // Both find a new, empty file: only one may create the schema, and the
  // other must wait for it rather than fail.
  for (int round = 0; round < 4; ++round) {
    const std::string db = File("import_" + std::to_string(round) + ".db");
    Child first({"import", Bundle(), "--db", db}, File("import1.err"));
    Child second({"import", Bundle(), "--db", db}, File("import2.err"));
    const ChildResult a = first.Wait();
    const ChildResult b = second.Wait();
    EXPECT_EQ(a.exit_code, 0) << "round " << round << ": " << a.err;
    EXPECT_EQ(b.exit_code, 0) << "round " << round << ": " << b.err;
    auto store = Database::Open(db, Database::Mode::kReadOnly);
    EXPECT_EQ(store->NumDemos(), 3);
    EXPECT_TRUE(store->CheckIntegrity().empty());
  }
}

TEST_F(Concurrency, ALabelWhileReasonRunsAndTheRunBothLand) {
  const std::string db = Imported("edit.db");
  ASSERT_EQ(testing::RunInProcess(Cat({"reason", "--all", "--db", db}, kFast)).code, 0);
  Child writer(Cat({"reason", "--all", "--db", db, "--seed", "3"}, kFast), File("reason.err"));
  const ChildResult label =
      testing::RunChild({"label", "000001", "0", "unintended", "--note", "concurrent", "--db", db}, File("label.err"));
  const ChildResult w = writer.Wait();
  EXPECT_EQ(label.exit_code, 0) << label.err;
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_FALSE(MentionsLocking(label.err + w.err)) << label.err << w.err;
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  const auto demo = store->ReadDemo("000001");
  const auto label_record = store->ReadLabel(store->ReadSegments(demo->id).front().id);
  ASSERT_TRUE(label_record.has_value());
  EXPECT_EQ(label_record->note, "concurrent");
  EXPECT_EQ(store->NumRuns(), 2);
}

TEST_F(Concurrency, WritersGoOnWhileReasonComputesAndTheResultsEqualTheSerialOnes) {
  // Labels, two edits of a segment reason reads and a baseline run, from
  // other processes while `reason --all` computes: reason holds no lock while
  // it computes, so they land at once, and what it writes reflects every
  // edit that landed before its short write transaction.
  const std::string db = Imported("writers.db");
  ASSERT_EQ(testing::RunInProcess({"segment", "--all", "--db", db}).code, 0);
  int end = 0;
  {
    auto store = Database::Open(db, Database::Mode::kReadOnly);
    end = store->ReadSegments(store->ReadDemo("000002")->id).front().end_frame;
  }
  const auto write = [&](int i, const std::string& file) -> std::vector<std::string> {
    if (i == 1 || i == 3) return {"segment", "set", "000002", "0", "--end", std::to_string(end - i), "--db", file};
    if (i == 2) return {"reason", "--all", "--method", "final-state", "--db", file};
    return {"label", i % 2 ? "000003" : "000001", "0", "unintended", "--note", "write " + std::to_string(i), "--db", file};
  };
  // More planning than kFast: reason computes for several times as long as
  // a write takes (about 3 s against 0.5 s here).
  const std::vector<std::string> reason_args = {"reason", "--all",  "--seed", "7", "--set", "planner_iterations=6000",
                                                "--jobs", "1",     "--db"};
  Child reason(Cat(reason_args, {db}), File("writers_reason.err"));
  int writes = 0;
  int before_commit = 0;  // writes that landed while the reason had not committed
  bool edits_before_commit = true;
  // Edits stop after two (reason would compute the edited demo again after each);
  // labels are no input of reason and go on until it has committed.
  for (; writes < 30; ++writes) {
    const auto args = write(writes, db);
    const ChildResult r = testing::RunChild(args, File("writer.err"));
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    EXPECT_FALSE(MentionsLocking(r.err)) << args[0] << ": " << r.err;
    const bool committed = HasRunOfSeed(db, 7);
    if (!committed) ++before_commit;
    if (committed && (writes == 1 || writes == 3)) edits_before_commit = false;
    if (committed && writes >= 3) {
      ++writes;
      break;
    }
  }
  const ChildResult w = reason.Wait();
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_FALSE(MentionsLocking(w.err)) << w.err;
  std::cout << "[          ] " << before_commit << " of " << writes << " writes landed while reason computed for "
            << w.seconds << " s\n";
  // A reason holding its write lock while it computes lets at most a write
  // that slipped in before it took the lock land first.
  EXPECT_GE(before_commit, 3) << "the writes waited for reason's computation";

  const std::string serial = Imported("writers_serial.db");
  ASSERT_EQ(testing::RunInProcess({"segment", "--all", "--db", serial}).code, 0);
  for (int i = 0; i < writes; ++i) ASSERT_EQ(testing::RunInProcess(write(i, serial)).code, 0) << i;
  ASSERT_EQ(testing::RunInProcess(Cat(reason_args, {serial})).code, 0);
  const auto serial_run = testing::ExportDecisions(serial, RunIdOfSeed(serial, 7), File("s.json"));
  if (edits_before_commit) {
    SCOPED_TRACE("the run as reason wrote it, both edits having landed before its commit");
    EXPECT_EQ(testing::ExportDecisions(db, RunIdOfSeed(db, 7), File("t.json")), serial_run);
  }
  // Edits after its commit made decisions stale; the next reason recomputes them.
  ASSERT_EQ(testing::RunInProcess(Cat(reason_args, {db})).code, 0);
  EXPECT_EQ(testing::ExportDecisions(db, RunIdOfSeed(db, 7), File("t.json")), serial_run);
  EXPECT_EQ(testing::ExportDecisions(db, RunIdOfMethod(db, "final-state"), File("t.json")),
            testing::ExportDecisions(serial, RunIdOfMethod(serial, "final-state"), File("s.json")));
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  EXPECT_TRUE(store->CheckIntegrity().empty());
}

}  // namespace
}  // namespace motive
