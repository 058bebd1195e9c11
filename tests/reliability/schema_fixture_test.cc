// Project files of every released schema version (tests/store/fixtures/
// schema_vN.db) open in this program, migrate when older, and read back
// what was written into them. MOTIVE_WRITE_FIXTURES=1 (re)writes the
// fixture of the current version from the mini bundle: do that once per new
// schema version, and keep the old ones.
#include "reliability/reliability_common.h"
#include "store/database.h"

#include <sqlite3.h>

#include <cstdlib>

namespace motive {
namespace {

namespace fs = std::filesystem;

fs::path FixtureDir() { return fs::path(MOTIVE_SOURCE_DIR) / "tests" / "store" / "fixtures"; }

fs::path FixturePath(int version) { return FixtureDir() / ("schema_v" + std::to_string(version) + ".db"); }

/// A copy to open: opening for writing switches a file to WAL, and the
/// fixtures must stay as they were committed.
std::string CopyOf(const fs::path& fixture, const fs::path& dir) {
  const fs::path copy = dir / fixture.filename();
  fs::copy_file(fixture, copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

const std::vector<std::string> kFasterOneJob = {"--set", "planner_iterations=200", "--jobs", "1"};

/// The schema of a file: every table, index and view with its SQL.
std::vector<std::string> SchemaOf(const std::string& path) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw,
                               "SELECT type || ' ' || name || ': ' || sql FROM sqlite_master "
                               "WHERE name NOT LIKE 'sqlite_%' ORDER BY type, name",
                               -1, &statement, nullptr),
            SQLITE_OK);
  std::vector<std::string> rows;
  while (sqlite3_step(statement) == SQLITE_ROW)
    rows.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(statement, 0)));
  sqlite3_finalize(statement);
  sqlite3_close(raw);
  return rows;
}

/// Every value of one column of a query, as text ("NULL" for NULL).
std::vector<std::string> Column(const std::string& path, const std::string& sql) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(raw);
  std::vector<std::string> values;
  while (statement != nullptr && sqlite3_step(statement) == SQLITE_ROW)
    values.emplace_back(sqlite3_column_type(statement, 0) == SQLITE_NULL
                            ? "NULL"
                            : reinterpret_cast<const char*>(sqlite3_column_text(statement, 0)));
  sqlite3_finalize(statement);
  sqlite3_close(raw);
  return values;
}

TEST(SchemaFixtures, WriteTheCurrentVersionWhenAsked) {
  const char* write = std::getenv("MOTIVE_WRITE_FIXTURES");
  if (write == nullptr || std::string(write) != "1") GTEST_SKIP() << "MOTIVE_WRITE_FIXTURES=1 writes the fixture";
  const auto dir = testing::MakeTempDir("fixture");
  testing::WriteMiniBundle(dir / "mini", 2, 30);
  // Since version 3: the cylinders declare their symmetry, and the tracker
  // reported the resting bowl of demo 000002 25 cm off in frame 20 (a gross
  // error the import's filter rejects).
  {
    auto info = nlohmann::json::parse(testing::ReadFile(dir / "mini/models/models_info.json"));
    info["4"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}};
    info["13"]["symmetries_continuous"] = {{{"axis", {0, 0, 1}}, {"offset", {0, 0, 0}}}};
    testing::WriteFile(dir / "mini/models/models_info.json", info.dump(2));
    const fs::path scene_gt = dir / "mini/demos/000002/scene_gt.json";
    auto gt = nlohmann::json::parse(testing::ReadFile(scene_gt));
    const Eigen::Vector3d delta_mm = testing::MiniX_CW().linear() * Eigen::Vector3d(250.0, 0.0, 0.0);
    for (auto& entry : gt["20"])
      if (entry["obj_id"] == 13)
        for (int k = 0; k < 3; ++k) entry["cam_t_m2c"][k] = entry["cam_t_m2c"][k].get<double>() + delta_mm(k);
    testing::WriteFile(scene_gt, gt.dump());
  }
  const std::string db = (dir / "fixture.db").string();
  ASSERT_EQ(testing::RunInProcess({"import", (dir / "mini").string(), "--db", db}).code, 0);
  // The mini demos are too short for the segmenter: a person adds the box's
  // segment (which fills the edit history too).
  for (const char* demo : {"000001", "000002"}) {
    const auto added = testing::RunInProcess(
        {"segment", "add", demo, "--object", "cracker_box", "--start", "4", "--end", "16", "--db", db});
    ASSERT_EQ(added.code, 0) << added.err;
  }
  // Since version 4: a person corrected the box's pose at frame 10 of demo 000001.
  const auto corrected = testing::RunInProcess(
      {"pose", "set", "000001", "cracker_box", "--frame", "10", "--xyz", "0.45,0.30,0.0", "--db", db});
  ASSERT_EQ(corrected.code, 0) << corrected.err;
  std::vector<std::string> reason = {"reason", "--all", "--db", db};
  reason.insert(reason.end(), kFasterOneJob.begin(), kFasterOneJob.end());
  const auto reasoned = testing::RunInProcess(reason);
  ASSERT_EQ(reasoned.code, 0) << reasoned.err;
  const auto labelled = testing::RunInProcess({"label", "000001", "0", "unintended", "--note", "fixture", "--db", db});
  ASSERT_EQ(labelled.code, 0) << labelled.err;
  // One file, no -wal beside it.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA journal_mode = DELETE; VACUUM;", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  fs::create_directories(FixtureDir());
  fs::copy_file(db, FixturePath(kSchemaVersion), fs::copy_options::overwrite_existing);
  fs::remove_all(dir);
}

