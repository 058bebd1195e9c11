// One demo read once (store/demo_snapshot.h): what each option reads, that
// the reads agree with one commit, and a run's parameters read back.
#include "store/demo_snapshot.h"

#include "common/mini_bundle.h"
#include "common/one_box_domain.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using testing::MakeTempDir;

struct Project {
  std::unique_ptr<Database> db;
  int64_t demo_id = 0;
  int64_t run_id = 0;
  int64_t segment_id = 0;

  Project() {
    db = Database::Open((MakeTempDir("snapshot") / "p.db").string());
    const Domain domain = testing::OneBoxDomain();
    const DemoRecord demo = testing::StoredDemoRecord("000001", 10);
    Transaction tx(*db);
    db->WriteDomain(domain, "{}", "sha");
    demo_id = db->WriteDemo(demo);
    DemoTracks tracks;
    tracks.fps = 30;
    tracks.num_frames = 10;
    ObjectTrack track;
    track.obj_id = 2;
    track.samples.resize(10);
    for (auto& s : track.samples) s.status = PoseStatus::kObserved;
    tracks.tracks.push_back(track);
    db->WriteTracks(demo_id, tracks);
    Segment segment;
    segment.obj_id = 2;
    segment.start_frame = 2;
    segment.end_frame = 6;
    segment_id = db->InsertSegment(demo_id, segment);
    db->WriteLabel({segment_id, "intended", "by hand", "2026-12-17T00:00:00Z"});
    RunRecord run;
    run.method = "ours";
    run.params_json = R"({"beta": 3.0, "swept_hull_max_poses": 16, "seg_rest_frames": 4})";
    run.status = "complete";
    run_id = db->WriteRun(run);
    SegmentDecision decision;
    decision.segment_index = 0;
    decision.decision = "task";
    db->WriteDecision(run_id, segment_id, 1, decision, {segment_id});
    db->WriteGoal(run_id, demo_id, {"in_storage(cracker_box)"});
    tx.Commit();
  }
};

TEST(DemoSnapshotTest, ReadsWhatItIsAskedFor) {
  Project p;
  const auto bare = DemoSnapshot::Read(*p.db, "000001", {});
  ASSERT_TRUE(bare.has_value());
  EXPECT_EQ(bare->demo.id, p.demo_id);
  ASSERT_EQ(bare->segments.size(), 1u);
  EXPECT_FALSE(bare->domain || bare->tracks || bare->camera || bare->goal);
  EXPECT_TRUE(bare->labels.empty() && bare->runs.empty() && bare->decisions.empty() && bare->fingerprint.empty());

  DemoSnapshotOptions all;
  all.domain = all.tracks = all.labels = all.every_run = all.fingerprint = true;
  all.run_id = p.run_id;
  const auto full = DemoSnapshot::ReadById(*p.db, p.demo_id, all);
  ASSERT_TRUE(full.has_value());
  EXPECT_EQ(full->domain->objects.size(), 1u);
  EXPECT_EQ(full->tracks->tracks.size(), 1u);
  EXPECT_EQ(full->labels.at(p.segment_id).judgement, "intended");
  ASSERT_EQ(full->runs.size(), 1u);
  EXPECT_EQ(full->runs[0].decisions.size(), 1u);
  ASSERT_EQ(full->decisions.size(), 1u);
  EXPECT_EQ(full->decisions[0].decision.decision, "task");
  EXPECT_EQ(full->goal->atoms, std::vector<std::string>{"in_storage(cracker_box)"});
  EXPECT_EQ(full->fingerprint, p.db->ReadDemoFingerprint(p.demo_id, p.run_id));

  EXPECT_FALSE(DemoSnapshot::Read(*p.db, "000099", all).has_value());
}

TEST(DemoSnapshotTest, ReadsInsideTheCallersTransaction) {
  Project p;
  Transaction tx(*p.db);
  p.db->DeleteSegment(p.segment_id);
  // Inside the write transaction the snapshot sees its uncommitted change.
  const auto inside = DemoSnapshot::Read(*p.db, "000001", {});
  ASSERT_TRUE(inside.has_value());
  EXPECT_TRUE(inside->segments.empty());
}

TEST(DemoSnapshotTest, RunReasoningParamsReadsTheStoredValuesOverTheDefaults) {
  Project p;
  const RunRecord run = *p.db->ReadRun(p.run_id);
  const ReasoningParams params = RunReasoningParams(run);
  EXPECT_DOUBLE_EQ(params.beta, 3.0);
  EXPECT_EQ(params.swept_hull_max_poses, 16);
  EXPECT_EQ(params.smoothing_half_window, ReasoningParams().smoothing_half_window);
  RunRecord unreadable = run;
  unreadable.params_json = "not json";
  EXPECT_DOUBLE_EQ(RunReasoningParams(unreadable).beta, ReasoningParams().beta);
}

}  // namespace
}  // namespace motive
