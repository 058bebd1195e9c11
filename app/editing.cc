#include "app/editing.h"

#include "app/cli.h"
#include "reasoning/segment_edits.h"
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

EditOutcome Restore(Database& db, const EditRecord& edit, bool undo) {
  const std::string command = undo ? "undo" : "redo";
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
