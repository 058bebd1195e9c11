// The project file: one SQLite database per dataset (like COLMAP's), the
// single source of truth for the domain, demos, videos, poses, segments,
// labels, runs, decisions, goals and the edit history. Schema: docs/store.md.
//
// Every write happens inside a Transaction: a command completes, or leaves
// the file as it was. Methods are verb-first (ReadX, WriteX, UpdateX,
// DeleteX, NumX) and throw StoreError on any SQLite failure.
#pragma once

#include "reasoning/types.h"
#include "store/sqlite_util.h"

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace motive {

/// The schema version this program writes (PRAGMA user_version).
constexpr int kSchemaVersion = 4;
/// PRAGMA application_id of a motive project file ("MOTV").
constexpr int32_t kApplicationId = 0x4D4F5456;

struct DemoRecord {
  int64_t id = 0;
  DemoInfo info;
  int width = 0;
  int height = 0;
  std::string source_sha256;  ///< hash of the demo's input files, to detect changes
  std::string pose_source;    ///< "gt" or "csv"
  /// The track filter's parameters the demo was imported with, as a JSON
  /// object name → value (TrackFilterParams::ToParamSet); "{}" for a demo
  /// imported before schema version 3, unfiltered.
  std::string track_filter_json = "{}";
};

struct VideoRecord {
  std::string path;  ///< absolute path at import time
  std::string sha256;
  int frame_count = 0;
  double fps = 0.0;
  int width = 0;
  int height = 0;
  std::string codec;  ///< FourCC as text
};

struct PoseCounts {
  /// frames × the objects in the demo's scene: those with at least one
  /// observed or rejected pose. An object never observed in the demo is
  /// absent (FORMATS.md), not missing.
  int64_t expected = 0;
  int64_t observed = 0;      ///< reported by the tracker and kept
  int64_t interpolated = 0;  ///< filled in over short gaps
  int64_t rejected = 0;      ///< reported, and rejected by the track filter as gross errors
  int64_t objects_present = 0;
  /// The share of the present objects' (object, frame) pairs without an
  /// observed pose (rejected ones count as missing).
  double MissingFraction() const {
    return expected > 0 ? 1.0 - static_cast<double>(observed) / static_cast<double>(expected) : 0.0;
  }
};

/// One stored pose row of an object at a frame, its values as the file holds them (a row of `poses`, or of
/// `rejected_poses` with its reason): what a pose edit saves and restores exactly.
struct PoseRow {
  double x = 0, y = 0, z = 0;             ///< metres, world
  double qw = 1, qx = 0, qy = 0, qz = 0;  ///< as stored (not normalized)
  double score = 0.0;
  int status = 1;          ///< poses: 1 observed, 2 interpolated (unused for a rejected row)
  bool corrected = false;  ///< poses: set or interpolated by hand
  std::string reason;      ///< rejected_poses: why

  bool operator==(const PoseRow& o) const {
    return x == o.x && y == o.y && z == o.z && qw == o.qw && qx == o.qx && qy == o.qy && qz == o.qz &&
           score == o.score && status == o.status && corrected == o.corrected && reason == o.reason;
  }
  bool operator!=(const PoseRow& o) const { return !(*this == o); }
};

/// The rows of one object at one frame: its pose (poses) and its rejected observation (rejected_poses).
struct FramePoseRows {
  int frame = 0;
  std::optional<PoseRow> pose;
  std::optional<PoseRow> rejected;

  bool operator==(const FramePoseRows& o) const {
    return frame == o.frame && pose == o.pose && rejected == o.rejected;
  }
};

struct RunRecord {
  int64_t id = 0;
  std::string method;
  std::string params_json = "{}";
  uint64_t seed = 0;
  std::string program_version;
  std::string started_at;
  std::string finished_at;
  std::string status = "running";  ///< "running", "complete", "failed"
  std::string note;
};

/// What a run holds of a demo, for the queries that look for the run covering it.
enum class RunCoverage {
  kAny,        ///< a goal or a decision of one of its segments
  kDecisions,  ///< a decision of one of its segments
  kGoal,       ///< a goal
};

struct StoredDecision {
  int64_t run_id = 0;
  int64_t segment_id = 0;
  int segment_revision = 0;
  bool stale = false;
  SegmentDecision decision;  ///< indices (segment_index, blocked, unblocks) as of now
};

struct StoredGoal {
  int64_t run_id = 0;
  int64_t demo_id = 0;
  std::vector<std::string> atoms;
  bool stale = false;
};

struct LabelRecord {
  int64_t segment_id = 0;
  std::string judgement;  ///< "intended", "unintended" or "unsure"
  std::string note;
  std::string updated_at;
};

struct EditRecord {
  int64_t id = 0;
  int64_t demo_id = 0;
  std::string kind;         ///< e.g. "segment.set", "segment.split", "label"
  std::string before_json;  ///< state before (JSON), for undo
  std::string after_json;   ///< state after (JSON), for redo
  std::string at;           ///< ISO 8601 UTC
  bool undone = false;
};

class Database;

/// What Transaction and ReadSnapshot share: a transaction begun on construction over a Database whose prepared
/// statements were reset first (so that none keeps an older read snapshot), and `open_` until it ends.
class ScopedTransaction {
 public:
  ScopedTransaction(const ScopedTransaction&) = delete;
  ScopedTransaction& operator=(const ScopedTransaction&) = delete;

 protected:
  /// Resets every prepared statement of `db`, then runs `begin` ("BEGIN IMMEDIATE", "BEGIN DEFERRED").
  ScopedTransaction(Database& db, const char* begin);
  ~ScopedTransaction() = default;
  /// Resets every prepared statement of the database.
  void ResetStatements();
  /// Runs COMMIT; throws StoreError when it fails.
  void ExecCommit();
  /// Runs ROLLBACK, ignoring any failure (for destructors).
  void RollbackQuietly();

  Database* db_;
  bool open_ = true;
};

/// A write transaction (BEGIN IMMEDIATE). Rolls back unless committed.
class Transaction : private ScopedTransaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  void Commit();
};

