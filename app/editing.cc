#include "app/editing.h"

#include "app/cli.h"
#include "reasoning/pose_edits.h"
#include "reasoning/segment_edits.h"
#include "reasoning/text_format.h"
#include "reasoning/tracks.h"
#include "store/demo_snapshot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace motive {
namespace {

using nlohmann::json;

/// A segment as an edit sees it: where it is and how a person judged it.
struct SegmentState {
  Segment segment;
  std::optional<LabelRecord> label;
};
using States = std::vector<SegmentState>;
using Segments = std::vector<Segment>;

std::string CommandName(const std::string& kind) {
  std::string name = kind;
  std::replace(name.begin(), name.end(), '.', ' ');
  return name;
}

std::string Frames(int start, int end) { return std::to_string(start) + "–" + std::to_string(end); }

bool SameGeometry(const Segment& a, const Segment& b) {
  return a.obj_id == b.obj_id && a.start_frame == b.start_frame && a.end_frame == b.end_frame;
}

/// What an edit reads of its demo, in the edit's transaction: the demo's
/// snapshot (domain, segments, labels; for an edit of segments also the
/// poses and every run's decisions, to tell which of them it makes stale).
struct DemoContext {
  DemoRecord demo;
  Domain domain;
  std::vector<Segment> segments;
  std::map<int64_t, LabelRecord> labels;  ///< by segment id
  std::optional<DemoTracks> tracks;       ///< edits of segments
  std::vector<RunDecisions> runs;         ///< edits of segments