TEST(SchemaFixtures, EveryVersionOpensMigratesAndReadsBack) {
  const auto dir = testing::MakeTempDir("fixtures");
  int found = 0;
  for (int version = 1; version <= kSchemaVersion; ++version) {
    SCOPED_TRACE("schema version " + std::to_string(version));
    const fs::path fixture = FixturePath(version);
    ASSERT_TRUE(fs::exists(fixture)) << fixture << " is missing: every released version keeps its fixture";
    ++found;
    const std::string before = testing::ReadFile(fixture);
    const std::string db = CopyOf(fixture, dir);
    {
      auto store = Database::Open(db, Database::Mode::kReadWrite);
      EXPECT_EQ(store->SchemaVersion(), kSchemaVersion);
      EXPECT_TRUE(store->CheckIntegrity().empty());
      const Domain domain = store->ReadDomain();
      EXPECT_EQ(domain.name, "mini_kitchen");
      EXPECT_EQ(domain.objects.size(), 3u);
      for (const auto& object : domain.objects) EXPECT_EQ(object.mesh.triangles.size(), 12u) << object.name;
      const auto demos = store->ReadAllDemos();
      ASSERT_EQ(demos.size(), 2u);
      for (const auto& demo : demos) {
        const PoseCounts counts = store->CountPoses(demo.id);
        // Since version 3 the bowl's gross error in frame 20 of demo 000002
        // is rejected (and interpolated over).
        const int rejected = version >= 3 && demo.info.id == "000002" ? 1 : 0;
        EXPECT_EQ(counts.expected, 90);
        EXPECT_EQ(counts.observed, 89 - rejected);  // the can is missing in frame 7
        EXPECT_EQ(counts.interpolated, 1 + rejected);
        EXPECT_EQ(counts.rejected, rejected);
        const DemoTracks tracks = store->ReadTracks(demo.id);
        EXPECT_EQ(tracks.num_frames, 30);
        EXPECT_EQ(static_cast<int>(tracks.Find(13)->rejected.size()), rejected);
        EXPECT_FALSE(store->ReadSegments(demo.id).empty());
        EXPECT_EQ(demo.track_filter_json == "{}", version < 3) << demo.track_filter_json;
        // Since version 4 the box's pose at frame 10 of demo 000001 was corrected by hand.
        const bool corrected = version >= 4 && demo.info.id == "000001";
        EXPECT_EQ(tracks.Find(2)->samples[10].corrected, corrected);
        int corrected_samples = 0;
        for (const auto& track : tracks.tracks)
          for (const auto& sample : track.samples) corrected_samples += sample.corrected ? 1 : 0;
        EXPECT_EQ(corrected_samples, corrected ? 1 : 0);
      }
      // Symmetries were declared since version 3; older files have none.
      EXPECT_EQ(domain.FindObject("bowl")->symmetries.continuous.size(), version >= 3 ? 1u : 0u);
      EXPECT_TRUE(domain.FindObject("cracker_box")->symmetries.empty());
      const auto run = store->ReadLatestRun("ours");
      ASSERT_TRUE(run.has_value());
      EXPECT_EQ(run->status, "complete");
      for (const auto& demo : demos) {
        EXPECT_EQ(store->ReadDecisions(run->id, demo.id).size(), store->ReadSegments(demo.id).size());
        EXPECT_TRUE(store->ReadGoal(run->id, demo.id).has_value());
      }
      const auto labels = store->ReadLabels(demos.front().id);
      ASSERT_EQ(labels.size(), 1u);
      EXPECT_EQ(labels.front().note, "fixture");
      EXPECT_FALSE(store->ReadEdits().empty());
    }
    // The commands read it too.
    const auto info = testing::RunInProcess({"info", "--db", db});
    EXPECT_EQ(info.code, 0) << info.err;
    const auto found = testing::RunInProcess({"find", "uncertain=0", "--db", db, "--json"});
    EXPECT_EQ(found.code, 0) << found.err;
    const auto explained = testing::RunInProcess({"explain", "000001", "0", "--db", db});
    EXPECT_EQ(explained.code, 0) << explained.err;
    const auto exported = testing::RunInProcess(
        {"export", "decisions", "--db", db, "--format", "json", "-o", (dir / ("d_v" + std::to_string(version) + ".json")).string()});
    EXPECT_EQ(exported.code, 0) << exported.err;
    EXPECT_EQ(testing::ReadFile(fixture), before) << "the fixture itself was changed";
  }
  EXPECT_EQ(found, kSchemaVersion);
  fs::remove_all(dir);
}

