// Datasets larger than one machine (README, "Larger datasets"): `reason --all
// --shard K/N` on copies of a project, run side by side with GNU parallel,
// and `merge` joining the copies give the decisions export one process
// gives; the shard option's and merge's refusals (one line, exit 1 or 2, the
// project left as it was).
#include "app/cli.h"
#include "common/files.h"
#include "common/run_motive.h"
#include "kitchen_project.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::Cat;
using testing::CommandResult;
using testing::FastReasonArgs;
using testing::ReadFile;
using testing::RunInProcess;
using testing::ShellQuote;

using testing::CountLines;

/// Runs one SQL statement on a project file (the tests' way to make a shard that differs).
void Exec(const std::string& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(handle);
}

class ShardMergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("shard") / "a project";
    fs::create_directories(dir_);
  }

  /// A copy (named `name` in the test's folder) of six demos of the kitchen sample, imported (base.db), or
  /// imported and reasoned by one process (one.db). Both are built once per motive binary.
  std::string Copy(const std::string& name, bool reasoned = false) {
    const fs::path cache = Cache();
    const fs::path copy = dir_ / name;
    fs::copy_file(cache / (reasoned ? "one.db" : "base.db"), copy, fs::copy_options::overwrite_existing);
    return copy.string();
  }

  static fs::path Cache() {
    return testing::CachedCommands("shard6", "the six-demo project", [](const fs::path& folder) {
      const std::string data = (folder / "kitchen").string(), base = (folder / "base.db").string();
      const std::string one = (folder / "one.db").string();
      return std::vector<std::vector<std::string>>{
          {"samples", "kitchen", "--out", data, "--no-video", "--demos-per-task", "1", "--max-demos", "6"},
          {"import", data, "--db", base},
          {"import", data, "--db", one},
          Cat({"reason", "--all", "--db", one}, FastReasonArgs())};
    });
  }

  static CommandResult Run(std::vector<std::string> args, const std::string& db) {
    return testing::RunInProcessOnDb(std::move(args), db);
  }

  static std::string Export(const std::string& what, const std::string& db) {
    const CommandResult r = Run({"export", what}, db);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  }

  fs::path dir_;
};