  static DemoContext From(DemoSnapshot snapshot) {
    return {std::move(snapshot.demo), std::move(*snapshot.domain), std::move(snapshot.segments),
            std::move(snapshot.labels), std::move(snapshot.tracks), std::move(snapshot.runs)};
  }
};

/// The snapshot options of an edit: `geometry` for one that moves, adds or
/// deletes segments (not a label).
DemoSnapshotOptions EditSnapshotOptions(bool geometry) {
  DemoSnapshotOptions options;
  options.domain = true;
  options.labels = true;
  options.tracks = geometry;
  options.every_run = geometry;
  return options;
}

DemoContext LoadDemo(Database& db, const std::string& demo, const std::string& command, bool geometry = true) {
  if (demo.empty()) throw CommandError(command + ": name a demo (or `open` one in the shell)");
  auto snapshot = DemoSnapshot::Read(db, demo, EditSnapshotOptions(geometry));
  if (!snapshot) throw CommandError(command + ": no demo \"" + demo + "\" in " + db.path());
  return DemoContext::From(std::move(*snapshot));
}

const Segment& SegmentAt(const DemoContext& c, int index, const std::string& command) {
  const int n = static_cast<int>(c.segments.size());
  if (n == 0)
    throw CommandError(command + ": demo " + c.demo.info.id + " has no segments (run `motive segment --demo " +
                       c.demo.info.id + "`)");
  if (index < 0 || index >= n)
    throw CommandError(command + ": demo " + c.demo.info.id + " has " + std::to_string(n) + " segments (0.." +
                       std::to_string(n - 1) + "), not " + std::to_string(index));
  return c.segments[static_cast<size_t>(index)];
}

/// Refuses a segment that leaves the demo, runs backwards, names no object,
/// or overlaps another segment of its object (other than those in `replaced`).
void CheckSegment(const DemoContext& c, const Segment& s, const std::set<int64_t>& replaced,
                  const std::string& command) {
  if (!c.domain.FindObjectById(s.obj_id))
    throw CommandError(command + ": object " + std::to_string(s.obj_id) + " is not in the domain");
  const int last = c.demo.info.num_frames - 1;
  if (s.start_frame > s.end_frame)
    throw CommandError(command + ": start frame " + std::to_string(s.start_frame) + " is after end frame " +
                       std::to_string(s.end_frame));
  for (int frame : {s.start_frame, s.end_frame})
    if (frame < 0 || frame > last)
      throw CommandError(command + ": frame " + std::to_string(frame) + " is outside demo " + c.demo.info.id +
                         " (frames 0–" + std::to_string(last) + ")");
  for (size_t i = 0; i < c.segments.size(); ++i) {
    const Segment& o = c.segments[i];
    if (o.obj_id != s.obj_id || replaced.count(o.id) || (s.id != 0 && o.id == s.id)) continue;
    if (o.start_frame <= s.end_frame && s.start_frame <= o.end_frame)
      throw CommandError(command + ": frames " + Frames(s.start_frame, s.end_frame) + " of " +
                         c.domain.ObjectName(s.obj_id) + " overlap segment " + std::to_string(i) + " (frames " +
                         Frames(o.start_frame, o.end_frame) + ") of the same object");
  }
}

// ------------------------------------------------------------- state JSON

json StateJson(const SegmentState& state, const Domain& domain) {
  const Segment& s = state.segment;
  json j = {{"id", s.id},
            {"object", domain.ObjectName(s.obj_id)},
            {"obj_id", s.obj_id},
            {"start_frame", s.start_frame},
            {"end_frame", s.end_frame},
            {"origin", s.origin == SegmentOrigin::kEdited ? "edited" : "automatic"},
            {"revision", s.revision}};
  j["label"] = state.label ? json{{"judgement", state.label->judgement},
                                  {"note", state.label->note},
                                  {"updated_at", state.label->updated_at}}
                           : json(nullptr);
  return j;
}

json StatesJson(const std::string& demo, const std::vector<SegmentState>& states, const Domain& domain) {
  json segments = json::array();
  for (const auto& s : states) segments.push_back(StateJson(s, domain));
  return {{"demo", demo}, {"segments", segments}};
}

std::vector<SegmentState> StatesFromJson(const std::string& text, const std::string& command) {
  std::vector<SegmentState> states;
  try {
    const json j = json::parse(text);
    for (const auto& item : j.at("segments")) {
      SegmentState state;
      state.segment.id = item.at("id").get<int64_t>();
      state.segment.obj_id = item.at("obj_id").get<int>();
      state.segment.start_frame = item.at("start_frame").get<int>();
      state.segment.end_frame = item.at("end_frame").get<int>();
      state.segment.origin = item.at("origin") == "edited" ? SegmentOrigin::kEdited : SegmentOrigin::kAutomatic;
      state.segment.revision = item.value("revision", 1);
      if (item.contains("label") && item.at("label").is_object()) {
        const json& l = item.at("label");
        state.label = LabelRecord{state.segment.id, l.at("judgement").get<std::string>(), l.value("note", ""),
                                  l.value("updated_at", "")};
      }
      states.push_back(std::move(state));
    }
  } catch (const json::exception& e) {
    throw CommandError(command + ": the edit's stored state is not readable: " + std::string(e.what()));
  }
  return states;
}

SegmentState CurrentState(const DemoContext& c, const Segment& s) {
  const auto label = c.labels.find(s.id);
  return {s, label != c.labels.end() ? std::optional<LabelRecord>(label->second) : std::nullopt};
}

/// Makes the store hold `to` where it held `from`: deletes what `to` lacks,
/// moves what changed (bumping its revision), inserts the rest (with their
/// ids when they have one), and sets labels. `to` receives the stored rows.
void ApplyStates(Database& db, int64_t demo_id, const std::vector<SegmentState>& from,
                 std::vector<SegmentState>& to) {
  std::set<int64_t> to_ids;
  for (const auto& s : to)
    if (s.segment.id != 0) to_ids.insert(s.segment.id);
  for (const auto& s : from)
    if (!to_ids.count(s.segment.id)) db.DeleteSegment(s.segment.id);
  for (auto& s : to) {
    const auto existing = s.segment.id != 0 ? db.ReadSegmentById(s.segment.id) : std::nullopt;
    if (existing) {
      if (!SameGeometry(*existing, s.segment) || existing->origin != s.segment.origin) db.UpdateSegment(s.segment);
    } else {
      s.segment.id = db.InsertSegment(demo_id, s.segment);
    }
    if (s.label) {
      LabelRecord label = *s.label;
      label.segment_id = s.segment.id;
      if (label.updated_at.empty()) label.updated_at = UtcNow();
      db.WriteLabel(label);
      s.label = label;
    } else {
      db.DeleteLabel(s.segment.id);
    }
    s.segment = *db.ReadSegmentById(s.segment.id);
  }
}

/// Ids whose object or frames differ between the two states, or that exist in one only.
std::vector<int64_t> GeometryChanged(const std::vector<SegmentState>& from, const std::vector<SegmentState>& to) {
  std::map<int64_t, Segment> before;
  for (const auto& s : from) before[s.segment.id] = s.segment;
  std::set<int64_t> changed;
  std::set<int64_t> after_ids;
  for (const auto& s : to) {
    after_ids.insert(s.segment.id);
    const auto it = before.find(s.segment.id);
    if (it == before.end() || !SameGeometry(it->second, s.segment)) changed.insert(s.segment.id);
  }
  for (const auto& s : from)
    if (!after_ids.count(s.segment.id)) changed.insert(s.segment.id);
  return {changed.begin(), changed.end()};
}

/// The decisions of every run the context read, as the staleness test
/// takes them: with segment ids for indices and the run's parameters.
std::vector<PriorRun> PriorRuns(const DemoContext& c) {
  std::vector<PriorRun> runs;
  for (const RunDecisions& run : c.runs) {
    PriorRun prior;
    prior.params = RunReasoningParams(run.run);
    for (const StoredDecision& stored : run.decisions)
      prior.decisions.push_back({stored.segment_id, stored.decision.task_predicates,
                                 SortedSegmentIds(stored.decision.blocked, c.segments),
                                 SortedSegmentIds(stored.decision.unblocks, c.segments)});
    runs.push_back(std::move(prior));
  }
  return runs;
}

/// What an edit did to the demo's segments.
struct Applied {
  EditOutcome outcome;
  std::vector<Segment> segments;  ///< the demo's segments after the change
};

/// Applies a change from `from` to `to` (written in the caller's
/// transaction), then marks stale the decisions it invalidates and collects
/// warnings, computed from the context read before the change and the
/// segments as written.
Applied ApplyChange(Database& db, const DemoContext& c, const std::vector<SegmentState>& from,
                    std::vector<SegmentState>& to) {
  Applied applied;
  EditOutcome& outcome = applied.outcome;
  outcome.demo = c.demo.info.id;
  // A label changes no decision; new segments (id 0 until inserted) count as changed.
  const bool geometry = !GeometryChanged(from, to).empty();
  ApplyStates(db, c.demo.id, from, to);
  if (!geometry) {
    applied.segments = c.segments;
    return applied;
  }
  if (!c.tracks) throw std::logic_error("an edit of segments was read without the demo's poses");
  const std::vector<int64_t> changed = GeometryChanged(from, to);
  applied.segments = db.ReadSegments(c.demo.id);
  outcome.stale_segments = StaleSegments(c.domain, *c.tracks, applied.segments, PriorRuns(c), changed);
  db.MarkStale(c.demo.id, outcome.stale_segments);
  const std::set<int64_t> changed_set(changed.begin(), changed.end());
  for (const auto& s : to)
    if (changed_set.count(s.segment.id))
      if (auto warning = StillObjectWarning(c.domain, *c.tracks, s.segment)) outcome.warnings.push_back(*warning);
  return applied;
}

/// The one-line summary of an edit, from the states it wrote and the
/// demo's segments after it (for the indices segments have now).
using Summarize = std::function<std::string(const std::vector<SegmentState>& after, const std::vector<Segment>& now)>;

/// A new edit: applies it, drops the redo branch and records it.
EditOutcome CommitEdit(Database& db, const DemoContext& c, const std::string& kind,
                       const std::vector<SegmentState>& before, std::vector<SegmentState> after,
                       const Summarize& summarize) {
  Applied applied = ApplyChange(db, c, before, after);
  EditOutcome& outcome = applied.outcome;
  outcome.kind = kind;
  outcome.summary = summarize(after, applied.segments);
  outcome.focus_segment_id = after.empty() ? 0 : after.front().segment.id;
  db.DeleteUndoneEdits();
  EditRecord edit;
  edit.demo_id = c.demo.id;
  edit.kind = kind;
  edit.before_json = StatesJson(c.demo.info.id, before, c.domain).dump();
  json after_json = StatesJson(c.demo.info.id, after, c.domain);
  after_json["summary"] = outcome.summary;
  edit.after_json = after_json.dump();
  edit.at = UtcNow();
  outcome.edit_id = db.WriteEdit(edit);
  return outcome;
}

/// "N (start–end)": where an edited segment now stands among `now`.
std::string IndexAndFrames(const Segments& now, const SegmentState& state) {
  return std::to_string(IndexOfSegment(now, state.segment.id)) + " (" +
         Frames(state.segment.start_frame, state.segment.end_frame) + ")";
}

std::string Describe(const DemoContext& c, int index, const Segment& s) {
  return "demo " + c.demo.info.id + " segment " + std::to_string(index) + " (" + c.domain.ObjectName(s.obj_id) +
         ")";
}

/// One edit of `demo` in one transaction: reads its context (LoadDemo),
/// runs `edit` on it and commits what it wrote; nothing is written when it throws.
template <class Edit>
EditOutcome EditDemo(Database& db, const std::string& demo, const std::string& command, bool geometry,
                     const Edit& edit) {
  try {
    Transaction tx(db);
    const DemoContext c = LoadDemo(db, demo, command, geometry);
    EditOutcome outcome = edit(c);
    tx.Commit();
    return outcome;
  } catch (const StoreError& e) {
    ThrowWriteFailure(e, command + " on demo " + demo + " in " + db.path(), "the edit was not made");
  }
}

template <class Edit>
EditOutcome EditDemo(Database& db, const std::string& demo, const std::string& command, const Edit& edit) {
  return EditDemo(db, demo, command, /*geometry=*/true, edit);
}

EditOutcome ChangeFrames(Database& db, const std::string& demo, int index, const std::string& kind,
                         const std::function<void(Segment&)>& change) {
  const std::string command = CommandName(kind);
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const Segment& old = SegmentAt(c, index, command);
    Segment moved = old;
    change(moved);
    moved.origin = SegmentOrigin::kEdited;
    if (SameGeometry(moved, old))
      throw CommandError(command + ": " + Describe(c, index, old) + " already spans frames " +
                         Frames(old.start_frame, old.end_frame));
    CheckSegment(c, moved, {old.id}, command);
    const SegmentState before = CurrentState(c, old);
    SegmentState after = before;
    after.segment = moved;
    return CommitEdit(db, c, kind, {before}, {after}, [&](const States& a, const Segments& now) {
      const int index_now = IndexOfSegment(now, a.front().segment.id);
      return Describe(c, index, old) + ": frames " + Frames(old.start_frame, old.end_frame) + " → " +
             Frames(moved.start_frame, moved.end_frame) +
             (index_now != index ? " (now segment " + std::to_string(index_now) + ")" : "");
    });
  });
}


