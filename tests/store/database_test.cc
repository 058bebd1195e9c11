#include "store/database.h"

#include "common/mini_bundle.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::MakeTempDir;
using testing::ReadFile;

Domain SmallDomain() {
  Domain domain;
  domain.name = "unit";
  domain.table_max = Eigen::Vector2d(1.2, 0.8);
  domain.regions.push_back({"storage", {{0.3, 0.55}, {0.9, 0.55}, {0.9, 0.8}, {0.3, 0.8}}});
  domain.region_predicates.push_back({"in_storage", {"storage"}});
  ObjectModel box;
  box.name = "cracker_box";
  box.obj_id = 2;
  box.mesh = testing::BoxMesh(0.06, 0.158, 0.21);
  box.size = box.mesh.Bounds().sizes();
  domain.objects.push_back(box);
  ObjectModel bowl = box;
  bowl.name = "bowl";
  bowl.obj_id = 13;
  bowl.container = true;
  domain.objects.push_back(bowl);
  domain.cook_seconds = 2.0;
  return domain;
}

DemoRecord SmallDemo(const std::string& name, int frames = 20) {
  DemoRecord demo;
  demo.info.id = name;
  demo.info.fps = 30;
  demo.info.num_frames = frames;
  demo.info.task = "t";
  demo.info.goal = {"in_storage(cracker_box)"};
  demo.info.has_goal = true;
  demo.source_sha256 = "abc";
  demo.pose_source = "gt";
  return demo;
}

void MakeForeignSqlite(const std::string& path) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t(x); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(Database, CreatesSchemaStampsApplicationIdAndReopens) {
  const auto dir = MakeTempDir("db");
  const std::string path = (dir / "p.db").string();
  {
    auto db = Database::Open(path);
    EXPECT_EQ(db->SchemaVersion(), kSchemaVersion);
    EXPECT_FALSE(db->HasDomain());
    EXPECT_TRUE(db->CheckIntegrity().empty());
  }
  auto db = Database::Open(path, Database::Mode::kReadOnly);
  EXPECT_EQ(db->NumDemos(), 0);
}

TEST(Database, RefusesForeignFileAndLeavesItByteIdentical) {
  const auto dir = MakeTempDir("db");
  const std::string path = (dir / "foreign.db").string();
  MakeForeignSqlite(path);
  const std::string before = ReadFile(path);
  try {
    Database::Open(path);
    FAIL() << "a foreign SQLite file was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a motive project file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(path), before);
}

TEST(Database, RefusesNonSqliteFile) {
  const auto dir = MakeTempDir("db");
  const std::string path = (dir / "text.db").string();
  testing::WriteFile(path, "this is not a database, just some text that is long enough to have a header......");
  const std::string before = ReadFile(path);
  EXPECT_THROW(Database::Open(path), StoreError);
  EXPECT_EQ(ReadFile(path), before);
}

TEST(Database, RefusesNewerSchemaAndLeavesItByteIdentical) {
  const auto dir = MakeTempDir("db");
  const std::string path = (dir / "newer.db").string();
  { auto db = Database::Open(path); }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "PRAGMA journal_mode=DELETE; PRAGMA user_version = 99;", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  const std::string before = ReadFile(path);
  try {
    Database::Open(path);
    FAIL() << "a newer file was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("newer motive"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(path), before);
}

TEST(Database, MissingFileIsNotCreatedForReading) {
  const auto dir = MakeTempDir("db");
  const std::string path = (dir / "absent.db").string();
  EXPECT_THROW(Database::Open(path, Database::Mode::kReadOnly), StoreError);
  EXPECT_FALSE(fs::exists(path));
}

TEST(Database, DomainRoundTripKeepsMeshesAndRegions) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  const Domain domain = SmallDomain();
  {
    Transaction tx(*db);
    db->WriteDomain(domain, "{}", "sha");
    tx.Commit();
  }
  const Domain read = db->ReadDomain();
  ASSERT_EQ(read.objects.size(), 2u);
  EXPECT_EQ(read.objects[1].name, "bowl");
  EXPECT_TRUE(read.objects[1].container);
  EXPECT_EQ(read.objects[0].mesh.vertices.size(), 8u);
  EXPECT_EQ(read.objects[0].mesh.triangles.size(), 12u);
  EXPECT_NEAR(read.objects[0].size.z(), 0.21, 1e-12);
  ASSERT_EQ(read.regions.size(), 1u);
  EXPECT_EQ(read.regions[0].polygon.size(), 4u);
  ASSERT_NE(read.FindRegionPredicate("in_storage"), nullptr);
  EXPECT_EQ(db->ReadDomainSha256(), "sha");
}

TEST(Database, TransactionRollsBackUnlessCommitted) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  {
    Transaction tx(*db);
    db->WriteDomain(SmallDomain(), "{}", "sha");
    db->WriteDemo(SmallDemo("000001"));
    // no commit: as if the command failed half-way
  }
  EXPECT_FALSE(db->HasDomain());
  EXPECT_EQ(db->NumDemos(), 0);
}

