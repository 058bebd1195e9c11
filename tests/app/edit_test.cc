// Segment edits and labels on a reasoned kitchen project: what each edit
// writes, every refusal (exit 1, one line naming the problem, the project
// file unchanged), the warning for a range where the object stands still,
// and undo/redo round trips through the stored history.
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

/// Everything an edit may touch: segments (id, object, frames, origin), labels,
/// the history, and the stale flags and revisions of every decision.
std::string Fingerprint(const std::string& db_path, bool with_revisions = true) {
  auto db = Database::Open(db_path, Database::Mode::kReadOnly);
  std::ostringstream s;
  for (const auto& demo : db->ReadAllDemos()) {
    s << demo.info.id << "{";
    for (const auto& seg : db->ReadSegments(demo.id)) {
      s << seg.id << ":" << seg.obj_id << ":" << seg.start_frame << "-" << seg.end_frame << ":"
        << static_cast<int>(seg.origin);
      if (with_revisions) s << ":r" << seg.revision;
      if (const auto label = db->ReadLabel(seg.id)) s << ":" << label->judgement << "/" << label->note;
      s << ";";
    }
    // Without revisions, the state as a person sees it: undo restores segments
    // and labels, while the decisions it touched are left to recompute.
    if (with_revisions)
      for (const auto& run : db->ReadRuns())
        for (const auto& d : db->ReadDecisions(run.id, demo.id))
          s << "d" << d.segment_id << (d.stale ? "s" : "") << "r" << d.segment_revision << ";";
    s << "}";
  }
  if (with_revisions)
    for (const auto& e : db->ReadEdits()) s << "e" << e.id << e.kind << e.undone << ";";
  return s.str();
}

class EditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("edit");
    db_ = testing::KitchenProjectCopy(dir_);
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const auto demos = db->ReadAllDemos();
    ASSERT_GE(demos.size(), 1u);
    demo_ = demos[0];
    segments_ = db->ReadSegments(demo_.id);
    ASSERT_GE(segments_.size(), 3u);
    domain_ = db->ReadDomain();
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  std::vector<Segment> Segments() {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    return db->ReadSegments(demo_.id);
  }
  /// An object with two segments, and the index of its first one.
  std::optional<std::pair<int, int>> TwoSegmentsOfOneObject() {
    for (size_t i = 0; i < segments_.size(); ++i)
      for (size_t j = i + 1; j < segments_.size(); ++j)
        if (segments_[i].obj_id == segments_[j].obj_id) return std::make_pair(static_cast<int>(i), static_cast<int>(j));
    return std::nullopt;
  }
  std::string Name(int obj_id) { return domain_.FindObjectById(obj_id)->name; }
  /// Asserts a refusal: exit 1, one line on stderr containing `message`, nothing changed.
  void ExpectRefused(const std::vector<std::string>& args, const std::string& message) {
    const std::string before = Fingerprint(db_);
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(Fingerprint(db_), before) << "the project changed after a refused " << args[0];
  }
  /// A usage error: exit 2, "motive: " and the message, the pointer to `command`'s --help.
  void ExpectUsageError(const std::vector<std::string>& args, const std::string& message, const std::string& command) {
    const std::string before = Fingerprint(db_);
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.err.rfind("motive: " + command + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << "stderr: " << r.err;
    EXPECT_NE(r.err.find("\nRun 'motive " + command + " --help' for usage.\n"), std::string::npos) << r.err;
    EXPECT_EQ(Fingerprint(db_), before) << "the project changed after a refused " << args[0];
  }
  std::string Demo() const { return demo_.info.id; }

  fs::path dir_;
  std::string db_;
  DemoRecord demo_;
  std::vector<Segment> segments_;
  Domain domain_;
};

TEST_F(EditTest, SetMovesBoundariesMarksEditedAndRecordsBeforeAndAfter) {
  const Segment s = segments_[1];
  ASSERT_GT(s.end_frame - s.start_frame, 4);
  const CommandResult r = Run({"segment", "set", Demo(), "1", "--start", std::to_string(s.start_frame + 1), "--end",
                               std::to_string(s.end_frame - 2)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("frames " + std::to_string(s.start_frame) + "–" + std::to_string(s.end_frame) + " → " +
                       std::to_string(s.start_frame + 1) + "–" + std::to_string(s.end_frame - 2)),
            std::string::npos)
      << r.out;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto now = db->ReadSegmentById(s.id);
  ASSERT_TRUE(now);
  EXPECT_EQ(now->start_frame, s.start_frame + 1);
  EXPECT_EQ(now->end_frame, s.end_frame - 2);
  EXPECT_EQ(now->origin, SegmentOrigin::kEdited);
  EXPECT_EQ(now->revision, s.revision + 1);
  const auto edits = db->ReadEdits();
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].kind, "segment.set");
  EXPECT_EQ(edits[0].demo_id, demo_.id);
  EXPECT_FALSE(edits[0].undone);
  const json before = json::parse(edits[0].before_json), after = json::parse(edits[0].after_json);
  ASSERT_EQ(before["segments"].size(), 1u);
  EXPECT_EQ(before["segments"][0]["id"], s.id);
  EXPECT_EQ(before["segments"][0]["end_frame"], s.end_frame);
  EXPECT_EQ(before["segments"][0]["origin"], "automatic");
  EXPECT_EQ(after["segments"][0]["end_frame"], s.end_frame - 2);
  EXPECT_EQ(after["segments"][0]["origin"], "edited");
  EXPECT_EQ(after["segments"][0]["object"], Name(s.obj_id));
}