// ------------------------------------------------------------- pose edits

constexpr char kRejectedByHand[] = "rejected by hand (motive pose reject)";
constexpr char kReplacedByHand[] = "replaced by hand (motive pose interpolate)";

bool IsPoseKind(const std::string& kind) { return kind.rfind("pose.", 0) == 0; }

const ObjectModel& ObjectNamed(const DemoContext& c, const std::string& object, const std::string& command) {
  const ObjectModel* model = c.domain.FindObject(object);
  if (!model) {
    std::string known;
    for (const auto& o : c.domain.objects) known += (known.empty() ? "" : ", ") + o.name;
    throw CommandError(command + ": no object \"" + object + "\" in the domain (objects: " + known + ")");
  }
  return *model;
}

void CheckFrame(const DemoContext& c, int frame, const std::string& command) {
  const int last = c.demo.info.num_frames - 1;
  if (frame < 0 || frame > last)
    throw CommandError(command + ": frame " + std::to_string(frame) + " is outside demo " + c.demo.info.id +
                       " (frames 0–" + std::to_string(last) + ")");
}

void CheckFrames(const DemoContext& c, int first, int last, const std::string& command) {
  if (first > last)
    throw CommandError(command + ": frames " + Frames(first, last) + " run backwards (" + std::to_string(first) +
                       " is after " + std::to_string(last) + ")");
  CheckFrame(c, first, command);
  CheckFrame(c, last, command);
}

