// Poses corrected by hand in the store (schema version 4): a version-3
// project migrates (poses.corrected 0, pose_view with `corrected` as its last
// column, its status values as before), corrected samples round-trip, the
// rows of a frame range are read and written exactly, and the demo's
// fingerprint follows its pose edits.
#include "store/database.h"

#include "common/files.h"
#include "common/one_box_domain.h"
#include "common/sqlite_query.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::MakeTempDir;

fs::path VersionThreeFixture() { return fs::path(MOTIVE_SOURCE_DIR) / "tests" / "store" / "fixtures" / "schema_v3.db"; }

/// The columns of a table or view, in order, joined with commas.
std::string Columns(sqlite3* handle, const std::string& table) {
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(handle, ("PRAGMA table_info(" + table + ")").c_str(), -1, &statement, nullptr), SQLITE_OK);
  std::string columns;
  while (sqlite3_step(statement) == SQLITE_ROW)
    columns += (columns.empty() ? "" : ",") + std::string(reinterpret_cast<const char*>(sqlite3_column_text(statement, 1)));
  sqlite3_finalize(statement);
  return columns;
}

constexpr char kStatuses[] =
    "SELECT group_concat(status) FROM (SELECT DISTINCT status FROM pose_view ORDER BY status)";

TEST(PoseRows, AVersionThreeProjectMigratesWithNoPoseCorrected) {
  const auto dir = MakeTempDir("pose_rows");
  const std::string path = (dir / "v3.db").string();
  fs::copy_file(VersionThreeFixture(), path);
  std::string statuses_before;
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    EXPECT_EQ(testing::QueryText(raw, "PRAGMA user_version"), "3");
    EXPECT_EQ(Columns(raw, "poses").find("corrected"), std::string::npos);
    statuses_before = testing::QueryText(raw, kStatuses);
    sqlite3_close(raw);
  }
  {
    auto db = Database::Open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db->SchemaVersion(), 4);
    EXPECT_TRUE(db->CheckIntegrity().empty());
    for (const auto& demo : db->ReadAllDemos())
      for (const auto& track : db->ReadTracks(demo.id).tracks)
        for (const auto& sample : track.samples) EXPECT_FALSE(sample.corrected);
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(testing::QueryText(raw, "SELECT COUNT(*) FROM poses WHERE corrected <> 0"), "0");
  const std::string view = Columns(raw, "pose_view");
  EXPECT_EQ(view, "demo,object,frame,x,y,z,qw,qx,qy,qz,score,status,reason,corrected");
  EXPECT_EQ(testing::QueryText(raw, kStatuses), statuses_before);
  EXPECT_EQ(statuses_before, "interpolated,observed,rejected");
  EXPECT_EQ(testing::QueryText(raw, "SELECT COUNT(*) FROM pose_view WHERE corrected <> 0"), "0");
  sqlite3_close(raw);
  // A new file has the same columns.
  const std::string fresh = (dir / "fresh.db").string();
  Database::Open(fresh, Database::Mode::kCreate);
  ASSERT_EQ(sqlite3_open_v2(fresh.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(Columns(raw, "pose_view"), view);
  sqlite3_close(raw);
}

class PoseRowsDb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir("pose_rows");
    db_ = Database::Open((dir_ / "p.db").string(), Database::Mode::kCreate);
    domain_ = testing::OneBoxDomain();
    db_->WriteDomain(domain_, "{}", "sha");
    demo_id_ = db_->WriteDemo(testing::StoredDemoRecord("000001", 10));
    obj_id_ = domain_.objects.front().obj_id;
    tracks_.num_frames = 10;
    tracks_.fps = 30;
    ObjectTrack track;
    track.obj_id = obj_id_;
    track.samples.resize(10);
    for (int f = 0; f < 10; ++f) {
      PoseSample& s = track.samples[static_cast<size_t>(f)];
      s.X_WO.translation() = Eigen::Vector3d(0.1 * f, 0.2, 0.0);
      s.score = 0.9;
      s.status = f == 4 ? PoseStatus::kInterpolated : PoseStatus::kObserved;
    }
    track.samples[6].corrected = true;
    track.samples[8] = PoseSample{};
    RejectedPose rejected;
    rejected.frame = 8;
    rejected.score = 0.3;
    rejected.reason = "far";
    track.rejected = {rejected};
    tracks_.tracks = {track};
    db_->WriteTracks(demo_id_, tracks_);
  }

  fs::path dir_;
  std::unique_ptr<Database> db_;
  Domain domain_;
  int64_t demo_id_ = 0;
  int obj_id_ = 0;
  DemoTracks tracks_;
};

TEST_F(PoseRowsDb, CorrectedSamplesRoundTrip) {
  const DemoTracks read = db_->ReadTracks(demo_id_);
  const ObjectTrack& track = *read.Find(obj_id_);
  for (int f = 0; f < 10; ++f) EXPECT_EQ(track.samples[static_cast<size_t>(f)].corrected, f == 6) << f;
}

TEST_F(PoseRowsDb, FrameRowsAreReadAndWrittenExactly) {
  const auto rows = db_->ReadFramePoseRows(demo_id_, obj_id_, 3, 9);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0].frame, 3);
  EXPECT_EQ(rows[1].pose->status, 2);
  EXPECT_TRUE(rows[3].pose->corrected);
  EXPECT_FALSE(rows[5].pose.has_value());
  ASSERT_TRUE(rows[5].rejected.has_value());
  EXPECT_EQ(rows[5].rejected->reason, "far");
  EXPECT_EQ(rows[0].pose->x, 0.1 * 3);
  // Rewriting a changed range and then the rows read before restores them exactly.
  std::vector<FramePoseRows> changed = rows;
  changed[0].pose->x = 0.55;
  changed[0].pose->corrected = true;
  changed[1].pose.reset();
  changed[5].rejected.reset();
  changed[5].pose = rows[0].pose;
  db_->WriteFramePoseRows(demo_id_, obj_id_, changed);
  EXPECT_TRUE(db_->ReadFramePoseRows(demo_id_, obj_id_, 3, 9) == changed);
  EXPECT_FALSE(db_->ReadFramePoseRows(demo_id_, obj_id_, 3, 9) == rows);
  db_->WriteFramePoseRows(demo_id_, obj_id_, rows);
  EXPECT_TRUE(db_->ReadFramePoseRows(demo_id_, obj_id_, 3, 9) == rows);
  EXPECT_TRUE(db_->ReadFramePoseRows(demo_id_, obj_id_, 5, 4).empty());
}

TEST_F(PoseRowsDb, TheFingerprintFollowsPoseEdits) {
  const std::string before = db_->ReadDemoFingerprint(demo_id_, 0);
  EditRecord edit;
  edit.demo_id = demo_id_;
  edit.kind = "pose.set";
  edit.before_json = edit.after_json = "{}";
  const int64_t id = db_->WriteEdit(edit);
  const std::string after = db_->ReadDemoFingerprint(demo_id_, 0);
  EXPECT_NE(after, before);
  db_->SetEditUndone(id, true);
  EXPECT_NE(db_->ReadDemoFingerprint(demo_id_, 0), after);
  // A label's edit changes nothing a method reads.
  db_->SetEditUndone(id, false);
  edit.kind = "label";
  db_->WriteEdit(edit);
  EXPECT_EQ(db_->ReadDemoFingerprint(demo_id_, 0), after);
}

}  // namespace
}  // namespace motive
