// Frame-exact segment edits and labels, each stored with its before and after
// state in the project file's edit history (undo, redo), and the incremental
// invalidation of exactly the decisions an edit can change.
//
// Every function here opens and commits its own transaction: an edit, its
// history entry and the stale marks land together or not at all. Each reads
// its demo once (a DemoSnapshot), writes the new segments, and computes what
// they make stale with the pure functions of reasoning/segment_edits.h. Refusals
// are CommandError with a one-line message that names the command.
#pragma once

#include "reasoning/types.h"
#include "store/database.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// What an edit, undo or redo did.
struct EditOutcome {
  int64_t edit_id = 0;
  std::string kind;                      ///< "segment.set", "label", ...
  std::string summary;                   ///< one line, indices as of the edit
  std::vector<std::string> warnings;     ///< e.g. the object does not move in the new range
  std::vector<int64_t> stale_segments;   ///< segments whose stored decisions were marked stale
  std::string demo;                      ///< the demo's id (name)
  int64_t focus_segment_id = 0;          ///< the segment the edit is about; 0 when none is left
};

/// `segment set`: new frames for segment `index` (a missing bound is kept).
EditOutcome SetSegmentFrames(Database& db, const std::string& demo, int index, std::optional<int> start_frame,
                             std::optional<int> end_frame);
/// `segment nudge`: moves the bounds by the given numbers of frames.
EditOutcome NudgeSegment(Database& db, const std::string& demo, int index, int start_delta, int end_delta);
/// `segment split`: [start, at−1] keeps the segment's id, [at, end] is a new segment.
EditOutcome SplitSegment(Database& db, const std::string& demo, int index, int at_frame);
/// `segment merge`: joins the segment with the next segment of the same object (the first keeps its id).
EditOutcome MergeSegment(Database& db, const std::string& demo, int index);
/// `segment delete`.
EditOutcome DeleteSegmentEdit(Database& db, const std::string& demo, int index);
/// `segment add`: a new segment of `object` over [start, end].
EditOutcome AddSegment(Database& db, const std::string& demo, const std::string& object, int start_frame,
                       int end_frame);
/// `label`: a person's judgement ("intended", "unintended", "unsure") of a segment.
EditOutcome LabelSegment(Database& db, const std::string& demo, int index, const std::string& judgement,
                         const std::string& note);

// Pose corrections (`motive pose`): each stores the affected rows of
// `poses` and `rejected_poses` before and after it (kinds "pose.set",
// "pose.reject", "pose.interpolate"), marks stale the decisions that read
// those frames (reasoning/pose_edits.h) and the demo's goals, and never
// re-segments. Frames are the demo's, world poses in metres.

/// `pose set`: the pose of `object` at `frame`: position `xyz`, orientation
/// `rpy_degrees` (extrinsic X-Y-Z, RotationFromRpyDegrees) or, without it,
/// that of the frame's pose, else of the nearest known one. Stored observed,
/// score 1, corrected; a rejected observation of the frame stays.
EditOutcome SetPose(Database& db, const std::string& demo, const std::string& object, int frame,
                    const Eigen::Vector3d& xyz, const std::optional<Eigen::Vector3d>& rpy_degrees);
/// `pose reject`: the observed poses the tracker reported in frames [first,
/// last] become rejected ("rejected by hand"; a frame that already has a
/// rejected observation keeps that one); interpolated poses and poses set
/// by hand are removed.
EditOutcome RejectPoses(Database& db, const std::string& demo, const std::string& object, int first, int last);
/// `pose interpolate`: frames [first, last] interpolated between the nearest
/// observed poses outside them (FindInterpolationAnchors); the tracker's
/// observations there become rejected ("replaced by hand").
EditOutcome InterpolatePoses(Database& db, const std::string& demo, const std::string& object, int first,
                             int last);

/// Restores the state before the newest edit that is not undone.
EditOutcome UndoEdit(Database& db);
/// Re-applies the oldest undone edit.
EditOutcome RedoEdit(Database& db);

/// The summary line stored with an edit ("" for edits written elsewhere).
std::string EditSummary(const EditRecord& edit);

/// The position of segment `segment_id` among the demo's current segments
/// as stored now; −1 when gone (IndexOfSegment on a snapshot's segments).
int SegmentIndexOf(Database& db, int64_t demo_id, int64_t segment_id);

}  // namespace motive