PoseRow RowOfSample(const PoseSample& sample) {
  const Eigen::Quaterniond q(sample.X_WO.linear());
  const Eigen::Vector3d& t = sample.X_WO.translation();
  PoseRow row;
  row.x = t.x(), row.y = t.y(), row.z = t.z();
  row.qw = q.w(), row.qx = q.x(), row.qy = q.y(), row.qz = q.z();
  row.score = sample.score;
  row.status = static_cast<int>(sample.status);
  row.corrected = sample.corrected;
  return row;
}

json PoseRowJson(const std::optional<PoseRow>& row, bool rejected) {
  if (!row) return nullptr;
  json j = {{"x", row->x},   {"y", row->y},   {"z", row->z},   {"qw", row->qw},
            {"qx", row->qx}, {"qy", row->qy}, {"qz", row->qz}, {"score", row->score}};
  if (rejected) {
    j["reason"] = row->reason;
  } else {
    j["status"] = row->status == static_cast<int>(PoseStatus::kInterpolated) ? "interpolated" : "observed";
    j["corrected"] = row->corrected;
  }
  return j;
}

std::optional<PoseRow> PoseRowFromJson(const json& j, bool rejected) {
  if (j.is_null()) return std::nullopt;
  PoseRow row;
  row.x = j.at("x").get<double>(), row.y = j.at("y").get<double>(), row.z = j.at("z").get<double>();
  row.qw = j.at("qw").get<double>(), row.qx = j.at("qx").get<double>(), row.qy = j.at("qy").get<double>(),
  row.qz = j.at("qz").get<double>();
  row.score = j.at("score").get<double>();
  if (rejected) {
    row.status = 0;
    row.reason = j.at("reason").get<std::string>();
  } else {
    row.status = static_cast<int>(j.at("status") == "interpolated" ? PoseStatus::kInterpolated : PoseStatus::kObserved);
    row.corrected = j.at("corrected").get<bool>();
  }
  return row;
}

/// A pose edit's rows of one object: those of frames [first, last] on one side of the edit.
struct PoseRows {
  std::string object;
  int obj_id = 0;
  int first = 0, last = 0;
  std::vector<FramePoseRows> frames;
};

json PoseRowsJson(const std::string& demo, const PoseRows& rows) {
  json frames = json::array();
  for (const FramePoseRows& f : rows.frames)
    frames.push_back(
        {{"frame", f.frame}, {"pose", PoseRowJson(f.pose, false)}, {"rejected", PoseRowJson(f.rejected, true)}});
  return {{"demo", demo},
          {"object", rows.object},
          {"obj_id", rows.obj_id},
          {"first_frame", rows.first},
          {"last_frame", rows.last},
          {"frames", frames}};
}

PoseRows PoseRowsFromJson(const std::string& text, const std::string& command) {
  PoseRows rows;
  try {
    const json j = json::parse(text);
    rows.object = j.at("object").get<std::string>();
    rows.obj_id = j.at("obj_id").get<int>();
    rows.first = j.at("first_frame").get<int>();
    rows.last = j.at("last_frame").get<int>();
    for (const json& f : j.at("frames"))
      rows.frames.push_back({f.at("frame").get<int>(), PoseRowFromJson(f.at("pose"), false),
                             PoseRowFromJson(f.at("rejected"), true)});
  } catch (const json::exception& e) {
    throw CommandError(command + ": the edit's stored poses are not readable: " + std::string(e.what()));
  }
  return rows;
}

/// The frames whose rows differ between `from` and `to` (same frames, in order), as ranges.
std::vector<PoseFrames> ChangedPoseFrames(int obj_id, const std::vector<FramePoseRows>& from,
                                          const std::vector<FramePoseRows>& to) {
  std::vector<PoseFrames> changed;
  for (size_t i = 0; i < from.size() && i < to.size(); ++i) {
    if (from[i] == to[i]) continue;
    const int frame = to[i].frame;
    if (!changed.empty() && changed.back().last_frame == frame - 1) changed.back().last_frame = frame;
    else changed.push_back({obj_id, frame, frame});
  }
  return changed;
}