TEST_F(ShardMergeTest, TwoShardsThroughGnuParallelMergeIntoTheExportOfOneProcess) {
  if (std::system("command -v parallel > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "GNU parallel is not installed (scripts/install-deps.sh installs it)";
  const std::string one = Copy("one.db", true);
  const std::string s1 = Copy("s1.db"), s2 = Copy("s2.db"), out = Copy("out.db");
  // Both shards at once, each a process of its own, as a scheduler runs them.
  std::string command = "cd " + ShellQuote(dir_.string()) + " && parallel --halt now,fail=1 -j2 " +
                        ShellQuote(MOTIVE_EXE) + " reason --all --shard {}/2 --db s{}.db";
  for (const auto& a : FastReasonArgs()) command += " " + ShellQuote(a == "2" ? "1" : a);  // --jobs 1 each
  command += " ::: 1 2 > shards.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadFile(dir_ / "shards.txt");
  const std::string printed = ReadFile(dir_ / "shards.txt");
  EXPECT_NE(printed.find("3 demos (shard 1/2 of 6 demos)"), std::string::npos) << printed;
  EXPECT_NE(printed.find("3 demos (shard 2/2 of 6 demos)"), std::string::npos) << printed;

  CommandResult r = Run({"merge", s1, s2}, out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("merged 2 shards into " + out + ": run 1 (1 new); 6 demos' results copied"),
            std::string::npos)
      << r.out;
  // The same export, run ids and segment ids included, as reasoning every demo in one process.
  EXPECT_EQ(Export("decisions", out), Export("decisions", one));
  EXPECT_EQ(Export("goals", out), Export("goals", one));
  {
    auto db = Database::Open(out, Database::Mode::kReadOnly);
    EXPECT_TRUE(db->CheckIntegrity().empty());
    EXPECT_EQ(db->NumRuns(), 1);
  }

  // Merging again changes nothing; reasoning the merged project continues its run, computing nothing.
  r = Run({"merge", s1, s2, "--json"}, out);
  ASSERT_EQ(r.code, 0) << r.err;
  const json again = json::parse(r.out);
  EXPECT_EQ(again["demo_results_same"], 6);
  EXPECT_EQ(again["demo_results_copied"], 0);
  EXPECT_EQ(again["runs_created"], 0);
  r = Run(Cat({"reason", "--all", "--json"}, FastReasonArgs()), out);
  ASSERT_EQ(r.code, 0) << r.err;
  const json continued = json::parse(r.out);
  EXPECT_EQ(continued["run"], 1);
  EXPECT_EQ(continued["segments_recomputed"], 0);
  EXPECT_EQ(continued["segments_kept"], 24);
}

TEST_F(ShardMergeTest, TheShardThatRecomputedAStaleDemoWinsOverTheOtherShardsStaleCopy) {
  // A reasoned project whose demo 000003 went stale (as after an edit), copied to 2 shards and to one process.
  const std::string out = Copy("out.db", true);
  {
    auto db = Database::Open(out, Database::Mode::kReadWrite);
    Transaction tx(*db);
    const int64_t demo = db->ReadDemo("000003")->id;
    std::vector<int64_t> ids;
    for (const Segment& s : db->ReadSegments(demo)) ids.push_back(s.id);
    db->MarkStale(demo, ids);
    tx.Commit();
  }
  const std::string one = (dir_ / "one-stale.db").string(), s1 = (dir_ / "s1.db").string(),
                    s2 = (dir_ / "s2.db").string();
  for (const std::string& copy : {one, s1, s2}) fs::copy_file(out, copy);
  ASSERT_EQ(Run(Cat({"reason", "--all"}, FastReasonArgs()), one).code, 0);
  // Demo 000003 (position 2) is in shard 1/2; shard 2/2 still holds its stale results.
  CommandResult r = Run(Cat({"reason", "--all", "--shard", "1/2", "--json"}, FastReasonArgs()), s1);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["demos_recomputed"], 1);
  ASSERT_EQ(Run(Cat({"reason", "--all", "--shard", "2/2"}, FastReasonArgs()), s2).code, 0);
  // Either order: the recomputed results replace the stale ones, which the other shard's copy does not bring back.
  for (const auto& order : {std::vector<std::string>{s1, s2}, std::vector<std::string>{s2, s1}}) {
    const std::string merged = (dir_ / "merged.db").string();
    fs::copy_file(out, merged, fs::copy_options::overwrite_existing);
    r = Run(Cat({"merge"}, Cat(order, {"--json"})), merged);
    ASSERT_EQ(r.code, 0) << r.err;
    const json report = json::parse(r.out);
    EXPECT_EQ(report["demo_results_copied"], 1);
    EXPECT_EQ(report["runs_created"], 0);
    EXPECT_EQ(Export("decisions", merged), Export("decisions", one));
  }
}

TEST_F(ShardMergeTest, AShardIsTheDemosAtItsPositionsInNameOrder) {
  const std::string db = Copy("s.db");
  CommandResult r = Run(Cat({"reason", "--all", "--shard", "2/4", "--json"}, FastReasonArgs()), db);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["shard"], "2/4");
  {
    auto project = Database::Open(db, Database::Mode::kReadOnly);
    // Positions 1 and 5 of 000001..000006.
    EXPECT_EQ(project->ReadRunDemoNames(1), (std::vector<std::string>{"000002", "000006"}));
  }
  // A shard past the last demo has nothing to do and writes nothing.
  const std::string empty = Copy("empty.db");
  const std::string before = ReadFile(empty);
  r = Run({"reason", "--all", "--shard", "8/8"}, empty);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "reason: shard 8/8 has no demos (the project has 6 demos); nothing to do\n");
  EXPECT_EQ(ReadFile(empty), before);
}