/// A read transaction (BEGIN DEFERRED, reads only): every read until End()
/// sees the file as one commit left it, whatever other processes commit
/// meanwhile (a WAL snapshot). It takes no lock a writer waits for.
class ReadSnapshot : private ScopedTransaction {
 public:
  explicit ReadSnapshot(Database& db);
  ~ReadSnapshot();
  /// Ends the snapshot (also done by the destructor).
  void End();
};

class Database {
 public:
  enum class Mode { kReadOnly, kReadWrite, kCreate };

  /// Opens (and with kCreate, creates) a project file. Refuses a foreign
  /// SQLite file and one written by a newer motive; migrates an older one in
  /// one transaction. Throws StoreError with a message naming the file.
  static std::unique_ptr<Database> Open(const std::string& path, Mode mode = Mode::kCreate);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  const std::string& path() const { return path_; }
  /// Whether this Open created the file (it did not exist before).
  bool created_file() const { return created_file_; }

  /// After a failed command: removes the project file (and its -wal and -shm)
  /// when this Open created it, it holds nothing but the empty schema, and no
  /// other process has it open (SQLite's shared lock on F-shm says so). The
  /// connection is closed then; the Database must not be used afterwards.
  /// A command that fails on a file it created leaves no file behind.
  /// Returns whether the file was removed; never throws.
  bool DiscardIfNewAndEmpty() noexcept;
  sqlite3* handle() const { return db_; }
  int SchemaVersion();

  // Domain and objects.
  bool HasDomain();
  /// Writes the domain and its objects (with meshes); replaces any previous one.
  void WriteDomain(const Domain& domain, const std::string& source_json, const std::string& sha256);
  Domain ReadDomain();
  std::string ReadDomainSha256();
  /// domain.json as imported ("" without a domain).
  std::string ReadDomainSourceJson();

  // Demos.
  std::vector<DemoRecord> ReadAllDemos();
  std::optional<DemoRecord> ReadDemo(const std::string& name);
  std::optional<DemoRecord> ReadDemoById(int64_t id);
  int64_t WriteDemo(const DemoRecord& demo);
  /// Deletes a demo and everything that hangs off it (poses, segments, ...).
  void DeleteDemo(int64_t demo_id);
  int64_t NumDemos();

  void WriteCamera(int64_t demo_id, const DemoCamera& camera);
  DemoCamera ReadCamera(int64_t demo_id);
  void WriteVideo(int64_t demo_id, const VideoRecord& video);
  std::optional<VideoRecord> ReadVideo(int64_t demo_id);