/// Writes `to` over `from` (the object's rows of the same frames, as stored now), marks stale the decisions
/// the change reaches and the demo's goals, and collects the warnings of segments whose object stops moving.
EditOutcome ApplyPoseChange(Database& db, const DemoContext& c, int obj_id, const std::vector<FramePoseRows>& from,
                            const std::vector<FramePoseRows>& to) {
  if (!c.tracks) throw std::logic_error("a pose edit was read without the demo's poses");
  EditOutcome outcome;
  outcome.demo = c.demo.info.id;
  const std::vector<PoseFrames> changed = ChangedPoseFrames(obj_id, from, to);
  db.WriteFramePoseRows(c.demo.id, obj_id, to);
  const DemoTracks after = db.ReadTracks(c.demo.id);
  outcome.stale_segments = PoseEditStaleSegments(c.domain, *c.tracks, after, c.segments, PriorRuns(c), changed);
  // The pooled goal reads the predicate timeline of every frame (PoolGoal), as after a segment edit.
  db.MarkStale(c.demo.id, outcome.stale_segments);
  outcome.warnings = StillObjectWarnings(c.domain, *c.tracks, after, c.segments, changed);
  // The shell's segment after the edit (or its undo): the object's first segment over the changed frames.
  for (const Segment& s : c.segments)
    for (const PoseFrames& f : changed)
      if (!outcome.focus_segment_id && f.Overlaps({s.obj_id, s.start_frame, s.end_frame}))
        outcome.focus_segment_id = s.id;
  return outcome;
}

std::string PointMetres(const Eigen::Vector3d& p) {
  return "(" + FormatFixed(p.x(), 3) + ", " + FormatFixed(p.y(), 3) + ", " + FormatFixed(p.z(), 3) + ") m";
}

std::string DescribePoses(const DemoContext& c, const std::string& object) {
  return "demo " + c.demo.info.id + " " + object;
}

/// A new pose edit of frames [first, last] of `model`: `change` turns the rows stored now into the rows
/// after it and returns the edit's summary.
EditOutcome CommitPoseEdit(Database& db, const DemoContext& c, const std::string& kind, const ObjectModel& model,
                           int first, int last,
                           const std::function<std::string(std::vector<FramePoseRows>& rows)>& change) {
  PoseRows before{model.name, model.obj_id, first, last, db.ReadFramePoseRows(c.demo.id, model.obj_id, first, last)};
  PoseRows after = before;
  const std::string summary = change(after.frames);
  if (after.frames == before.frames)
    throw CommandError(CommandName(kind) + ": " + summary + " changes nothing: the poses are so already");
  EditOutcome outcome = ApplyPoseChange(db, c, model.obj_id, before.frames, after.frames);
  outcome.kind = kind;
  outcome.summary = summary;
  db.DeleteUndoneEdits();
  EditRecord edit;
  edit.demo_id = c.demo.id;
  edit.kind = kind;
  edit.before_json = PoseRowsJson(c.demo.info.id, before).dump();
  json after_json = PoseRowsJson(c.demo.info.id, after);
  after_json["summary"] = summary;
  edit.after_json = after_json.dump();
  edit.at = UtcNow();
  outcome.edit_id = db.WriteEdit(edit);
  return outcome;
}

/// An observed pose the tracker reported leaves `poses` for `rejected_poses` with `reason` (a frame that has a
/// rejected observation already keeps that one); any other pose of the frame (interpolated, or corrected by
/// hand: never the tracker's) is removed. Returns whether the frame had a pose the tracker reported.
bool RetirePose(FramePoseRows& rows, const char* reason) {
  if (!rows.pose) return false;
  const bool reported = rows.pose->status == static_cast<int>(PoseStatus::kObserved) && !rows.pose->corrected;
  if (reported && !rows.rejected) {
    PoseRow rejected = *rows.pose;
    rejected.status = 0;
    rejected.reason = reason;
    rows.rejected = rejected;
  }
  rows.pose.reset();
  return reported;
}

EditOutcome RestorePoses(Database& db, const EditRecord& edit, bool undo) {
  const std::string command = undo ? "undo" : "redo";
  const PoseRows before = PoseRowsFromJson(edit.before_json, command);
  const PoseRows after = PoseRowsFromJson(edit.after_json, command);
  auto snapshot = DemoSnapshot::ReadById(db, edit.demo_id, EditSnapshotOptions(true));
  if (!snapshot) throw CommandError(command + ": the demo of edit " + std::to_string(edit.id) + " is gone");
  const DemoContext c = DemoContext::From(std::move(*snapshot));
  const std::string which = "edit " + std::to_string(edit.id) + " (" + edit.kind + ")";
  if (!c.domain.FindObjectById(before.obj_id) || before.last >= c.demo.info.num_frames)
    throw CommandError(command + ": " + which + " corrected " + before.object + " in frames " +
                       Frames(before.first, before.last) + " of demo " + c.demo.info.id +
                       ", which the project no longer has (re-imported?); cannot " + command + " it");
  const PoseRows& from = undo ? after : before;
  const PoseRows& to = undo ? before : after;
  const auto now = db.ReadFramePoseRows(c.demo.id, from.obj_id, from.first, from.last);
  if (now != from.frames)
    throw CommandError(command + ": the poses of " + from.object + " in frames " + Frames(from.first, from.last) +
                       " of demo " + c.demo.info.id + " were changed after " + which +
                       " outside the edit history (re-imported?); cannot " + command + " it");
  EditOutcome outcome = ApplyPoseChange(db, c, to.obj_id, from.frames, to.frames);
  outcome.kind = edit.kind;
  outcome.edit_id = edit.id;
  outcome.summary = (undo ? "undid " : "redid ") + which + ": " + EditSummary(edit);
  db.SetEditUndone(edit.id, undo);
  return outcome;
}

