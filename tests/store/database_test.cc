#include "store/database.h"

#include "common/mini_bundle.h"
#include "common/one_box_domain.h"
#include "common/sqlite_query.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::MakeTempDir;
using testing::ReadFile;

Domain SmallDomain() {
  Domain domain = testing::OneBoxDomain();
  domain.regions.push_back({"storage", {{0.3, 0.55}, {0.9, 0.55}, {0.9, 0.8}, {0.3, 0.8}}});
  domain.region_predicates.push_back({"in_storage", {"storage"}});
  ObjectModel bowl = domain.objects.front();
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
  // The bowl has no pose at all: it is not in the scene, so not missing.
  EXPECT_EQ(counts.expected, 5);
  EXPECT_EQ(counts.objects_present, 1);
  EXPECT_EQ(counts.observed, 3);
  EXPECT_EQ(counts.interpolated, 1);
  EXPECT_EQ(counts.rejected, 0);
  EXPECT_NEAR(counts.MissingFraction(), 0.4, 1e-12);
  EXPECT_FALSE(bowl->present());
  EXPECT_TRUE(box->rejected.empty());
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

/// One column of one row, as text ("NULL" for NULL), read with SQLite itself.
std::string QueryText(Database& db, const std::string& sql) { return testing::QueryText(db.handle(), sql); }

TEST(Database, SymmetriesRoundTripInMetresAndAreStoredInBopMillimetres) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Domain domain = SmallDomain();
  ContinuousSymmetry spin;
  spin.axis = Eigen::Vector3d(0, 0, 1);
  spin.offset = Eigen::Vector3d(0.001, -0.002, 0.05);
  domain.objects[1].symmetries.continuous.push_back(spin);  // the bowl
  Eigen::Isometry3d half_turn = Eigen::Isometry3d::Identity();
  half_turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.translation() = Eigen::Vector3d(0.0, 0.0, 0.105);
  domain.objects[0].symmetries.discrete.push_back(half_turn);  // the box
  {
    Transaction tx(*db);
    db->WriteDomain(domain, "{}", "sha");
    tx.Commit();
  }
  const Domain read = db->ReadDomain();
  ASSERT_EQ(read.objects.size(), 2u);
  const ObjectSymmetries& box = read.objects[0].symmetries;
  const ObjectSymmetries& bowl = read.objects[1].symmetries;
  EXPECT_TRUE(box.continuous.empty());
  ASSERT_EQ(box.discrete.size(), 1u);
  EXPECT_TRUE(box.discrete[0].matrix().isApprox(half_turn.matrix(), 1e-12)) << box.discrete[0].matrix();
  ASSERT_EQ(bowl.continuous.size(), 1u);
  EXPECT_TRUE(bowl.discrete.empty());
  EXPECT_TRUE(bowl.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(bowl.continuous[0].offset.isApprox(spin.offset, 1e-12)) << bowl.continuous[0].offset.transpose();

  // The column holds models_info.json's form: millimetres.
  const auto bowl_json = nlohmann::json::parse(QueryText(*db, "SELECT symmetries FROM objects WHERE obj_id = 13"));
  EXPECT_FALSE(bowl_json.contains("symmetries_discrete"));
  EXPECT_NEAR(bowl_json["symmetries_continuous"][0]["offset"][2].get<double>(), 50.0, 1e-9);
  const auto box_json = nlohmann::json::parse(QueryText(*db, "SELECT symmetries FROM objects WHERE obj_id = 2"));
  ASSERT_EQ(box_json["symmetries_discrete"][0].size(), 16u);
  EXPECT_NEAR(box_json["symmetries_discrete"][0][11].get<double>(), 105.0, 1e-9);
  EXPECT_NEAR(box_json["symmetries_discrete"][0][0].get<double>(), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(box_json["symmetries_discrete"][0][15].get<double>(), 1.0);

  // None declared: '{}'.
  Domain plain = SmallDomain();
  {
    Transaction tx(*db);
    db->WriteDomain(plain, "{}", "sha2");
    tx.Commit();
  }
  EXPECT_EQ(QueryText(*db, "SELECT symmetries FROM objects WHERE obj_id = 13"), "{}");
  EXPECT_TRUE(db->ReadDomain().objects[1].symmetries.empty());
}

TEST(Database, SymmetriesJsonOfAnotherShapeIsAStoreError) {
  EXPECT_TRUE(SymmetriesFromJson("{}").empty());
  EXPECT_TRUE(SymmetriesFromJson("").empty());
  for (const char* bad : {"[", "[]", "{\"symmetries_continuous\": 3}", "{\"symmetries_continuous\": [{}]}",
                          "{\"symmetries_continuous\": [{\"axis\": [0, 0]}]}",
                          "{\"symmetries_continuous\": [{\"axis\": [0, 0, 0]}]}",
                          "{\"symmetries_discrete\": [[1, 2, 3]]}", "{\"symmetries_discrete\": {}}"})
    EXPECT_THROW(SymmetriesFromJson(bad), StoreError) << bad;
}

DemoTracks TracksWithRejections(int frames) {
  DemoTracks tracks;
  tracks.num_frames = frames;
  tracks.fps = 30;
  ObjectTrack box;
  box.obj_id = 2;
  box.samples.resize(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    auto& s = box.samples[static_cast<size_t>(f)];
    s.status = PoseStatus::kObserved;
    s.score = 1.0;
    s.X_WO = Eigen::Translation3d(0.5, 0.2, 0.0) * Eigen::Isometry3d::Identity();
  }
  // Frames 4 and 5 were gross errors: 4 is interpolated over, 5 left missing.
  box.samples[4].status = PoseStatus::kInterpolated;
  box.samples[5].status = PoseStatus::kMissing;
  for (int f : {5, 4}) {  // out of order on purpose: ReadTracks sorts
    RejectedPose r;
    r.frame = f;
    r.X_WO = Eigen::Translation3d(0.5, 0.2 + 0.1 * f, 0.3) * Eigen::AngleAxisd(0.2 * f, Eigen::Vector3d::UnitX());
    r.score = 0.25 * f;
    r.reason = "jump " + std::to_string(f);
    box.rejected.push_back(r);
  }
  tracks.tracks.push_back(box);
  // The bowl: only one observation, and it was rejected. Still in the scene.
  ObjectTrack bowl;
  bowl.obj_id = 13;
  bowl.samples.resize(static_cast<size_t>(frames));
  RejectedPose under;
  under.frame = 2;
  under.X_WO = Eigen::Translation3d(0.5, 0.5, -0.4) * Eigen::Isometry3d::Identity();
  under.reason = "under the table";
  bowl.rejected.push_back(under);
  tracks.tracks.push_back(bowl);
  return tracks;
}

TEST(Database, RejectedPosesRoundTripBesideTheSamplesAndCount) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 10));
  const DemoTracks written = TracksWithRejections(10);
  db->WriteTracks(demo_id, written);
  tx.Commit();

  const DemoTracks read = db->ReadTracks(demo_id);
  const ObjectTrack* box = read.Find(2);
  ASSERT_NE(box, nullptr);
  ASSERT_EQ(box->rejected.size(), 2u);
  EXPECT_EQ(box->rejected[0].frame, 4);  // frame order
  EXPECT_EQ(box->rejected[1].frame, 5);
  EXPECT_EQ(box->rejected[1].reason, "jump 5");
  EXPECT_DOUBLE_EQ(box->rejected[1].score, 1.25);
  EXPECT_TRUE(box->rejected[1].X_WO.isApprox(written.tracks[0].rejected[0].X_WO, 1e-12));
  EXPECT_EQ(box->samples[4].status, PoseStatus::kInterpolated);
  EXPECT_EQ(box->samples[5].status, PoseStatus::kMissing);
  const ObjectTrack* bowl = read.Find(13);
  ASSERT_NE(bowl, nullptr);
  ASSERT_EQ(bowl->rejected.size(), 1u);
  EXPECT_TRUE(bowl->present());
  EXPECT_NE(read.FindPresent(13), nullptr);

  const PoseCounts counts = db->CountPoses(demo_id);
  EXPECT_EQ(counts.objects_present, 2);
  EXPECT_EQ(counts.expected, 20);
  EXPECT_EQ(counts.observed, 8);
  EXPECT_EQ(counts.interpolated, 1);
  EXPECT_EQ(counts.rejected, 3);
  EXPECT_EQ(db->ReadPresentObjects(demo_id), (std::vector<int>{2, 13}));
  EXPECT_EQ(db->NumRejectedPoses(), 3);

  // The views: pose_view has them as 'rejected' with the reason.
  EXPECT_EQ(QueryText(*db, "SELECT COUNT(*) FROM pose_view WHERE status = 'rejected'"), "3");
  EXPECT_EQ(QueryText(*db, "SELECT reason FROM pose_view WHERE status = 'rejected' AND object = 'bowl'"),
            "under the table");
  EXPECT_EQ(QueryText(*db, "SELECT COUNT(*) FROM pose_view WHERE status = 'observed' AND reason IS NULL"), "8");
  EXPECT_EQ(QueryText(*db, "SELECT COUNT(*) FROM pose_view WHERE status = 'interpolated'"), "1");
  EXPECT_EQ(QueryText(*db, "SELECT rejected_poses FROM demo_view"), "3");
  EXPECT_EQ(QueryText(*db, "SELECT expected_poses FROM demo_view"), "20");

  // Writing the tracks again replaces the rejected ones too; deleting the demo removes them.
  {
    Transaction again(*db);
    DemoTracks fewer = written;
    fewer.tracks[1].rejected.clear();
    db->WriteTracks(demo_id, fewer);
    again.Commit();
  }
  EXPECT_EQ(db->NumRejectedPoses(), 2);
  EXPECT_EQ(db->CountPoses(demo_id).expected, 10);  // the bowl is absent now
  EXPECT_EQ(db->ReadPresentObjects(demo_id), (std::vector<int>{2}));
  {
    Transaction gone(*db);
    db->DeleteDemo(demo_id);
    gone.Commit();
  }
  EXPECT_EQ(db->NumRejectedPoses(), 0);
  EXPECT_TRUE(db->CheckIntegrity().empty());
}