TEST_F(EditTest, NudgeTakesSignedFrameCounts) {
  const Segment s = segments_[0];
  ASSERT_EQ(Run({"segment", "nudge", Demo(), "0", "--end", "-2"}).code, 0);
  EXPECT_EQ(Segments()[0].end_frame, s.end_frame - 2);
  ASSERT_EQ(Run({"segment", "nudge", Demo(), "0", "--end=+1", "--start", "+1"}).code, 0);
  const Segment now = Segments()[0];
  EXPECT_EQ(now.end_frame, s.end_frame - 1);
  EXPECT_EQ(now.start_frame, s.start_frame + 1);
  EXPECT_EQ(now.id, s.id);
}

TEST_F(EditTest, SplitMergeDeleteAddKeepIdsWherePossible) {
  const Segment s = segments_[1];
  const int at = (s.start_frame + s.end_frame) / 2;
  const CommandResult split = Run({"segment", "split", Demo(), "1", "--at", std::to_string(at)});
  ASSERT_EQ(split.code, 0) << split.err;
  auto after_split = Segments();
  ASSERT_EQ(after_split.size(), segments_.size() + 1);
  const auto first = std::find_if(after_split.begin(), after_split.end(), [&](const Segment& x) { return x.id == s.id; });
  ASSERT_NE(first, after_split.end());
  EXPECT_EQ(first->start_frame, s.start_frame);
  EXPECT_EQ(first->end_frame, at - 1);
  const auto second = std::find_if(after_split.begin(), after_split.end(), [&](const Segment& x) {
    return x.obj_id == s.obj_id && x.start_frame == at;
  });
  ASSERT_NE(second, after_split.end());
  EXPECT_EQ(second->end_frame, s.end_frame);
  EXPECT_EQ(second->origin, SegmentOrigin::kEdited);

  // Merging the first part with the next segment of its object joins them again.
  const int first_index = static_cast<int>(first - after_split.begin());
  ASSERT_EQ(Run({"segment", "merge", Demo(), std::to_string(first_index)}).code, 0);
  auto merged = Segments();
  ASSERT_EQ(merged.size(), segments_.size());
  const auto m = std::find_if(merged.begin(), merged.end(), [&](const Segment& x) { return x.id == s.id; });
  ASSERT_NE(m, merged.end());
  EXPECT_EQ(m->start_frame, s.start_frame);
  EXPECT_EQ(m->end_frame, s.end_frame);

  ASSERT_EQ(Run({"segment", "delete", Demo(), "1"}).code, 0);
  EXPECT_EQ(Segments().size(), segments_.size() - 1);
  const CommandResult add = Run({"segment", "add", Demo(), "--object", Name(s.obj_id), "--start",
                                 std::to_string(s.start_frame), "--end", std::to_string(s.end_frame)});
  ASSERT_EQ(add.code, 0) << add.err;
  EXPECT_EQ(Segments().size(), segments_.size());
  EXPECT_NE(add.out.find("added segment 1"), std::string::npos) << add.out;
}