EditOutcome Restore(Database& db, const EditRecord& edit, bool undo) {
  const std::string command = undo ? "undo" : "redo";
  if (IsPoseKind(edit.kind)) return RestorePoses(db, edit, undo);
  const auto before = StatesFromJson(edit.before_json, command);
  const auto after = StatesFromJson(edit.after_json, command);
  auto snapshot =
      DemoSnapshot::ReadById(db, edit.demo_id, EditSnapshotOptions(!GeometryChanged(before, after).empty()));
  if (!snapshot) throw CommandError(command + ": the demo of edit " + std::to_string(edit.id) + " is gone");
  const DemoContext c = DemoContext::From(std::move(*snapshot));
  const DemoRecord* demo = &c.demo;
  const std::vector<SegmentState>& from = undo ? after : before;
  std::vector<SegmentState> to = undo ? before : after;
  const std::string which = "edit " + std::to_string(edit.id) + " (" + edit.kind + ")";
  std::set<int64_t> from_ids;
  for (const auto& s : from) {
    from_ids.insert(s.segment.id);
    const auto now = db.ReadSegmentById(s.segment.id);
    if (!now || !SameGeometry(*now, s.segment))
      throw CommandError(command + ": segment " + std::to_string(s.segment.id) + " of demo " + demo->info.id +
                         (now ? " was changed" : " was deleted") + " after " + which +
                         " outside the edit history (re-segmented?); cannot " + command + " it");
  }
  for (const auto& s : to) {
    if (from_ids.count(s.segment.id)) continue;
    if (db.ReadSegmentById(s.segment.id))
      throw CommandError(command + ": segment id " + std::to_string(s.segment.id) + " of " + which +
                         " is taken by another segment now; cannot " + command + " it");
  }
  for (const auto& s : to) CheckSegment(c, s.segment, from_ids, command);
  EditOutcome outcome = ApplyChange(db, c, from, to).outcome;
  outcome.kind = edit.kind;
  outcome.edit_id = edit.id;
  outcome.summary = (undo ? "undid " : "redid ") + which + ": " + EditSummary(edit);
  outcome.focus_segment_id = to.empty() ? 0 : to.front().segment.id;
  db.SetEditUndone(edit.id, undo);
  return outcome;
}

}  // namespace

// ------------------------------------------------------------------ edits

EditOutcome SetSegmentFrames(Database& db, const std::string& demo, int index, std::optional<int> start_frame,
                             std::optional<int> end_frame) {
  if (!start_frame && !end_frame) throw CommandError("segment set: give --start and/or --end");
  return ChangeFrames(db, demo, index, "segment.set", [&](Segment& s) {
    if (start_frame) s.start_frame = *start_frame;
    if (end_frame) s.end_frame = *end_frame;
  });
}

EditOutcome NudgeSegment(Database& db, const std::string& demo, int index, int start_delta, int end_delta) {
  if (start_delta == 0 && end_delta == 0) throw CommandError("segment nudge: give --start ±N and/or --end ±N");
  return ChangeFrames(db, demo, index, "segment.nudge", [&](Segment& s) {
    s.start_frame += start_delta;
    s.end_frame += end_delta;
  });
}

EditOutcome SplitSegment(Database& db, const std::string& demo, int index, int at_frame) {
  const std::string command = "segment split";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const Segment& old = SegmentAt(c, index, command);
    if (at_frame <= old.start_frame || at_frame > old.end_frame)
      throw CommandError(command + ": --at " + std::to_string(at_frame) + " must lie in " +
                         Frames(old.start_frame + 1, old.end_frame) + " to split " + Describe(c, index, old) +
                         " (frames " + Frames(old.start_frame, old.end_frame) + ")");
    const SegmentState before = CurrentState(c, old);
    SegmentState first = before, second;
    first.segment.end_frame = at_frame - 1;
    first.segment.origin = SegmentOrigin::kEdited;
    second.segment = old;
    second.segment.id = 0;
    second.segment.revision = 1;
    second.segment.start_frame = at_frame;
    second.segment.origin = SegmentOrigin::kEdited;
    return CommitEdit(db, c, "segment.split", {before}, {first, second}, [&](const States& a, const Segments& now) {
      return Describe(c, index, old) + ": frames " + Frames(old.start_frame, old.end_frame) + " split at " +
             std::to_string(at_frame) + " into segments " + IndexAndFrames(now, a[0]) + " and " +
             IndexAndFrames(now, a[1]);
    });
  });
}