TEST(Database, ADemoKeepsTheTrackFilterParametersItWasImportedWith) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  DemoRecord demo = SmallDemo("000001");
  demo.track_filter_json = R"({"filter_enabled":1.0,"filter_max_speed":2.5})";
  db->WriteDemo(demo);
  db->WriteDemo(SmallDemo("000002"));
  tx.Commit();
  EXPECT_EQ(db->ReadDemo("000001")->track_filter_json, demo.track_filter_json);
  EXPECT_EQ(db->ReadDemo("000002")->track_filter_json, "{}");
  // The fingerprint (what `reason` checks before it writes) sees it.
  const int64_t id = db->ReadDemo("000001")->id;
  const std::string before = db->ReadDemoFingerprint(id, 0);
  sqlite3_exec(db->handle(), "UPDATE demos SET track_filter = '{}' WHERE name = '000001'", nullptr, nullptr, nullptr);
  EXPECT_NE(db->ReadDemoFingerprint(id, 0), before);
}

TEST(Database, DecisionUncertaintyRoundTripsAndOldRowsReadAsCertain) {
  const auto dir = MakeTempDir("db");
  auto db = Database::Open((dir / "p.db").string());
  Transaction tx(*db);
  db->WriteDomain(SmallDomain(), "{}", "sha");
  const int64_t demo_id = db->WriteDemo(SmallDemo("000001", 100));
  db->ReplaceAutomaticSegments(demo_id, {{0, 2, 10, 20}, {0, 13, 30, 40}});
  std::vector<int64_t> ids;
  for (const auto& s : db->ReadSegments(demo_id)) ids.push_back(s.id);
  RunRecord run;
  run.method = "ours";
  run.program_version = "test";
  const int64_t run_id = db->WriteRun(run);
  SegmentDecision d;
  d.decision = "task";
  d.margin = 0.1;
  d.uncertain = true;
  d.uncertainty = "2 of 20 resamplings of the measured noise (4.1 mm) flip it to motion.";
  db->WriteDecision(run_id, ids[0], 1, d, ids);
  d.segment_index = 1;
  d.uncertain = false;
  d.uncertainty = "No resampling of the measured noise flips it.";
  db->WriteDecision(run_id, ids[1], 1, d, ids);
  tx.Commit();

  auto stored = db->ReadDecisions(run_id, demo_id);
  ASSERT_EQ(stored.size(), 2u);
  EXPECT_TRUE(stored[0].decision.uncertain);
  EXPECT_EQ(stored[0].decision.uncertainty, "2 of 20 resamplings of the measured noise (4.1 mm) flip it to motion.");
  EXPECT_FALSE(stored[1].decision.uncertain);
  EXPECT_EQ(stored[1].decision.uncertainty, "No resampling of the measured noise flips it.");
  EXPECT_EQ(QueryText(*db, "SELECT uncertain FROM decisions WHERE segment_id = " + std::to_string(ids[0])), "1");
  const auto evidence = nlohmann::json::parse(
      QueryText(*db, "SELECT evidence FROM decisions WHERE segment_id = " + std::to_string(ids[0])));
  EXPECT_EQ(evidence.at("uncertain"), true);
  EXPECT_EQ(evidence.at("uncertainty").get<std::string>(),
            "2 of 20 resamplings of the measured noise (4.1 mm) flip it to motion.");
  EXPECT_EQ(QueryText(*db, "SELECT uncertain FROM segment_view WHERE segment_id = " + std::to_string(ids[0])), "1");

  // A row as version 2 wrote it: no column value, no keys in the evidence.
  ASSERT_EQ(sqlite3_exec(db->handle(),
                         ("UPDATE decisions SET uncertain = NULL, evidence = '{\"task_predicates\": [], \"blocked\": [], "
                          "\"unblocks\": [], \"intended\": [], \"reason\": \"old\", \"hypotheses\": []}' "
                          "WHERE segment_id = " + std::to_string(ids[0])).c_str(),
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  stored = db->ReadDecisions(run_id, demo_id);
  EXPECT_FALSE(stored[0].decision.uncertain);
  EXPECT_EQ(stored[0].decision.uncertainty, "");
  EXPECT_EQ(stored[0].decision.reason, "old");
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