TEST_F(ShardMergeTest, ABadShardIsAUsageErrorNamingIt) {
  const std::string db = Copy("s.db");
  const std::string before = ReadFile(db);
  for (const std::string value : {"0/2", "3/2", "1/0", "a/2", "1", "1/2/3", " 1/2", "-1/2", "1/"}) {
    SCOPED_TRACE(value);
    const CommandResult r = Run({"reason", "--all", "--shard", value}, db);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("reason: --shard " + value + ": "), std::string::npos) << r.err;
  }
  CommandResult r = Run({"reason", "--shard", "1/2"}, db);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("reason: --shard 1/2 takes --all"), std::string::npos) << r.err;
  r = Run({"reason", "--demo", "000001", "--shard", "1/2"}, db);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(ReadFile(db), before);
}

/// Merges `shards` into `out`; it must fail with one line holding `expected`, and leave `out` as it was.
void ExpectRefused(const std::string& out, const std::vector<std::string>& shards, const std::string& expected) {
  const std::string before = ReadFile(out);
  std::vector<std::string> args = {"merge"};
  args.insert(args.end(), shards.begin(), shards.end());
  const CommandResult r = testing::RunInProcessOnDb(args, out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(out), before) << "merge changed " << out;
}

TEST_F(ShardMergeTest, ConflictingResultsForADemoAreRefusedNamingIt) {
  const std::string a = Copy("a.db", true), b = Copy("b.db", true), out = Copy("out.db");
  Exec(b, "UPDATE goals SET atoms = '[\"on(bowl,stove)\"]' WHERE demo_id = (SELECT id FROM demos WHERE name = "
          "'000004')");
  ExpectRefused(out, {a, b}, "merge: demo 000004: run 1 (ours, seed 1) of " + b + " has other results for it");
  // The first shard alone merges; the second is then refused against what the project holds.
  ASSERT_EQ(Run({"merge", a}, out).code, 0);
  ExpectRefused(out, {b}, "merge: demo 000004: run 1 (ours, seed 1) of " + b + " has other results for it");
}

TEST_F(ShardMergeTest, AShardOfAnotherDatasetIsRefusedNamingTheFile) {
  const std::string out = Copy("out.db");
  const std::string domain = Copy("domain.db", true);
  Exec(domain, "UPDATE domain SET sha256 = 'other'");
  ExpectRefused(out, {domain}, "merge: " + domain + " holds another dataset than " + out + ": its domain differs");
  const std::string fewer = Copy("fewer.db", true);
  {
    auto db = Database::Open(fewer, Database::Mode::kReadWrite);
    Transaction tx(*db);
    db->DeleteDemo(db->ReadDemo("000003")->id);
    tx.Commit();
  }
  ExpectRefused(out, {fewer}, "merge: " + fewer + " holds another dataset than " + out + ": it lacks demo 000003");
  const std::string reimported = Copy("reimported.db", true);
  Exec(reimported, "UPDATE demos SET source_sha256 = 'other' WHERE name = '000005'");
  ExpectRefused(out, {reimported}, "demo 000005 was imported from other files");
  ExpectRefused(out, {(dir_ / "none.db").string()}, "none.db: no such project file");
  ExpectRefused(out, {out}, "merge: " + out + " is the project merged into");
}

TEST_F(ShardMergeTest, OtherSegmentsThanTheProjectsAreRefused) {
  const std::string shard = Copy("shard.db", true), out = Copy("out.db");
  ASSERT_EQ(Run({"segment", "--all"}, out).code, 0);
  Exec(out, "UPDATE segments SET end_frame = end_frame - 1 WHERE id = (SELECT MIN(id) FROM segments)");
  ExpectRefused(out, {shard}, "merge: demo 000001 has other segments in " + shard + " than in " + out +
                                  " (segment 0: ");
}

TEST_F(ShardMergeTest, AMergeNeedsAShard) {
  const std::string out = Copy("out.db");
  const CommandResult r = Run({"merge"}, out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("SHARD is required"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace motive