TEST(Database, TracksRoundTripKeepsStatusAndMissingFrames) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 5));
  DemoTracks tracks;
  tracks.num_frames = 5;
  tracks.fps = 30;
  ObjectTrack track;
  track.obj_id = 2;
  track.samples.resize(5);
  for (int f = 0; f < 5; ++f) {
    if (f == 2) continue;
    auto& s = track.samples[static_cast<size_t>(f)];
    s.status = f == 3 ? PoseStatus::kInterpolated : PoseStatus::kObserved;
    s.score = 0.5 + 0.1 * f;
    s.X_WO = Eigen::Translation3d(0.1 * f, 0.2, 0.0) * Eigen::AngleAxisd(0.3 * f, Eigen::Vector3d::UnitZ());
  }
  tracks.tracks.push_back(track);
  db->WriteTracks(demo_id, tracks);
  tx.Commit();

  const DemoTracks read = db->ReadTracks(demo_id);
  ASSERT_EQ(read.tracks.size(), 2u);  // every domain object gets a track
  const ObjectTrack* box = read.Find(2);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->samples[2].status, PoseStatus::kMissing);
  EXPECT_EQ(box->samples[3].status, PoseStatus::kInterpolated);
  EXPECT_EQ(box->samples[4].status, PoseStatus::kObserved);
  EXPECT_TRUE(box->samples[4].X_WO.isApprox(track.samples[4].X_WO, 1e-12));
  EXPECT_NEAR(box->samples[1].score, 0.6, 1e-12);
  const ObjectTrack* bowl = read.Find(13);
  ASSERT_NE(bowl, nullptr);
  for (const auto& s : bowl->samples) EXPECT_FALSE(s.known());
  const PoseCounts counts = db->CountPoses(demo_id);
  EXPECT_EQ(counts.expected, 10);
  EXPECT_EQ(counts.observed, 3);
  EXPECT_EQ(counts.interpolated, 1);
}

TEST(Database, SegmentsAreOrderedAndEditedOnesSurviveAutomaticReplacement) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 100));
  db->ReplaceAutomaticSegments(demo_id, {{0, 13, 50, 60}, {0, 2, 10, 20}});
  auto segments = db->ReadSegments(demo_id);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].start_frame, 10);
  Segment edited = segments[1];
  edited.end_frame = 65;
  edited.origin = SegmentOrigin::kEdited;
  db->UpdateSegment(edited);
  db->ReplaceAutomaticSegments(demo_id, {{0, 2, 12, 22}, {0, 2, 70, 80}});
  segments = db->ReadSegments(demo_id);
  tx.Commit();
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].start_frame, 12);
  EXPECT_EQ(segments[1].id, edited.id);
  EXPECT_EQ(segments[1].end_frame, 65);
  EXPECT_EQ(segments[1].revision, 2);
  EXPECT_EQ(segments[1].origin, SegmentOrigin::kEdited);
}

