// Correcting poses by hand (`motive pose set|reject|interpolate`) on a
// reasoned kitchen project: what each writes (corrected rows, rejected rows
// with their reason), the decisions it marks stale and only those, history,
// undo and redo (refused after a change outside the history), the shell,
// `export bop` of a corrected track, and every refusal (one line, exit 1 or
// 2, the project file unchanged).
#include "kitchen_project.h"
#include "reasoning/pose_edits.h"
#include "reasoning/segment_edits.h"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;

/// Every value of every row a query returns, as one text.
std::string QueryText(const std::string& path, const std::string& sql) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(raw);
  std::string text;
  while (statement != nullptr && sqlite3_step(statement) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(statement); ++c) {
      const unsigned char* value = sqlite3_column_text(statement, c);
      text += (value ? reinterpret_cast<const char*>(value) : "NULL") + std::string("|");
    }
    text += "\n";
  }
  sqlite3_finalize(statement);
  sqlite3_close(raw);
  return text;
}

/// What a pose edit may touch: the pose rows, the rejected rows, the edit history, the stale flags.
std::string ProjectState(const std::string& db) {
  return QueryText(db, "SELECT * FROM poses ORDER BY demo_id, obj_id, frame") +
         QueryText(db, "SELECT * FROM rejected_poses ORDER BY demo_id, obj_id, frame") +
         QueryText(db, "SELECT id, kind, undone FROM edits ORDER BY id") +
         QueryText(db, "SELECT run_id, segment_id, stale FROM decisions ORDER BY run_id, segment_id") +
         QueryText(db, "SELECT run_id, demo_id, stale FROM goals ORDER BY run_id, demo_id");
}

/// The pose rows and rejected rows alone (undo restores them; stale flags stay set).
std::string PoseRowsState(const std::string& db) {
  return QueryText(db, "SELECT * FROM poses ORDER BY demo_id, obj_id, frame") +
         QueryText(db, "SELECT * FROM rejected_poses ORDER BY demo_id, obj_id, frame");
}

class PoseEditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("pose_edit");
    db_ = testing::KitchenProjectCopy(dir_);
    // Opening for writing migrates the cached project, made by this binary, if it is older.
    auto db = Database::Open(db_, Database::Mode::kReadWrite);
    const auto demos = db->ReadAllDemos();
    ASSERT_GE(demos.size(), 2u);
    demo_ = demos[0];
    segments_ = db->ReadSegments(demo_.id);
    ASSERT_GE(segments_.size(), 3u);
    domain_ = db->ReadDomain();
    tracks_ = db->ReadTracks(demo_.id);
    // The first segment's object, in the middle of its motion.
    object_ = domain_.FindObjectById(segments_[0].obj_id)->name;
    obj_id_ = segments_[0].obj_id;
    frame_ = (segments_[0].start_frame + segments_[0].end_frame) / 2;
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  std::string Demo() const { return demo_.info.id; }
  std::string Frame() const { return std::to_string(frame_); }
  DemoTracks Tracks() {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    return db->ReadTracks(demo_.id);
  }
  const PoseSample& SampleOf(const DemoTracks& tracks, int obj_id, int frame) {
    return tracks.Find(obj_id)->samples[static_cast<size_t>(frame)];
  }
  /// A refusal: exit `code`, one line on stderr containing `message`, nothing changed.
  void ExpectRefused(const std::vector<std::string>& args, int code, const std::string& message) {
    const std::string before = ProjectState(db_);
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, code) << r.out << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << "stderr: " << r.err;
    // A usage error adds the line that points to the command's --help.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), code == 2 ? 2 : 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(ProjectState(db_), before) << "the project changed after a refused " << args[0] << " " << args[1];
  }

  fs::path dir_;
  std::string db_;
  DemoRecord demo_;
  std::vector<Segment> segments_;
  Domain domain_;
  DemoTracks tracks_;
  std::string object_;
  int obj_id_ = 0;
  int frame_ = 0;
};