EditOutcome MergeSegment(Database& db, const std::string& demo, int index) {
  const std::string command = "segment merge";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const Segment& first = SegmentAt(c, index, command);
    // Segments of one object never overlap, so the next one in index order is the next in time.
    int next = -1;
    for (size_t i = static_cast<size_t>(index) + 1; i < c.segments.size() && next < 0; ++i)
      if (c.segments[i].obj_id == first.obj_id) next = static_cast<int>(i);
    if (next < 0)
      throw CommandError(command + ": " + Describe(c, index, first) +
                         " is the last segment of its object; nothing to merge it with");
    const Segment& second = c.segments[static_cast<size_t>(next)];
    const std::vector<SegmentState> before = {CurrentState(c, first), CurrentState(c, second)};
    SegmentState merged = before[0];
    merged.segment.end_frame = std::max(first.end_frame, second.end_frame);
    merged.segment.origin = SegmentOrigin::kEdited;
    CheckSegment(c, merged.segment, {first.id, second.id}, command);
    return CommitEdit(db, c, "segment.merge", before, {merged}, [&](const States& a, const Segments& now) {
      return "demo " + c.demo.info.id + " segments " + std::to_string(index) + " and " + std::to_string(next) + " (" +
             c.domain.ObjectName(first.obj_id) + ") merged into segment " +
             std::to_string(IndexOfSegment(now, a[0].segment.id)) + " (frames " +
             Frames(a[0].segment.start_frame, a[0].segment.end_frame) + ")";
    });
  });
}

EditOutcome DeleteSegmentEdit(Database& db, const std::string& demo, int index) {
  const std::string command = "segment delete";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const Segment& old = SegmentAt(c, index, command);
    return CommitEdit(db, c, "segment.delete", {CurrentState(c, old)}, {}, [&](const States&, const Segments&) {
      return Describe(c, index, old) + ", frames " + Frames(old.start_frame, old.end_frame) + ", deleted";
    });
  });
}

EditOutcome AddSegment(Database& db, const std::string& demo, const std::string& object, int start_frame,
                       int end_frame) {
  const std::string command = "segment add";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const ObjectModel* model = c.domain.FindObject(object);
    if (!model) {
      std::string known;
      for (const auto& o : c.domain.objects) known += (known.empty() ? "" : ", ") + o.name;
      throw CommandError(command + ": no object \"" + object + "\" in the domain (objects: " + known + ")");
    }
    SegmentState added;
    added.segment.obj_id = model->obj_id;
    added.segment.start_frame = start_frame;
    added.segment.end_frame = end_frame;
    added.segment.origin = SegmentOrigin::kEdited;
    added.segment.revision = 1;
    CheckSegment(c, added.segment, {}, command);
    return CommitEdit(db, c, "segment.add", {}, {added}, [&](const States& a, const Segments& now) {
      return "demo " + c.demo.info.id + ": added segment " + std::to_string(IndexOfSegment(now, a[0].segment.id)) +
             " (" + object + ", frames " + Frames(start_frame, end_frame) + ")";
    });
  });
}

EditOutcome LabelSegment(Database& db, const std::string& demo, int index, const std::string& judgement,
                         const std::string& note) {
  const std::string command = "label";
  if (judgement != "intended" && judgement != "unintended" && judgement != "unsure")
    throw CommandError(command + ": the judgement is intended, unintended or unsure, not \"" + judgement + "\"");
  return EditDemo(db, demo, command, /*geometry=*/false, [&](const DemoContext& c) {
    const Segment& s = SegmentAt(c, index, command);
    const SegmentState before = CurrentState(c, s);
    SegmentState after = before;
    after.label = LabelRecord{s.id, judgement, note, UtcNow()};
    return CommitEdit(db, c, "label", {before}, {after}, [&](const States&, const Segments&) {
      return Describe(c, index, s) + " labelled " + judgement +
             (before.label ? " (was " + before.label->judgement + ")" : "") + (note.empty() ? "" : ": " + note);
    });
  });
}

// ------------------------------------------------------------- pose edits

EditOutcome SetPose(Database& db, const std::string& demo, const std::string& object, int frame,
                    const Eigen::Vector3d& xyz, const std::optional<Eigen::Vector3d>& rpy_degrees) {
  const std::string command = "pose set";
  if (!xyz.allFinite() || (rpy_degrees && !rpy_degrees->allFinite()))
    throw CommandError(command + ": --xyz and --rpy take finite numbers");
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const ObjectModel& model = ObjectNamed(c, object, command);
    CheckFrame(c, frame, command);
    PoseSample sample;
    sample.X_WO.translation() = xyz;
    sample.score = 1.0;
    sample.status = PoseStatus::kObserved;
    sample.corrected = true;
    if (rpy_degrees) {
      sample.X_WO.linear() = RotationFromRpyDegrees(rpy_degrees->x(), rpy_degrees->y(), rpy_degrees->z());
    } else {
      const ObjectTrack* track = c.tracks->Find(model.obj_id);
      const PoseSample* nearest = track ? NearestKnownSample(*track, frame) : nullptr;
      if (!nearest)
        throw CommandError(command + ": " + object + " has no known pose in demo " + c.demo.info.id +
                           " to take the orientation from; give --rpy R,P,Y (degrees)");
      sample.X_WO.linear() = nearest->X_WO.linear();
    }
    return CommitPoseEdit(db, c, "pose.set", model, frame, frame, [&](std::vector<FramePoseRows>& rows) {
      FramePoseRows& at = rows.front();
      std::string was = "had none";
      if (at.pose)
        was = "was " + std::string(at.pose->status == static_cast<int>(PoseStatus::kInterpolated) ? "interpolated"
                                                                                                     : "observed") +
              (at.pose->corrected ? ", by hand," : "") + " at " + PointMetres({at.pose->x, at.pose->y, at.pose->z});
      const PoseRow row = RowOfSample(sample);
      if (at.pose && *at.pose == row)
        throw CommandError(command + ": " + DescribePoses(c, object) + " already has this pose at frame " +
                           std::to_string(frame));
      at.pose = row;
      Eigen::Vector3d rpy = RpyDegreesFromRotation(sample.X_WO.linear());
      for (int k = 0; k < 3; ++k)
        if (std::abs(rpy[k]) < 0.05) rpy[k] = 0.0;  // no "-0.0"
      return DescribePoses(c, object) + " frame " + std::to_string(frame) + ": pose set to " + PointMetres(xyz) +
             ", rpy (" + FormatFixed(rpy.x(), 1) + ", " + FormatFixed(rpy.y(), 1) + ", " + FormatFixed(rpy.z(), 1) +
             ")° (" + was + ")";
    });
  });
}