TEST_F(EditTest, EveryBadEditIsRefusedWithItsReasonAndChangesNothing) {
  const Segment s = segments_[0];
  const std::string last_frame = std::to_string(demo_.info.num_frames - 1);
  ExpectRefused({"segment", "set", Demo(), "0", "--start", "50", "--end", "40"}, "start frame 50 is after end frame 40");
  ExpectRefused({"segment", "set", Demo(), "0", "--end", std::to_string(demo_.info.num_frames)},
                "frame " + std::to_string(demo_.info.num_frames) + " is outside demo " + Demo() + " (frames 0–" +
                    last_frame + ")");
  ExpectRefused({"segment", "nudge", Demo(), "0", "--start", std::to_string(-s.start_frame - 1)}, "frame -1 is outside demo");
  ExpectUsageError({"segment", "nudge", Demo(), "0", "--end", "five"},
                   "--end takes a number of frames such as +5 or -3", "segment nudge");
  ExpectUsageError({"segment", "nudge", Demo(), "0"}, "give --start ±N and/or --end ±N", "segment nudge");
  ExpectUsageError({"segment", "nudge", Demo(), "0", "--end", "0"}, "give --start ±N and/or --end ±N", "segment nudge");
  ExpectUsageError({"segment", "set", Demo(), "0"}, "give --start and/or --end", "segment set");
  ExpectUsageError({"segment", "nudge", Demo(), "first", "--end", "1"},
                   "a segment index is a whole number ≥ 0, not \"first\"", "segment nudge");
  ExpectRefused({"segment", "set", Demo(), "0", "--end", std::to_string(s.end_frame)}, "already spans frames");
  ExpectRefused({"segment", "set", Demo(), "99", "--end", "10"},
                "demo " + Demo() + " has " + std::to_string(segments_.size()) + " segments (0.." +
                    std::to_string(segments_.size() - 1) + "), not 99");
  ExpectRefused({"segment", "set", "nosuchdemo", "0", "--end", "10"}, "no demo \"nosuchdemo\"");
  ExpectRefused({"segment", "split", Demo(), "0", "--at", std::to_string(s.start_frame)}, "--at " + std::to_string(s.start_frame) + " must lie in");
  ExpectRefused({"segment", "add", Demo(), "--object", "teapot", "--start", "1", "--end", "5"}, "no object \"teapot\" in the domain (objects: ");
  ExpectRefused({"segment", "add", Demo(), "--object", Name(s.obj_id), "--start", std::to_string(s.start_frame),
                 "--end", std::to_string(s.start_frame + 1)},
                "overlap segment 0 (frames " + std::to_string(s.start_frame) + "–" + std::to_string(s.end_frame) +
                    ") of the same object");
  ExpectUsageError({"segment", "set", Demo()}, "name the demo and segment", "segment set");
  ExpectUsageError({"segment", "nudge", Demo()}, "name the demo and segment", "segment nudge");
  ExpectUsageError({"label", Demo(), "0", "maybe"}, "the judgement is intended, unintended or unsure, not \"maybe\"",
                   "label");
  ExpectUsageError({"label"}, "give the judgement", "label");
  ExpectRefused({"undo"}, "nothing to undo");
  ExpectRefused({"redo"}, "nothing to redo");
  // The last segment of each object has nothing to merge with.
  int last_of_object = -1;
  for (size_t i = 0; i < segments_.size(); ++i) {
    bool later = false;
    for (size_t j = i + 1; j < segments_.size(); ++j) later = later || segments_[j].obj_id == segments_[i].obj_id;
    if (!later) last_of_object = static_cast<int>(i);
  }
  ASSERT_GE(last_of_object, 0);
  ExpectRefused({"segment", "merge", Demo(), std::to_string(last_of_object)}, "is the last segment of its object");
  if (const auto pair = TwoSegmentsOfOneObject()) {
    const Segment& later = segments_[static_cast<size_t>(pair->second)];
    ExpectRefused({"segment", "set", Demo(), std::to_string(pair->first), "--end", std::to_string(later.start_frame)},
                  "overlap segment " + std::to_string(pair->second));
  }
}

TEST_F(EditTest, WarnsWhenTheObjectStandsStillInTheNewRange) {
  // Before its first segment an object rests where it was put.
  const Segment* s = nullptr;
  for (const auto& seg : segments_)
    if (seg.start_frame > 40) {
      bool first_of_object = true;
      for (const auto& other : segments_)
        first_of_object = first_of_object && !(other.obj_id == seg.obj_id && other.start_frame < seg.start_frame);
      if (first_of_object) {
        s = &seg;
        break;
      }
    }
  ASSERT_NE(s, nullptr);
  const CommandResult r = Run({"segment", "add", Demo(), "--object", Name(s->obj_id), "--start", "2", "--end", "20"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + Name(s->obj_id) + " does not move over frames 2–20"), std::string::npos) << r.err;
  // Over the segment the segmenter found, it moves: no warning.
  const auto now = Segments();
  const auto it = std::find_if(now.begin(), now.end(), [&](const Segment& x) { return x.id == s->id; });
  ASSERT_NE(it, now.end());
  const CommandResult moved = Run({"segment", "nudge", Demo(), std::to_string(it - now.begin()), "--end", "-1"});
  ASSERT_EQ(moved.code, 0) << moved.err;
  EXPECT_EQ(moved.err.find("warning"), std::string::npos) << moved.err;
}