TEST_F(PoseEditTest, SetWritesACorrectedObservedPoseKeepingTheOrientation) {
  const PoseSample before = SampleOf(tracks_, obj_id_, frame_);
  ASSERT_TRUE(before.known());
  const CommandResult r = Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("edit 1: demo " + Demo() + " " + object_ + " frame " + Frame() +
                       ": pose set to (0.500, 0.300, 0.020) m"),
            std::string::npos)
      << r.out;
  const PoseSample after = SampleOf(Tracks(), obj_id_, frame_);
  EXPECT_EQ(after.status, PoseStatus::kObserved);
  EXPECT_TRUE(after.corrected);
  EXPECT_TRUE(after.X_WO.translation().isApprox(Eigen::Vector3d(0.5, 0.3, 0.02), 1e-12));
  EXPECT_TRUE(after.X_WO.linear().isApprox(before.X_WO.linear(), 1e-9));
  // Only that row changed, and the view says it was corrected (its last column).
  EXPECT_FALSE(SampleOf(Tracks(), obj_id_, frame_ - 1).corrected);
  EXPECT_EQ(QueryText(db_, "SELECT status, corrected FROM pose_view WHERE demo = '" + Demo() + "' AND object = '" +
                               object_ + "' AND frame = " + Frame()),
            "observed|1|\n");
  EXPECT_EQ(QueryText(db_, "SELECT COUNT(*) FROM poses WHERE corrected = 1"), "1|\n");
  const CommandResult history = Run({"history", "--json"});
  ASSERT_EQ(history.code, 0) << history.err;
  const json edits = json::parse(history.out);
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0]["kind"], "pose.set");
  EXPECT_EQ(edits[0]["before"]["object"], object_);
  EXPECT_EQ(edits[0]["before"]["frames"][0]["pose"]["corrected"], false);
  EXPECT_EQ(edits[0]["after"]["frames"][0]["pose"]["x"], 0.5);
  EXPECT_EQ(edits[0]["after"]["frames"][0]["pose"]["corrected"], true);
}

TEST_F(PoseEditTest, SetWithRollPitchYawInDegrees) {
  const CommandResult r =
      Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02", "--rpy", "10,-20,30"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rpy (10.0, -20.0, 30.0)°"), std::string::npos) << r.out;
  EXPECT_TRUE(SampleOf(Tracks(), obj_id_, frame_).X_WO.linear().isApprox(RotationFromRpyDegrees(10, -20, 30), 1e-9));
}

TEST_F(PoseEditTest, MarksStaleTheDecisionsThatReadTheFrameAndOnlyThose) {
  const CommandResult r =
      Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  std::set<int> reported;
  for (const auto& i : out["stale_segments"]) reported.insert(i.get<int>());
  // The moved segment's own decision is stale; the frame is inside its motion.
  EXPECT_TRUE(reported.count(0)) << r.out;
  // The rule's: a decision whose dependencies hold the frame.
  for (size_t i = 0; i < segments_.size(); ++i) {
    const auto deps = DecisionPoseDependencies(tracks_, segments_, static_cast<int>(i), ReasoningParams().smoothing_half_window);
    const bool reads = std::any_of(deps.begin(), deps.end(), [&](const PoseFrames& d) {
      return d.Overlaps({obj_id_, frame_, frame_});
    });
    if (reads) {
      EXPECT_TRUE(reported.count(static_cast<int>(i))) << "segment " << i;
    }
  }
  EXPECT_LT(reported.size(), segments_.size()) << "every decision of the demo was marked stale";
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto run = db->ReadLatestRun();
  ASSERT_TRUE(run);
  for (const auto& d : db->ReadDecisions(run->id, demo_.id)) {
    const int index = IndexOfSegment(segments_, d.segment_id);
    EXPECT_EQ(d.stale, reported.count(index) > 0) << "segment " << index;
  }
  EXPECT_TRUE(db->ReadGoal(run->id, demo_.id)->stale);
  // Other demos are untouched.
  for (const auto& other : db->ReadAllDemos()) {
    if (other.id == demo_.id) continue;
    for (const auto& d : db->ReadDecisions(run->id, other.id)) EXPECT_FALSE(d.stale);
    EXPECT_FALSE(db->ReadGoal(run->id, other.id)->stale);
  }
  // The text says which and that reason recomputes them; segments keep their frames.
  const CommandResult again = Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.03"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("stale: segment"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("and the goal of demo " + Demo() + " (`reason` recomputes only these)"), std::string::npos);
  EXPECT_EQ(db->ReadSegments(demo_.id).size(), segments_.size());
  for (size_t i = 0; i < segments_.size(); ++i) {
    EXPECT_EQ(db->ReadSegments(demo_.id)[i].start_frame, segments_[i].start_frame);
    EXPECT_EQ(db->ReadSegments(demo_.id)[i].revision, segments_[i].revision);
  }
}

