// Crash safety: `motive import`, `motive reason` and a segment edit run in a
// child process that is killed with SIGKILL at a random moment (seeded).
// After every kill the project file must be healthy (integrity and foreign
// keys), hold each demo wholly or not at all, hold no trace of a run that did
// not finish, hold each edit wholly or not at all, and the next command must
// complete. 50 kills here; MOTIVE_LONG_TESTS=1 makes it 200.
#include "reliability/reliability_common.h"
#include "store/database.h"

#include <algorithm>
#include <map>
#include <random>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Cat;
using testing::ChildResult;

const std::vector<std::string> kFastTwoJobs = {"--set", "planner_iterations=300", "--jobs", "2"};

/// What a complete import and reason leave, from an uninterrupted run.
struct Reference {
  std::map<std::string, int64_t> poses_per_demo;  ///< observed + interpolated
  std::map<std::string, int64_t> expected_per_demo;
  std::map<std::string, size_t> segments_per_demo;
};

class CrashSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("crash");
    bundle_ = (dir_ / "kitchen").string();
    testing::WriteSmallKitchen(bundle_);
    const std::string db = (dir_ / "reference.db").string();
    ASSERT_EQ(testing::RunInProcess({"import", bundle_, "--poses", "csv", "--db", db}).code, 0);
    const auto reasoned = testing::RunInProcess(Cat({"reason", "--all", "--db", db}, kFastTwoJobs));
    ASSERT_EQ(reasoned.code, 0) << reasoned.err;
    auto store = Database::Open(db, Database::Mode::kReadOnly);
    for (const auto& demo : store->ReadAllDemos()) {
      const PoseCounts counts = store->CountPoses(demo.id);
      reference_.poses_per_demo[demo.info.id] = counts.observed + counts.interpolated;
      reference_.expected_per_demo[demo.info.id] = counts.expected;
      reference_.segments_per_demo[demo.info.id] = store->ReadSegments(demo.id).size();
    }
    ASSERT_EQ(reference_.poses_per_demo.size(), 4u);
    // The tracker CSV has dropouts: a demo's poses are frames × objects minus missing.
    int64_t missing = 0;
    for (const auto& [demo, poses] : reference_.poses_per_demo) missing += reference_.expected_per_demo[demo] - poses;
    ASSERT_GT(missing, 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Every invariant of a healthy project file after a kill. Returns the
  /// number of demos present.
  size_t CheckAfterKill(const std::string& db, const std::string& what) {
    SCOPED_TRACE(what);
    if (!fs::exists(db)) return 0;
    std::unique_ptr<Database> store;
    try {
      // For writing, as the next import would: it replays or drops the WAL.
      store = Database::Open(db, Database::Mode::kCreate);
    } catch (const std::exception& e) {
      // A kill before the schema was committed leaves an empty file, which
      // import initialises (other commands refuse it); nothing else may fail.
      ADD_FAILURE() << "the project file does not open after a kill: " << e.what();
      return 0;
    }
    const auto problems = store->CheckIntegrity();
    EXPECT_TRUE(problems.empty()) << problems.front();

    const auto demos = store->ReadAllDemos();
    EXPECT_TRUE(demos.empty() || demos.size() == reference_.poses_per_demo.size())
        << demos.size() << " demos: an import is one transaction";
    for (const auto& demo : demos) {
      const PoseCounts counts = store->CountPoses(demo.id);
      EXPECT_EQ(counts.observed + counts.interpolated, reference_.poses_per_demo[demo.info.id])
          << "demo " << demo.info.id << " is partly imported";
      EXPECT_EQ(counts.expected, reference_.expected_per_demo[demo.info.id]) << demo.info.id;
      const auto segments = store->ReadSegments(demo.id);
      EXPECT_TRUE(segments.empty() || segments.size() == reference_.segments_per_demo[demo.info.id])
          << "demo " << demo.info.id << " has " << segments.size() << " segments";
    }
    for (const auto& run : store->ReadRuns()) {
      EXPECT_EQ(run.status, "complete") << "run " << run.id << " was left " << run.status;
      for (const auto& demo : demos) {
        const auto segments = store->ReadSegments(demo.id);
        EXPECT_EQ(store->ReadDecisions(run.id, demo.id).size(), segments.size())
            << "run " << run.id << " demo " << demo.info.id << ": decisions are all or nothing";
        EXPECT_TRUE(store->ReadGoal(run.id, demo.id).has_value()) << "run " << run.id << " demo " << demo.info.id;
      }
    }
    // The edited segment is as its newest edit left it, or as it was.
    const auto edits = store->ReadEdits();
    if (!edits.empty() && !demos.empty()) {
      const json after = json::parse(edits.back().after_json);
      const json& edited = after.at("segments").at(0);
      const auto segment = store->ReadSegmentById(edited.at("id").get<int64_t>());
      EXPECT_TRUE(segment.has_value());
      if (segment) {
        EXPECT_EQ(segment->end_frame, edited.at("end_frame").get<int>()) << "an edit was half applied";
      }
    }
    store.reset();
    // The next command completes.
    const auto info = testing::RunInProcess({"info", "--json", "--db", db});
    EXPECT_EQ(info.code, 0) << info.err;
    return demos.size();
  }

  fs::path dir_;
  std::string bundle_;
  Reference reference_;
};

