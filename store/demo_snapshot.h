// One demo as a command reads it: everything reasoning, editing and drawing
// need of it, read once, in one read transaction, then computed on in
// memory (after COLMAP's DatabaseCache: Create(database, options), then
// compute). Commands are: parse options, read a snapshot, call pure
// functions (reasoning/), write once (docs/architecture.md).
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/types.h"
#include "store/database.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// What to read besides the demo's record and segments.
struct DemoSnapshotOptions {
  bool domain = false;       ///< the domain (with its object meshes)
  bool tracks = false;       ///< the poses
  bool labels = false;       ///< the labels of its segments
  bool camera = false;       ///< the camera
  bool every_run = false;    ///< the decisions of every run that has some for the demo (`runs`)
  bool fingerprint = false;  ///< Database::ReadDemoFingerprint against `run_id`
  /// With run_id > 0: the run's decisions and goal for the demo (`decisions`, `goal`).
  int64_t run_id = 0;
};

/// The decisions of one run for one demo.
struct RunDecisions {
  RunRecord run;
  std::vector<StoredDecision> decisions;
};

struct DemoSnapshot {
  DemoRecord demo;
  /// Sorted as the store sorts them; a segment's index is its position.
  std::vector<Segment> segments;
  std::optional<Domain> domain;
  std::optional<DemoTracks> tracks;
  std::map<int64_t, LabelRecord> labels;  ///< by segment id
  std::optional<DemoCamera> camera;
  std::vector<RunDecisions> runs;  ///< every_run: oldest run first
  std::vector<StoredDecision> decisions;  ///< run_id's, by segment index order of storage
  std::optional<StoredGoal> goal;         ///< run_id's
  std::string fingerprint;                ///< as Database::ReadDemoFingerprint(demo, run_id)

  /// Reads demo `name` (nullopt when there is none). Inside an open
  /// Transaction or ReadSnapshot the reads are part of it; otherwise they
  /// run in a ReadSnapshot of their own, so that they always agree.
  static std::optional<DemoSnapshot> Read(Database& db, const std::string& name, const DemoSnapshotOptions& options);
  /// The same for a demo known by its row id.
  static std::optional<DemoSnapshot> ReadById(Database& db, int64_t demo_id, const DemoSnapshotOptions& options);
};

/// The reasoning parameters `run` was computed with, from its stored
/// parameters: the defaults where it records none (a baseline's run) or
/// where what it records is not valid.
ReasoningParams RunReasoningParams(const RunRecord& run);

}  // namespace motive