// Version 2 rebuilt `edits` with AUTOINCREMENT; a migrated version-1 file
// keeps its edits and ids, has the same schema as a new file, and no longer
// reuses the id of a dropped edit.
TEST(SchemaFixtures, VersionOneMigratesToTheSchemaOfANewFile) {
  const auto dir = testing::MakeTempDir("fixtures");
  const std::string migrated = CopyOf(FixturePath(1), dir);
  const std::string fresh = (dir / "fresh.db").string();
  std::vector<int64_t> ids_before;
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open_v2(migrated.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* statement = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(raw, "SELECT id FROM edits ORDER BY id", -1, &statement, nullptr), SQLITE_OK);
    while (sqlite3_step(statement) == SQLITE_ROW) ids_before.push_back(sqlite3_column_int64(statement, 0));
    sqlite3_finalize(statement);
    sqlite3_close(raw);
  }
  ASSERT_FALSE(ids_before.empty());
  const auto schema_of = SchemaOf;
  {
    auto store = Database::Open(migrated, Database::Mode::kReadWrite);
    EXPECT_EQ(store->SchemaVersion(), kSchemaVersion);
    std::vector<int64_t> ids_after;
    for (const auto& edit : store->ReadEdits()) ids_after.push_back(edit.id);
    EXPECT_EQ(ids_after, ids_before);
    // Undo the newest edit's row, drop it as a new edit would, add one: a new id.
    Transaction tx(*store);
    const int64_t newest = ids_before.back();
    const int64_t demo_id = store->ReadEdits().back().demo_id;
    store->SetEditUndone(newest, true);
    store->DeleteUndoneEdits();
    EXPECT_GT(store->WriteEdit({0, demo_id, "label", "{}", "{}", "", false}), newest);
    tx.Commit();
    EXPECT_TRUE(store->CheckIntegrity().empty());
  }
  Database::Open(fresh, Database::Mode::kCreate);
  const auto migrated_schema = schema_of(migrated);
  EXPECT_EQ(migrated_schema, schema_of(fresh));
  bool autoincrement = false;
  for (const auto& row : migrated_schema)
    if (row.rfind("table edits:", 0) == 0) autoincrement = row.find("AUTOINCREMENT") != std::string::npos;
  EXPECT_TRUE(autoincrement);
  fs::remove_all(dir);
}