TEST(Database, DecisionRoundTripMapsReferencesToCurrentIndices) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 100));
  db->ReplaceAutomaticSegments(demo_id, {{0, 2, 10, 20}, {0, 13, 30, 40}, {0, 13, 60, 70}});
  auto segments = db->ReadSegments(demo_id);
  std::vector<int64_t> ids;
  for (const auto& s : segments) ids.push_back(s.id);
  RunRecord run;
  run.method = "ours";
  run.seed = 7;
  run.program_version = "test";
  const int64_t run_id = db->WriteRun(run);

  SegmentDecision d;
  d.segment_index = 0;
  d.task_predicates = {"in_storage(cracker_box)"};
  d.blocked = {1, 2};
  d.unblocks = {2};
  d.observed_cost = 0.41;
  Hypothesis task;
  task.kind = HypothesisKind::kTask;
  task.atom = "in_storage(cracker_box)";
  task.cost_from_start = 0.38;
  task.cost_from_end = 0.0;
  task.log_likelihood = -0.03;
  task.path_from_start = {{0.6, 0.2, 0.0}, {0.6, 0.6, 0.0}};
  Hypothesis motion;
  motion.kind = HypothesisKind::kMotion;
  motion.cost_from_start = 0.12;
  motion.cost_from_end = 0.0;
  motion.log_likelihood = -0.29;
  motion.path_from_start = {{0.6, 0.2, 0.0}, {0.5, 0.3, 0.0}, {0.4, 0.3, 0.0}};
  d.hypotheses = {task, motion};
  d.decision = "task";
  d.intended = {"in_storage(cracker_box)"};
  d.margin = 0.26;
  db->WriteDecision(run_id, ids[0], 1, d, ids);
  // Deleting segment 1 shifts segment 2 to index 1.
  db->DeleteSegment(ids[1]);
  tx.Commit();

  const auto stored = db->ReadDecisions(run_id, demo_id);
  ASSERT_EQ(stored.size(), 1u);
  const SegmentDecision& r = stored[0].decision;
  EXPECT_EQ(r.blocked, (std::vector<int>{1}));
  EXPECT_EQ(r.unblocks, (std::vector<int>{1}));
  ASSERT_EQ(r.hypotheses.size(), 2u);
  EXPECT_EQ(r.hypotheses[1].kind, HypothesisKind::kMotion);
  EXPECT_TRUE(r.hypotheses[1].atom.empty());
  EXPECT_DOUBLE_EQ(r.hypotheses[0].cost_from_start, 0.38);
  ASSERT_EQ(r.hypotheses[1].path_from_start.size(), 3u);
  EXPECT_DOUBLE_EQ(r.hypotheses[1].path_from_start[2].x(), 0.4);
  EXPECT_EQ(r.hypotheses[0].path_from_start.size(), 2u);
  EXPECT_DOUBLE_EQ(r.margin, 0.26);
  EXPECT_EQ(r.decision, "task");
}

TEST(Database, DeletingADemoCascadesAndKeepsForeignKeysClean) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 100));
  db->ReplaceAutomaticSegments(demo_id, {{0, 2, 10, 20}});
  const auto segment = db->ReadSegments(demo_id).at(0);
  db->WriteLabel({segment.id, "intended", "clearly on purpose", ""});
  db->WriteEdit({0, demo_id, "label", "{}", "{}", "", false});
  db->DeleteDemo(demo_id);
  tx.Commit();
  EXPECT_EQ(db->NumDemos(), 0);
  EXPECT_FALSE(db->ReadLabel(segment.id).has_value());
  EXPECT_TRUE(db->ReadEdits().empty());
  EXPECT_TRUE(db->CheckIntegrity().empty());
}

// `motive history` shows edit ids; one must never come to name another
// edit after the redo branch it was on is dropped.
TEST(Database, EditIdsAreNeverReusedAfterTheRedoBranchIsDropped) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 100));
  const int64_t first = db->WriteEdit({0, demo_id, "label", "{}", "{}", "", false});
  const int64_t second = db->WriteEdit({0, demo_id, "label", "{}", "{}", "", false});
  db->SetEditUndone(second, true);
  db->DeleteUndoneEdits();  // a new edit after the undo drops the redo branch
  const int64_t third = db->WriteEdit({0, demo_id, "label", "{}", "{}", "", false});
  tx.Commit();
  EXPECT_GT(second, first);
  EXPECT_GT(third, second);
  const auto edits = db->ReadEdits();
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0].id, first);
  EXPECT_EQ(edits[1].id, third);
}

TEST(Database, DuplicateDemoNameIsAStoreError) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDemo(SmallDemo("000001"));
  try {
    db->WriteDemo(SmallDemo("000001"));
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("UNIQUE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motive