TEST_F(CrashSafety, EveryKillLeavesAHealthyProjectAndTheNextCommandCompletes) {
  const int wanted_kills = testing::LongTests() ? 200 : 50;
  std::mt19937_64 random(20200601);
  // Most of a short command's time is loading the program; the writes come
  // at its end, so kills fall in the later three quarters of its duration.
  std::uniform_real_distribution<double> fraction(0.25, 1.0);
  const std::string db = (dir_ / "crash.db").string();
  const std::string err = (dir_ / "stderr.txt").string();

  // Each cycle starts from no project file: import, reason, edit, reason.
  const std::vector<std::string> cycle = {"import", "reason", "edit", "reason"};
  std::map<std::string, double> duration;  // uninterrupted, measured once per kind
  std::map<std::string, int> kills_of;
  int kills = 0, completed = 0, edits = 0;
  for (int iteration = 0; kills < wanted_kills && iteration < wanted_kills * 3; ++iteration) {
    const std::string kind = cycle[static_cast<size_t>(iteration) % cycle.size()];
    if (kind == "import")
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);
    std::vector<std::string> args;
    if (kind == "import") {
      args = {"import", bundle_, "--poses", "csv", "--db", db};
    } else if (kind == "reason") {
      args = Cat({"reason", "--all", "--db", db}, kFastTwoJobs);
    } else {
      // Move the first segment's end back and forth by 3 frames.
      auto store = Database::Open(db, Database::Mode::kReadOnly);
      const auto demo = store->ReadDemo("000001");
      ASSERT_TRUE(demo.has_value());
      const int end_frame = store->ReadSegments(demo->id).front().end_frame;
      args = {"segment", "set", "000001", "0", "--end", std::to_string(end_frame + (edits++ % 2 ? -3 : 3)),
              "--db", db};
    }
    const std::string what = kind + " (iteration " + std::to_string(iteration) + ")";
    ChildResult result;
    if (!duration.count(kind)) {
      result = testing::RunChild(args, err);
      duration[kind] = result.seconds;
    } else {
      const double delay = duration[kind] * fraction(random);
      result = testing::RunChildKilledAfter(args, err, delay);
      // It finished within `delay`: the first, uninterrupted run was slower
      // than this one (a cold start, a busy machine), so later kills aim
      // earlier; otherwise a fast machine sees mostly finished commands.
      if (!result.killed) duration[kind] = std::min(duration[kind], delay);
    }
    if (result.killed) {
      ++kills;
      ++kills_of[kind];
    } else {
      ++completed;
      ASSERT_EQ(result.exit_code, 0) << what << " failed without being killed: " << result.err;
    }
    CheckAfterKill(db, what);
    if (HasFailure()) return;
    if (result.killed) {
      // The next command completes: the same one again, to its end.
      const auto again = testing::RunInProcess(args);
      // A killed edit either landed whole before the kill, so repeating it is
      // refused as changing nothing, or did not land at all and now completes.
      const bool edit_had_landed = again.code == 1 && again.err.find("already spans") != std::string::npos;
      ASSERT_TRUE(again.code == 0 || edit_had_landed) << what << ", run again after the kill: " << again.err;
      CheckAfterKill(db, what + ", run again");
      if (HasFailure()) return;
    }
  }
  EXPECT_GE(kills, wanted_kills);
  for (const char* kind : {"import", "reason", "edit"}) EXPECT_GT(kills_of[kind], 0) << kind;
  std::cout << "[          ] " << kills << " kills (import " << kills_of["import"] << ", reason "
            << kills_of["reason"] << ", edit " << kills_of["edit"] << "), " << completed
            << " commands completed before their kill\n";

  // After all that, an uninterrupted import and reason give complete results
  // equal to those of a project that was never killed and had the same
  // final edit.
  const auto final_import = testing::RunInProcess({"import", bundle_, "--poses", "csv", "--db", db});
  ASSERT_EQ(final_import.code, 0) << final_import.err;
  const auto final_reason = testing::RunInProcess(Cat({"reason", "--all", "--db", db}, kFastTwoJobs));
  ASSERT_EQ(final_reason.code, 0) << final_reason.err;
  CheckAfterKill(db, "final");
  const std::string reference = (dir_ / "reference.db").string();
  {
    auto store = Database::Open(db, Database::Mode::kReadOnly);
    const auto demo = store->ReadDemo("000001");
    const Segment first = store->ReadSegments(demo->id).front();
    if (first.origin == SegmentOrigin::kEdited) {
      const auto edit = testing::RunInProcess({"segment", "set", "000001", "0", "--end",
                                               std::to_string(first.end_frame), "--db", reference});
      ASSERT_EQ(edit.code, 0) << edit.err;
    }
  }
  ASSERT_EQ(testing::RunInProcess(Cat({"reason", "--all", "--db", reference}, kFastTwoJobs)).code, 0);
  auto run_of = [](const std::string& path) {
    auto store = Database::Open(path, Database::Mode::kReadOnly);
    return std::to_string(store->ReadLatestRun("ours")->id);
  };
  EXPECT_EQ(testing::ExportDecisions(db, run_of(db), (dir_ / "a.json").string()),
            testing::ExportDecisions(reference, run_of(reference), (dir_ / "b.json").string()));
}

}  // namespace
}  // namespace motive