TEST_F(PoseEditTest, RejectMovesObservedPosesToRejectedAndRemovesInterpolatedOnes) {
  const int first = frame_ - 2, last = frame_ + 2;
  const CommandResult r =
      Run({"pose", "reject", Demo(), object_, "--frames", std::to_string(first) + "-" + std::to_string(last)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("5 observed poses rejected, 0 interpolated or corrected removed"), std::string::npos) << r.out;
  const DemoTracks after = Tracks();
  for (int f = first; f <= last; ++f) EXPECT_FALSE(SampleOf(after, obj_id_, f).known()) << f;
  EXPECT_TRUE(SampleOf(after, obj_id_, first - 1).known());
  const auto& rejected = after.Find(obj_id_)->rejected;
  const int by_hand = static_cast<int>(std::count_if(rejected.begin(), rejected.end(), [](const RejectedPose& p) {
    return p.reason == "rejected by hand (motive pose reject)";
  }));
  EXPECT_EQ(by_hand, 5);
  // The pose the tracker reported is what is kept.
  for (const RejectedPose& p : rejected) {
    if (p.frame == frame_) {
      EXPECT_TRUE(p.X_WO.translation().isApprox(SampleOf(tracks_, obj_id_, frame_).X_WO.translation(), 1e-12));
    }
  }
  // Interpolating over them fills the frames from the observed poses either side.
  const CommandResult filled =
      Run({"pose", "interpolate", Demo(), object_, "--frames", std::to_string(first) + "-" + std::to_string(last)});
  ASSERT_EQ(filled.code, 0) << filled.err;
  EXPECT_NE(filled.out.find("interpolated between frames " + std::to_string(first - 1) + " and " +
                            std::to_string(last + 1) + " (0 observed poses replaced)"),
            std::string::npos)
      << filled.out;
  const DemoTracks interpolated = Tracks();
  const Eigen::Vector3d a = SampleOf(tracks_, obj_id_, first - 1).X_WO.translation();
  const Eigen::Vector3d b = SampleOf(tracks_, obj_id_, last + 1).X_WO.translation();
  for (int f = first; f <= last; ++f) {
    const PoseSample& s = SampleOf(interpolated, obj_id_, f);
    EXPECT_EQ(s.status, PoseStatus::kInterpolated);
    EXPECT_TRUE(s.corrected);
    const double t = static_cast<double>(f - (first - 1)) / (last + 1 - (first - 1));
    EXPECT_TRUE(s.X_WO.translation().isApprox(a + t * (b - a), 1e-9)) << f;
  }
  // Rejecting interpolated poses removes them, without a rejected row of their own.
  const CommandResult removed = Run({"pose", "reject", Demo(), object_, "--frames", std::to_string(first)});
  ASSERT_EQ(removed.code, 0) << removed.err;
  EXPECT_NE(removed.out.find("0 observed poses rejected, 1 interpolated or corrected removed"), std::string::npos) << removed.out;
  EXPECT_EQ(static_cast<int>(Tracks().Find(obj_id_)->rejected.size()), static_cast<int>(rejected.size()));
  // So does rejecting a pose set by hand: the tracker never reported it.
  ASSERT_EQ(Run({"pose", "set", Demo(), object_, "--frame", std::to_string(first - 1), "--xyz", "0.5,0.3,0.02"}).code, 0);
  const CommandResult hand = Run({"pose", "reject", Demo(), object_, "--frames", std::to_string(first - 1)});
  ASSERT_EQ(hand.code, 0) << hand.err;
  EXPECT_NE(hand.out.find("0 observed poses rejected, 1 interpolated or corrected removed"), std::string::npos)
      << hand.out;
  EXPECT_FALSE(SampleOf(Tracks(), obj_id_, first - 1).known());
  EXPECT_EQ(static_cast<int>(Tracks().Find(obj_id_)->rejected.size()), static_cast<int>(rejected.size()));
}

TEST_F(PoseEditTest, InterpolateKeepsTheObservationsItReplacesAsRejected) {
  const CommandResult r = Run({"pose", "interpolate", Demo(), object_, "--frames", Frame() + "-" + Frame()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(1 observed pose replaced)"), std::string::npos) << r.out;
  const DemoTracks after = Tracks();
  EXPECT_EQ(SampleOf(after, obj_id_, frame_).status, PoseStatus::kInterpolated);
  const auto& rejected = after.Find(obj_id_)->rejected;
  EXPECT_TRUE(std::any_of(rejected.begin(), rejected.end(), [&](const RejectedPose& p) {
    return p.frame == frame_ && p.reason == "replaced by hand (motive pose interpolate)";
  }));
}

TEST_F(PoseEditTest, UndoAndRedoRestoreTheRowsExactly) {
  const std::string original = PoseRowsState(db_);
  ASSERT_EQ(Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02"}).code, 0);
  const std::string set = PoseRowsState(db_);
  const std::string range = std::to_string(frame_ - 3) + "-" + std::to_string(frame_ + 3);
  ASSERT_EQ(Run({"pose", "reject", Demo(), object_, "--frames", range}).code, 0);
  const std::string rejected = PoseRowsState(db_);
  ASSERT_EQ(Run({"pose", "interpolate", Demo(), object_, "--frames", range}).code, 0);
  const std::string interpolated = PoseRowsState(db_);

  const CommandResult undo = Run({"undo"});
  ASSERT_EQ(undo.code, 0) << undo.err;
  EXPECT_NE(undo.out.find("undid edit 3 (pose.interpolate): demo " + Demo() + " " + object_), std::string::npos)
      << undo.out;
  EXPECT_EQ(PoseRowsState(db_), rejected);
  ASSERT_EQ(Run({"undo"}).code, 0);
  EXPECT_EQ(PoseRowsState(db_), set);
  ASSERT_EQ(Run({"undo"}).code, 0);
  EXPECT_EQ(PoseRowsState(db_), original);
  const CommandResult nothing = Run({"undo"});
  EXPECT_EQ(nothing.code, 1);
  for (const std::string& expected : {set, rejected, interpolated}) {
    const CommandResult redo = Run({"redo"});
    ASSERT_EQ(redo.code, 0) << redo.err;
    EXPECT_EQ(PoseRowsState(db_), expected);
  }
  const CommandResult history = Run({"history"});
  EXPECT_NE(history.out.find("pose.set"), std::string::npos) << history.out;
  EXPECT_NE(history.out.find("pose.reject"), std::string::npos);
  EXPECT_NE(history.out.find("pose.interpolate"), std::string::npos);
  // A pose edit and a segment edit undo in order.
  ASSERT_EQ(Run({"segment", "nudge", Demo(), "1", "--end", "-1"}).code, 0);
  ASSERT_EQ(Run({"undo"}).code, 0);
  EXPECT_EQ(PoseRowsState(db_), interpolated);
  ASSERT_EQ(Run({"undo"}).code, 0);
  EXPECT_EQ(PoseRowsState(db_), rejected);
}

TEST_F(PoseEditTest, UndoIsRefusedAfterTheRowsChangedOutsideTheHistory) {
  ASSERT_EQ(Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02"}).code, 0);
  {
    // As a re-import does: the demo's poses rewritten from the source.
    auto db = Database::Open(db_, Database::Mode::kReadWrite);
    Transaction tx(*db);
    db->WriteTracks(demo_.id, tracks_);
    tx.Commit();
  }
  ExpectRefused({"undo"}, 1,
                "undo: the poses of " + object_ + " in frames " + Frame() + "–" + Frame() + " of demo " + Demo() +
                    " were changed after edit 1 (pose.set) outside the edit history (re-imported?); cannot undo it");
}

TEST_F(PoseEditTest, TheShellHasTheCommandsWithTheCurrentDemo) {
  const CommandResult r = testing::RunExecutable(
      {"shell", "--db", db_},
      "open " + Demo() + "\npose set " + object_ + " --frame " + Frame() + " --xyz 0.5,0.3,0.02\nhistory\nundo\n", dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pose set to (0.500, 0.300, 0.020) m"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("undid edit 1 (pose.set)"), std::string::npos) << r.out;
  EXPECT_FALSE(SampleOf(Tracks(), obj_id_, frame_).corrected);
}

TEST_F(PoseEditTest, ExportBopWritesTheCorrectedPoseInMillimetresInTheCameraFrame) {
  ASSERT_EQ(Run({"pose", "set", Demo(), object_, "--frame", Frame(), "--xyz", "0.5,0.3,0.02", "--rpy", "0,0,45"}).code,
            0);
  const fs::path out = dir_ / "bop";
  const CommandResult r = Run({"export", "bop", Demo(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const json gt = json::parse(testing::ReadFile(out / "demos" / Demo() / "scene_gt.json"));
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const CameraFrame camera = db->ReadCamera(demo_.id).At(frame_);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.5, 0.3, 0.02);
  X_WO.linear() = RotationFromRpyDegrees(0, 0, 45);
  const Eigen::Isometry3d X_CO = camera.X_CW * X_WO;
  bool found = false;
  for (const auto& entry : gt.at(Frame())) {
    if (entry.at("obj_id") != obj_id_) continue;
    found = true;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(entry.at("cam_t_m2c")[k].get<double>(), X_CO.translation()[k] * 1e3, 1e-3);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(entry.at("cam_R_m2c")[k].get<double>(), X_CO.linear()(k / 3, k % 3), 1e-6);
  }
  EXPECT_TRUE(found) << "no pose of " << object_ << " at frame " << Frame();
}

TEST_F(PoseEditTest, EveryBadInputIsOneLineAndChangesNothing) {
  const std::string last = std::to_string(demo_.info.num_frames - 1);
  const std::string past = std::to_string(demo_.info.num_frames);
  ExpectRefused({"pose", "set", "999999", object_, "--frame", "1", "--xyz", "0,0,0"}, 1,
                "pose set: no demo \"999999\" in " + db_);
  ExpectRefused({"pose", "set", Demo(), "spoon", "--frame", "1", "--xyz", "0,0,0"}, 1,
                "pose set: no object \"spoon\" in the domain (objects: ");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", past, "--xyz", "0,0,0"}, 1,
                "pose set: frame " + past + " is outside demo " + Demo() + " (frames 0–" + last + ")");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", "1", "--xyz", "0,0"}, 2,
                "pose set: --xyz takes X,Y,Z in metres (three numbers separated by commas), not \"0,0\"");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", "1", "--xyz", "0,0,zero"}, 2, "not \"0,0,zero\"");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", "1", "--xyz", "0,0,0", "--rpy", "90"}, 2,
                "pose set: --rpy takes R,P,Y in degrees (three numbers separated by commas), not \"90\"");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", "1", "--xyz", "0,0,nan"}, 2, "--xyz takes");
  ExpectRefused({"pose", "set", Demo(), object_, "--frame", "-1", "--xyz", "0,0,0"}, 2, "--frame");
  // One positional is the object of the shell's current demo (the command table's rule); outside the shell there is none.
  ExpectRefused({"pose", "set", object_, "--frame", "1", "--xyz", "0,0,0"}, 2,
                "pose set: name the demo (pose set DEMO), or `open` one in the shell");
  ExpectRefused({"pose", "set", Demo(), object_, "extra", "--frame", "1", "--xyz", "0,0,0"}, 2, "pose set");
  ExpectRefused({"pose", "reject", Demo(), object_, "--frames", "12-5"}, 2,
                "pose reject: --frames 12-5 runs backwards (12 is after 5)");
  ExpectRefused({"pose", "reject", Demo(), object_, "--frames", "a-5"}, 2,
                "pose reject: --frames takes A-B (the first and last frame, inclusive) or one frame A, not \"a-5\"");
  ExpectRefused({"pose", "interpolate", Demo(), object_, "--frames", "5-"}, 2, "not \"5-\"");
  ExpectRefused({"pose", "reject", Demo(), object_, "--frames", "5-" + past}, 1,
                "pose reject: frame " + past + " is outside demo " + Demo());
  // Nothing to reject: frames already rejected.
  ASSERT_EQ(Run({"pose", "reject", Demo(), object_, "--frames", Frame()}).code, 0);
  ExpectRefused({"pose", "reject", Demo(), object_, "--frames", Frame()}, 1,
                "pose reject: demo " + Demo() + " " + object_ + " has no pose in frames " + Frame() + "–" + Frame() +
                    "; nothing to reject");
  ExpectRefused({"pose", "interpolate", Demo(), object_, "--frames", "0-" + last}, 1,
                "pose interpolate: demo " + Demo() + " " + object_ + " has no observed pose before frame 0 nor after "
                "frame " + last + " to interpolate frames 0–" + last + " from");
  ExpectRefused({"pose", "interpolate", Demo(), object_, "--frames", "0-3"}, 1,
                "has no observed pose before frame 0 to interpolate frames 0–3 from");
}

TEST_F(PoseEditTest, HelpNamesTheUnitsAndTheConvention) {
  const CommandResult r = testing::RunInProcess({"pose", "set", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--xyz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("roll, pitch, yaw in degrees, extrinsic X-Y-Z"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("metres"), std::string::npos) << r.out;
  const CommandResult top = testing::RunInProcess({"pose", "--help"});
  EXPECT_NE(top.out.find("interpolate"), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("`motive undo`"), std::string::npos) << top.out;
}

}  // namespace
}  // namespace motive