EditOutcome RejectPoses(Database& db, const std::string& demo, const std::string& object, int first, int last) {
  const std::string command = "pose reject";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const ObjectModel& model = ObjectNamed(c, object, command);
    CheckFrames(c, first, last, command);
    return CommitPoseEdit(db, c, "pose.reject", model, first, last, [&](std::vector<FramePoseRows>& rows) {
      int observed = 0, removed = 0;
      for (FramePoseRows& at : rows) {
        if (!at.pose) continue;
        if (RetirePose(at, kRejectedByHand)) ++observed;
        else ++removed;
      }
      if (observed + removed == 0)
        throw CommandError(command + ": " + DescribePoses(c, object) + " has no pose in frames " +
                           Frames(first, last) + "; nothing to reject");
      return DescribePoses(c, object) + " frames " + Frames(first, last) + ": " + std::to_string(observed) +
             " observed pose" + (observed == 1 ? "" : "s") + " rejected, " + std::to_string(removed) +
             " interpolated or corrected removed";
    });
  });
}

EditOutcome InterpolatePoses(Database& db, const std::string& demo, const std::string& object, int first,
                             int last) {
  const std::string command = "pose interpolate";
  return EditDemo(db, demo, command, [&](const DemoContext& c) {
    const ObjectModel& model = ObjectNamed(c, object, command);
    CheckFrames(c, first, last, command);
    const ObjectTrack* track = c.tracks->Find(model.obj_id);
    const InterpolationAnchors anchors = track ? FindInterpolationAnchors(*track, first, last) : InterpolationAnchors{};
    if (!anchors.before || !anchors.after) {
      std::string sides;
      if (!anchors.before) sides = "before frame " + std::to_string(first);
      if (!anchors.after) sides += (sides.empty() ? "" : " nor ") + std::string("after frame ") + std::to_string(last);
      throw CommandError(command + ": " + DescribePoses(c, object) + " has no observed pose " + sides +
                         " to interpolate frames " + Frames(first, last) + " from");
    }
    const std::vector<PoseSample> samples = InterpolateFrames(*track, first, last, *anchors.before, *anchors.after);
    return CommitPoseEdit(db, c, "pose.interpolate", model, first, last, [&](std::vector<FramePoseRows>& rows) {
      int replaced = 0;
      for (size_t k = 0; k < rows.size(); ++k) {
        if (RetirePose(rows[k], kReplacedByHand)) ++replaced;
        rows[k].pose = RowOfSample(samples[k]);
      }
      return DescribePoses(c, object) + " frames " + Frames(first, last) + ": interpolated between frames " +
             std::to_string(*anchors.before) + " and " + std::to_string(*anchors.after) + " (" +
             std::to_string(replaced) + " observed pose" + (replaced == 1 ? "" : "s") + " replaced)";
    });
  });
}

EditOutcome UndoEdit(Database& db) {
  Transaction tx(db);
  const auto edits = db.ReadEdits();
  const EditRecord* last = nullptr;
  for (const auto& e : edits)
    if (!e.undone) last = &e;
  if (!last) throw CommandError("undo: nothing to undo in " + db.path());
  EditOutcome outcome = Restore(db, *last, true);
  tx.Commit();
  return outcome;
}

EditOutcome RedoEdit(Database& db) {
  Transaction tx(db);
  const auto edits = db.ReadEdits();
  const EditRecord* first = nullptr;
  for (const auto& e : edits)
    if (e.undone) {
      first = &e;
      break;
    }
  if (!first) throw CommandError("redo: nothing to redo in " + db.path());
  EditOutcome outcome = Restore(db, *first, false);
  tx.Commit();
  return outcome;
}

std::string EditSummary(const EditRecord& edit) {
  try {
    return json::parse(edit.after_json).value("summary", "");
  } catch (const json::exception&) {
    return "";
  }
}

int SegmentIndexOf(Database& db, int64_t demo_id, int64_t segment_id) {
  return IndexOfSegment(db.ReadSegments(demo_id), segment_id);
}

}  // namespace motive