  // Poses: one row per known (demo, object, frame).
  void WriteTracks(int64_t demo_id, const DemoTracks& tracks);
  DemoTracks ReadTracks(int64_t demo_id);
  PoseCounts CountPoses(int64_t demo_id);
  /// Of the demo's observed poses: the frames with at least one, and the
  /// lowest and highest score (NaN without any).
  struct ObservedPoseStats {
    int64_t frames = 0;
    double min_score = std::numeric_limits<double>::quiet_NaN();
    double max_score = std::numeric_limits<double>::quiet_NaN();
  };
  ObservedPoseStats ReadObservedPoseStats(int64_t demo_id);
  /// The obj_ids with an observed or a rejected pose in the demo, sorted:
  /// the objects of its scene. The domain's other objects are absent.
  std::vector<int> ReadPresentObjects(int64_t demo_id);
  int64_t NumPoses();
  int64_t NumRejectedPoses();
  /// The rows of object `obj_id` in frames [first, last] of the demo, one per frame in order (frames without
  /// a row have neither).
  std::vector<FramePoseRows> ReadFramePoseRows(int64_t demo_id, int obj_id, int first, int last);
  /// Makes the object's rows at each frame of `rows` exactly those given (deleting what a frame lacks).
  void WriteFramePoseRows(int64_t demo_id, int obj_id, const std::vector<FramePoseRows>& rows);

  // Segments, sorted by (start_frame, obj_id, id); a segment's index is its
  // position in that order.
  std::vector<Segment> ReadSegments(int64_t demo_id);
  std::optional<Segment> ReadSegmentById(int64_t segment_id);
  int64_t InsertSegment(int64_t demo_id, const Segment& segment);
  /// Updates frames, object and origin, and bumps the revision.
  void UpdateSegment(const Segment& segment);
  void DeleteSegment(int64_t segment_id);
  /// Replaces the demo's automatic segments, keeping those a person edited.
  void ReplaceAutomaticSegments(int64_t demo_id, const std::vector<Segment>& segments);
  int64_t DemoOfSegment(int64_t segment_id);

  // Labels.
  void WriteLabel(const LabelRecord& label);
  void DeleteLabel(int64_t segment_id);
  std::optional<LabelRecord> ReadLabel(int64_t segment_id);
  std::vector<LabelRecord> ReadLabels(int64_t demo_id);

  // Runs.
  int64_t WriteRun(const RunRecord& run);
  void UpdateRun(const RunRecord& run);
  std::vector<RunRecord> ReadRuns();
  std::optional<RunRecord> ReadRun(int64_t run_id);
  /// The newest complete run of `method` (any method when empty).
  std::optional<RunRecord> ReadLatestRun(const std::string& method = "");
  /// The newest (highest id) complete run of `method` (any method when
  /// empty) that holds what `coverage` says of the demo `demo_id`, or of any
  /// demo when `demo_id` is 0.
  std::optional<RunRecord> ReadLatestRunCovering(int64_t demo_id, RunCoverage coverage,
                                                 const std::string& method = "");
  /// The names of the demos the run covers (a goal or a decision), sorted.
  std::vector<std::string> ReadRunDemoNames(int64_t run_id);
  int64_t NumRuns();

  // Decisions and goals of a run.
  /// Stores one segment's decision; `segment_ids` maps this demo's segment
  /// indices to segment ids, so that references survive later edits.
  void WriteDecision(int64_t run_id, int64_t segment_id, int segment_revision,
                     const SegmentDecision& decision, const std::vector<int64_t>& segment_ids);
  /// The run's decisions for a demo, with indices mapped to the demo's
  /// current segments (references to deleted segments are dropped).
  std::vector<StoredDecision> ReadDecisions(int64_t run_id, int64_t demo_id);
  void DeleteDecisions(int64_t run_id, int64_t demo_id);
  void WriteGoal(int64_t run_id, int64_t demo_id, const std::vector<std::string>& atoms);
  std::optional<StoredGoal> ReadGoal(int64_t run_id, int64_t demo_id);
  /// Marks stale the decisions of the given segments and the goals of the demo, in every run.
  void MarkStale(int64_t demo_id, const std::vector<int64_t>& segment_ids);