// Version 3 (real tracker output) adds object symmetries, rejected poses,
// the demos' track filter parameters and the decisions' uncertainty. A
// migrated version-2 file gets the schema of a new file, every old row keeps
// its values and reads with the defaults (no symmetries, no rejected poses,
// no filter, decisions not uncertain), and the commands that show the new
// data work on it.
TEST(SchemaFixtures, VersionTwoMigratesToVersionThreeWithTheDefaults) {
  const auto dir = testing::MakeTempDir("fixtures");
  const std::string migrated = CopyOf(FixturePath(2), dir);
  const std::string fresh = (dir / "fresh.db").string();
  const auto poses_before = Column(migrated, "SELECT COUNT(*) || ' ' || SUM(status) FROM poses");
  const auto decisions_before = Column(migrated, "SELECT segment_id || ' ' || decision || ' ' || evidence FROM decisions ORDER BY segment_id");
  const auto demo_view_before = Column(migrated, "SELECT demo || ' ' || observed_poses || ' ' || interpolated_poses || ' ' || "
                                                 "expected_poses FROM demo_view ORDER BY demo");
  ASSERT_FALSE(decisions_before.empty());
  {
    auto store = Database::Open(migrated, Database::Mode::kReadWrite);
    EXPECT_EQ(store->SchemaVersion(), kSchemaVersion);  // through version 3 to the newest
    EXPECT_TRUE(store->CheckIntegrity().empty());
    for (const auto& object : store->ReadDomain().objects) EXPECT_TRUE(object.symmetries.empty()) << object.name;
    const auto run = store->ReadLatestRun("ours");
    ASSERT_TRUE(run.has_value());
    for (const auto& demo : store->ReadAllDemos()) {
      EXPECT_EQ(demo.track_filter_json, "{}");
      EXPECT_EQ(store->CountPoses(demo.id).rejected, 0);
      for (const auto& track : store->ReadTracks(demo.id).tracks) EXPECT_TRUE(track.rejected.empty());
      for (const auto& d : store->ReadDecisions(run->id, demo.id)) {
        EXPECT_FALSE(d.decision.uncertain);
        EXPECT_EQ(d.decision.uncertainty, "");
      }
    }
  }
  Database::Open(fresh, Database::Mode::kCreate);
  EXPECT_EQ(SchemaOf(migrated), SchemaOf(fresh));
  // Old rows as they were; the new columns at their defaults.
  EXPECT_EQ(Column(migrated, "SELECT COUNT(*) || ' ' || SUM(status) FROM poses"), poses_before);
  EXPECT_EQ(Column(migrated, "SELECT segment_id || ' ' || decision || ' ' || evidence FROM decisions ORDER BY segment_id"),
            decisions_before);
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT symmetries FROM objects"), std::vector<std::string>{"{}"});
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT track_filter FROM demos"), std::vector<std::string>{"{}"});
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT COALESCE(uncertain, 'NULL') FROM decisions"),
            std::vector<std::string>{"NULL"});
  EXPECT_EQ(Column(migrated, "SELECT COUNT(*) FROM rejected_poses"), std::vector<std::string>{"0"});
  // The views: the same counts (every object is in every mini scene), and the new columns.
  EXPECT_EQ(Column(migrated, "SELECT demo || ' ' || observed_poses || ' ' || interpolated_poses || ' ' || "
                             "expected_poses FROM demo_view ORDER BY demo"),
            demo_view_before);
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT rejected_poses FROM demo_view"), std::vector<std::string>{"0"});
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT status FROM pose_view ORDER BY status"),
            (std::vector<std::string>{"interpolated", "observed"}));
  EXPECT_EQ(Column(migrated, "SELECT COUNT(*) FROM pose_view WHERE reason IS NOT NULL"), std::vector<std::string>{"0"});
  EXPECT_EQ(Column(migrated, "SELECT DISTINCT COALESCE(uncertain, 'NULL') FROM segment_view"),
            std::vector<std::string>{"NULL"});

  // The commands: an old decision is not uncertain, and says it was not estimated.
  const auto all = testing::RunInProcess({"find", "--db", migrated, "--json"});
  const auto certain = testing::RunInProcess({"find", "uncertain=0", "--db", migrated, "--json"});
  const auto uncertain = testing::RunInProcess({"find", "uncertain=1", "--db", migrated, "--json"});
  ASSERT_EQ(all.code, 0) << all.err;
  ASSERT_EQ(certain.code, 0) << certain.err;
  ASSERT_EQ(uncertain.code, 0) << uncertain.err;
  EXPECT_EQ(nlohmann::json::parse(certain.out)["segments"].size(), nlohmann::json::parse(all.out)["segments"].size());
  EXPECT_TRUE(nlohmann::json::parse(uncertain.out)["segments"].empty());
  const auto explained = testing::RunInProcess({"explain", "000001", "0", "--db", migrated});
  ASSERT_EQ(explained.code, 0) << explained.err;
  EXPECT_NE(explained.out.find("Uncertainty: not estimated"), std::string::npos) << explained.out;
  const auto as_json = testing::RunInProcess({"explain", "000001", "0", "--db", migrated, "--json"});
  ASSERT_EQ(as_json.code, 0) << as_json.err;
  EXPECT_EQ(nlohmann::json::parse(as_json.out)["uncertain"], false);
  const auto info = testing::RunInProcess({"info", "--db", migrated, "--json"});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["rejected_poses"], 0);
  fs::remove_all(dir);
}

TEST(SchemaFixtures, ANewerFileIsRefusedForReadingAndWritingAndLeftByteIdentical) {
  const auto dir = testing::MakeTempDir("fixtures");
  const std::string db = CopyOf(FixturePath(kSchemaVersion), dir);
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version = 99;", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  const std::string before = testing::ReadFile(db);
  for (auto mode : {Database::Mode::kReadOnly, Database::Mode::kReadWrite, Database::Mode::kCreate})
    EXPECT_THROW(Database::Open(db, mode), StoreError);
  // Through the commands: a clear message, exit 1, file untouched.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"info", "--db", db}, {"reason", "--all", "--db", db}, {"label", "000001", "0", "intended", "--db", db}}) {
    const auto r = testing::RunInProcess(args);
    EXPECT_EQ(r.code, 1) << args[0];
    EXPECT_NE(r.err.find("newer motive"), std::string::npos) << args[0] << ": " << r.err;
  }
  EXPECT_EQ(testing::ReadFile(db), before);
  EXPECT_FALSE(fs::exists(db + "-wal"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motive