TEST_F(EditTest, UndoAndRedoRoundTripEveryKindOfEdit) {
  const Segment s = segments_[1];
  const std::string object = Name(s.obj_id);
  const std::vector<std::vector<std::string>> edits = {
      {"segment", "set", Demo(), "1", "--end", std::to_string(s.end_frame - 1)},
      {"segment", "nudge", Demo(), "1", "--start", "+1"},
      {"segment", "split", Demo(), "1", "--at", std::to_string((s.start_frame + s.end_frame) / 2)},
      {"segment", "merge", Demo(), "1"},
      {"label", Demo(), "1", "unintended", "--note", "pushed aside"},
      {"label", Demo(), "1", "intended"},
      {"segment", "delete", Demo(), "1"},
      {"segment", "add", Demo(), "--object", object, "--start", std::to_string(s.start_frame), "--end",
       std::to_string(s.end_frame - 2)},
  };
  std::vector<std::string> states = {Fingerprint(db_, false)};
  for (const auto& edit : edits) {
    const CommandResult r = Run(edit);
    ASSERT_EQ(r.code, 0) << edit[0] << " " << edit[1] << ": " << r.err;
    states.push_back(Fingerprint(db_, false));
    EXPECT_NE(states.back(), states[states.size() - 2]) << edit[1];
  }
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    ASSERT_EQ(db->ReadEdits().size(), edits.size());
  }
  // Undo everything, newest first: each step gives back the state before that edit.
  for (size_t k = edits.size(); k-- > 0;) {
    const CommandResult r = Run({"undo"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("undid edit"), std::string::npos) << r.out;
    EXPECT_EQ(Fingerprint(db_, false), states[k]) << "after undoing " << edits[k][0] << " " << edits[k][1];
  }
  EXPECT_EQ(Run({"undo"}).code, 1);
  // The original segments are back under their original ids.
  const auto restored = Segments();
  ASSERT_EQ(restored.size(), segments_.size());
  for (size_t i = 0; i < restored.size(); ++i) {
    EXPECT_EQ(restored[i].id, segments_[i].id);
    EXPECT_EQ(restored[i].origin, segments_[i].origin);
  }
  // Redo everything, oldest first.
  for (size_t k = 0; k < edits.size(); ++k) {
    const CommandResult r = Run({"redo"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(Fingerprint(db_, false), states[k + 1]) << "after redoing " << edits[k][0] << " " << edits[k][1];
  }
  EXPECT_EQ(Run({"redo"}).code, 1);
}

TEST_F(EditTest, ANewEditAfterUndoDiscardsTheRedoBranch) {
  ASSERT_EQ(Run({"label", Demo(), "0", "intended"}).code, 0);
  ASSERT_EQ(Run({"label", Demo(), "1", "unsure"}).code, 0);
  ASSERT_EQ(Run({"undo"}).code, 0);
  ASSERT_EQ(Run({"label", Demo(), "2", "unintended"}).code, 0);
  const CommandResult redo = Run({"redo"});
  EXPECT_EQ(redo.code, 1);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto edits = db->ReadEdits();
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_FALSE(db->ReadLabel(segments_[1].id));
  EXPECT_EQ(db->ReadLabel(segments_[2].id)->judgement, "unintended");
}

TEST_F(EditTest, UndoRefusesWhenSegmentationReplacedTheSegments) {
  ASSERT_EQ(Run({"segment", "nudge", Demo(), "0", "--end", "-1"}).code, 0);
  // Put the segment back by hand, re-segment: the automatic segments get new ids.
  ASSERT_EQ(Run({"undo"}).code, 0);
  ASSERT_EQ(Run({"segment", "--demo", Demo()}).code, 0);
  const std::string before = Fingerprint(db_);
  const CommandResult redo = Run({"redo"});
  EXPECT_EQ(redo.code, 1);
  EXPECT_NE(redo.err.find("outside the edit history"), std::string::npos) << redo.err;
  EXPECT_EQ(Fingerprint(db_), before);
}

TEST_F(EditTest, HistoryListsEditsOfAllOrOneDemo) {
  ASSERT_EQ(Run({"label", Demo(), "0", "intended", "--note", "puts it away"}).code, 0);
  ASSERT_EQ(Run({"segment", "nudge", Demo(), "0", "--end", "-1"}).code, 0);
  ASSERT_EQ(Run({"undo"}).code, 0);
  const CommandResult all = Run({"history"});
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.out.find("label"), std::string::npos);
  EXPECT_NE(all.out.find("labelled intended: puts it away"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("segment.nudge"), std::string::npos);
  EXPECT_NE(all.out.find("undone"), std::string::npos);
  const CommandResult as_json = Run({"history", Demo(), "--json"});
  ASSERT_EQ(as_json.code, 0) << as_json.err;
  const json rows = json::parse(as_json.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["kind"], "label");
  EXPECT_EQ(rows[0]["after"]["segments"][0]["label"]["judgement"], "intended");
  EXPECT_EQ(rows[0]["before"]["segments"][0]["label"], nullptr);
  EXPECT_EQ(rows[1]["undone"], true);
  EXPECT_EQ(Run({"history", "nosuchdemo"}).code, 1);
}

}  // namespace
}  // namespace motive