  /// A text that changes whenever anything a method reads of the demo
  /// changes: its row (a re-import, which also rewrites its poses, changes
  /// source_sha256 and imported_at), its segments (ids, frames, objects,
  /// origins, revisions), its pose edits (ids, undone: `motive pose` changes
  /// poses without a re-import) and, with `run_id` > 0, the revision and stale flag
  /// of each of the run's decisions and its goal. Labels are left out: no
  /// method reads them. Empty when there is no such demo.
  std::string ReadDemoFingerprint(int64_t demo_id, int64_t run_id);

  // Edit history.
  int64_t WriteEdit(const EditRecord& edit);
  std::vector<EditRecord> ReadEdits(std::optional<int64_t> demo_id = std::nullopt);
  void SetEditUndone(int64_t edit_id, bool undone);
  /// Drops undone edits (a new edit after undo discards the redo branch).
  void DeleteUndoneEdits();

  /// Runs PRAGMA integrity_check and foreign_key_check; empty when healthy.
  std::vector<std::string> CheckIntegrity();

 private:
  friend class ScopedTransaction;
  /// Resets every prepared statement, so that none keeps a read snapshot.
  void ResetStatements();
  Database(sqlite3* db, std::string path);
  void Configure(Mode mode);
  void CreateSchema();
  void Migrate();
  sqlite::Statement& Prepared(const char* key, std::string_view sql);

  sqlite3* db_ = nullptr;
  std::string path_;
  bool created_file_ = false;
  std::map<std::string, sqlite::Statement> statements_;
};

/// The current time as ISO 8601 UTC ("2026-12-12T20:51:14Z").
std::string UtcNow();

/// Object symmetries as JSON text in BOP units, as models_info.json writes
/// them: {"symmetries_continuous": [{"axis": [x, y, z], "offset": [mm]}],
/// "symmetries_discrete": [[16 numbers, row-major 4×4, translation mm]]};
/// a key is left out when it has no entries ("{}" without symmetries).
std::string SymmetriesToJson(const ObjectSymmetries& symmetries);
/// The inverse of SymmetriesToJson (metres inside). Throws StoreError when
/// the text is not of that shape.
ObjectSymmetries SymmetriesFromJson(const std::string& text);

}  // namespace motive

namespace motive {

// ------------------------------------------------------------ merging shards
// `motive merge` (docs/formats-extra.md, "Runs"): the runs, decisions and
// goals of shards, copies of one project each reasoned about some of its
// demos (`motive reason --all --shard K/N`), merged into the project.

/// What MergeShards did.
struct MergeReport {
  int shards = 0;
  int runs_created = 0;  ///< runs made in the project for shard runs it had none like
  int runs_joined = 0;   ///< shard runs that became a run the project had, or one this merge made
  /// (run, demo) results copied: new to the project's run, or replacing its
  /// stale or incomplete results of the demo.
  int demo_results_copied = 0;
  int demo_results_same = 0;  ///< (run, demo) results the project already held, identical
  int demo_results_kept = 0;  ///< the shard's were stale or incomplete and the project's current
  int decisions_copied = 0;
  int goals_copied = 0;
  int segments_copied = 0;  ///< segments a shard's segmentation made, copied to demos that had none
  std::vector<int64_t> runs;  ///< the project's runs the shards' runs became, ascending
};

/// A shard that cannot be merged, in one line naming the shard file (and the
/// demo): another dataset, other segments, results that conflict.
struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Merges the complete runs of the project files `shard_paths` (opened read
/// only) into `out`, in one transaction: all of it, or nothing (any error
/// rolls it back). Each shard must hold the same dataset as `out` (the
/// domain's sha256, the same demos with the same source_sha256), else a
/// MergeError names it. A shard run becomes the run of `out` with the same id
/// and record (a run the copy was made with), else the one this merge made or
/// the newest complete one of `out` with the same method, parameters
/// (params JSON) and seed, else a new run with its record. For each demo a
/// shard run covers, its decisions and goal are copied to that run (segment
/// ids mapped by the demos' segments, in order); segments a shard's
/// segmentation made are copied first, in demo name order, to demos of `out`
/// that have none; other segments than `out`'s are refused. Results that
/// differ from what the run already holds of the demo are refused (a
/// MergeError naming the demo), unless one side is current (a fresh goal, and
/// a fresh decision for each of the demo's segments at its revision) and the
/// other not: the current one is kept. Labels and edits are not merged.
MergeReport MergeShards(Database& out, const std::vector<std::string>& shard_paths);

}  // namespace motive
