#include "store/schema.h"

#include <array>
#include <cstddef>

namespace motive::schema {
namespace {

/// Copies the text of `part` (without its terminating NUL) to `text` at `at`, and advances `at`.
template <size_t Size, size_t N>
constexpr void Append(std::array<char, Size>& text, size_t& at, const char (&part)[N]) {
  for (size_t i = 0; i + 1 < N; ++i) text[at++] = part[i];
}

/// The texts of `parts` one after another, NUL-terminated, joined at compile time: a schema step stays one
/// constant where it repeats the text of another step.
template <size_t... N>
constexpr std::array<char, (N + ...) - sizeof...(N) + 1> Join(const char (&... parts)[N]) {
  std::array<char, (N + ...) - sizeof...(N) + 1> text{};
  size_t at = 0;
  (Append(text, at, parts), ...);
  return text;
}

// Text that stands in more than one step. Like the steps, it is history: never edit it (a change to the
// schema is a new migration step).

/// The edits table's columns after `id`: version 1 made them, version 2 rebuilt the table with them unchanged.
constexpr char kEditsColumnsAfterId[] = R"SQL(
  demo_id INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  kind    TEXT NOT NULL,
  before  TEXT NOT NULL,             -- JSON
  after   TEXT NOT NULL,             -- JSON
  at      TEXT NOT NULL,
  undone  INTEGER NOT NULL DEFAULT 0
);)SQL";

/// segment_view up to the end of version 1's columns; version 3 adds `uncertain` after them.
constexpr char kSegmentViewHead[] = R"SQL(CREATE VIEW segment_view AS
SELECT d.name AS demo, d.task AS task, s.id AS segment_id,
       (SELECT COUNT(*) FROM segments s2 WHERE s2.demo_id = s.demo_id AND
          (s2.start_frame < s.start_frame OR (s2.start_frame = s.start_frame AND
           (s2.obj_id < s.obj_id OR (s2.obj_id = s.obj_id AND s2.id < s.id))))) AS segment_index,
       o.name AS object, s.start_frame, s.end_frame, s.origin, s.revision,
       dec.run_id AS run_id, dec.decision AS decision, dec.margin AS margin,
       dec.observed_cost AS observed_cost, dec.stale AS stale,
       l.judgement AS label, l.note AS label_note)SQL";

/// segment_view from its FROM clause to its end, in versions 1 and 3 alike.
constexpr char kSegmentViewFrom[] = R"SQL(
FROM segments s
JOIN demos d ON d.id = s.demo_id
JOIN objects o ON o.obj_id = s.obj_id
LEFT JOIN decisions dec ON dec.segment_id = s.id AND dec.run_id =
       (SELECT MAX(run_id) FROM decisions WHERE segment_id = s.id)
LEFT JOIN labels l ON l.segment_id = s.id;)SQL";

/// demo_view up to and with `interpolated_poses`; version 3 adds `rejected_poses` after it and counts
/// `expected_poses` otherwise.
constexpr char kDemoViewHead[] = R"SQL(CREATE VIEW demo_view AS
SELECT d.name AS demo, d.task, d.fps, d.num_frames, d.blocking_object, d.goal AS true_goal,
       (SELECT COUNT(*) FROM segments s WHERE s.demo_id = d.id) AS segments,
       (SELECT COUNT(*) FROM poses p WHERE p.demo_id = d.id AND p.status = 1) AS observed_poses,
       (SELECT COUNT(*) FROM poses p WHERE p.demo_id = d.id AND p.status = 2) AS interpolated_poses,)SQL";

/// demo_view from `latest_goal` to its end, in versions 1 and 3 alike.
constexpr char kDemoViewTail[] = R"SQL(
       (SELECT g.atoms FROM goals g WHERE g.demo_id = d.id ORDER BY g.run_id DESC LIMIT 1) AS latest_goal
FROM demos d;)SQL";

constexpr auto kCreateV1Text = Join(R"SQL(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);

CREATE TABLE domain (
  id          INTEGER PRIMARY KEY CHECK (id = 1),
  name        TEXT NOT NULL,
  table_min_x REAL NOT NULL, table_min_y REAL NOT NULL,
  table_max_x REAL NOT NULL, table_max_y REAL NOT NULL,
  cook_seconds REAL NOT NULL,
  source_json TEXT NOT NULL,
  sha256      TEXT NOT NULL
);

CREATE TABLE regions (
  name    TEXT PRIMARY KEY,
  ordinal INTEGER NOT NULL,
  polygon TEXT NOT NULL          -- JSON [[x,y],...] metres, counter-clockwise
);

CREATE TABLE region_predicates (
  name    TEXT PRIMARY KEY,
  ordinal INTEGER NOT NULL,
  regions TEXT NOT NULL          -- JSON ["region", ...]
);

CREATE TABLE objects (
  obj_id     INTEGER PRIMARY KEY,
  name       TEXT NOT NULL UNIQUE,
  ingredient INTEGER NOT NULL DEFAULT 0,
  container  INTEGER NOT NULL DEFAULT 0,
  mesh_file  TEXT NOT NULL,
  size_x REAL NOT NULL, size_y REAL NOT NULL, size_z REAL NOT NULL,
  diameter   REAL NOT NULL,
  mesh_vertices  BLOB NOT NULL,  -- float64 x,y,z per vertex, metres
  mesh_triangles BLOB NOT NULL   -- int32 i,j,k per triangle
);

CREATE TABLE demos (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL UNIQUE,
  task            TEXT NOT NULL DEFAULT '',
  fps             REAL NOT NULL CHECK (fps > 0),
  num_frames      INTEGER NOT NULL CHECK (num_frames > 0),
  goal            TEXT,          -- JSON sorted atoms; NULL when unknown
  blocking_object TEXT NOT NULL DEFAULT '',
  video           TEXT NOT NULL DEFAULT '',
  width           INTEGER NOT NULL DEFAULT 0,
  height          INTEGER NOT NULL DEFAULT 0,
  source_sha256   TEXT NOT NULL,
  pose_source     TEXT NOT NULL CHECK (pose_source IN ('gt', 'csv')),
  imported_at     TEXT NOT NULL
);

CREATE TABLE cameras (
  demo_id INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  frame   INTEGER NOT NULL,      -- a single frame 0 means a static camera
  fx REAL NOT NULL, fy REAL NOT NULL, cx REAL NOT NULL, cy REAL NOT NULL, skew REAL NOT NULL,
  X_CW    BLOB NOT NULL,         -- float64 R (row-major 9) then t (3, metres)
  PRIMARY KEY (demo_id, frame)
) WITHOUT ROWID;

CREATE TABLE videos (
  demo_id     INTEGER PRIMARY KEY REFERENCES demos(id) ON DELETE CASCADE,
  path        TEXT NOT NULL,
  sha256      TEXT NOT NULL,
  frame_count INTEGER NOT NULL,
  fps         REAL NOT NULL,
  width       INTEGER NOT NULL,
  height      INTEGER NOT NULL,
  codec       TEXT NOT NULL
);

-- One row per known pose; a (demo, object, frame) without a row was not
-- observed and could not be interpolated.
CREATE TABLE poses (
  demo_id INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  obj_id  INTEGER NOT NULL REFERENCES objects(obj_id),
  frame   INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,             -- metres, world
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  score  REAL NOT NULL,
  status INTEGER NOT NULL CHECK (status IN (1, 2)),              -- 1 observed, 2 interpolated
  PRIMARY KEY (demo_id, obj_id, frame)
) WITHOUT ROWID;

CREATE TABLE segments (
  id          INTEGER PRIMARY KEY,
  demo_id     INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  obj_id      INTEGER NOT NULL REFERENCES objects(obj_id),
  start_frame INTEGER NOT NULL,
  end_frame   INTEGER NOT NULL,
  origin      TEXT NOT NULL CHECK (origin IN ('automatic', 'edited')),
  revision    INTEGER NOT NULL DEFAULT 1,
  CHECK (start_frame <= end_frame)
);
CREATE INDEX segments_by_demo ON segments(demo_id, start_frame);

CREATE TABLE labels (
  segment_id INTEGER PRIMARY KEY REFERENCES segments(id) ON DELETE CASCADE,
  judgement  TEXT NOT NULL CHECK (judgement IN ('intended', 'unintended', 'unsure')),
  note       TEXT NOT NULL DEFAULT '',
  updated_at TEXT NOT NULL
);

CREATE TABLE runs (
  id              INTEGER PRIMARY KEY,
  method          TEXT NOT NULL,
  params          TEXT NOT NULL,     -- JSON
  seed            INTEGER NOT NULL,
  program_version TEXT NOT NULL,
  started_at      TEXT NOT NULL,
  finished_at     TEXT,
  status          TEXT NOT NULL CHECK (status IN ('running', 'complete', 'failed')),
  note            TEXT NOT NULL DEFAULT ''
);

CREATE TABLE decisions (
  run_id           INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  segment_id       INTEGER NOT NULL REFERENCES segments(id) ON DELETE CASCADE,
  segment_revision INTEGER NOT NULL,
  decision         TEXT NOT NULL,    -- task, motion, none
  margin           REAL,
  observed_cost    REAL,
  evidence         TEXT NOT NULL,    -- JSON: predicates, blocked/unblocks (segment ids), hypotheses
  paths            BLOB,             -- float64 x,y,z of every hypothesis path, see docs/store.md
  stale            INTEGER NOT NULL DEFAULT 0,
  computed_at      TEXT NOT NULL,
  PRIMARY KEY (run_id, segment_id)
);
CREATE INDEX decisions_by_segment ON decisions(segment_id);

CREATE TABLE goals (
  run_id  INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  demo_id INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  atoms   TEXT NOT NULL,             -- JSON sorted atoms
  stale   INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (run_id, demo_id)
);

CREATE TABLE edits (
  id      INTEGER PRIMARY KEY,)SQL",
                                    kEditsColumnsAfterId, R"SQL(

-- Views for use from outside (sqlite3 motive.db 'select * from segment_view').
)SQL",
                                    kSegmentViewHead, kSegmentViewFrom, R"SQL(

)SQL",
                                    kDemoViewHead, R"SQL(
       d.num_frames * (SELECT COUNT(*) FROM objects) AS expected_poses,)SQL",
                                    kDemoViewTail, R"SQL(

CREATE VIEW pose_view AS
SELECT d.name AS demo, o.name AS object, p.frame, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz,
       p.score, CASE p.status WHEN 1 THEN 'observed' ELSE 'interpolated' END AS status
FROM poses p JOIN demos d ON d.id = p.demo_id JOIN objects o ON o.obj_id = p.obj_id;
)SQL");

constexpr auto kMigrateV1ToV2Text = Join(R"SQL(
-- Version 2: edit ids are never reused. Version 1 gave a new edit max(id) + 1,
-- so after an undo and a new edit (which drops the undone ones) the new edit
-- took the id of a dropped one, and an id quoted from `motive history` could
-- name another edit later. SQLite cannot add AUTOINCREMENT to a table: it is
-- rebuilt, its rows and ids kept (sqlite_sequence starts at their maximum).
CREATE TABLE edits_v2 (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,)SQL",
                                         kEditsColumnsAfterId, R"SQL(
INSERT INTO edits_v2(id, demo_id, kind, before, after, at, undone)
  SELECT id, demo_id, kind, before, after, at, undone FROM edits ORDER BY id;
DROP TABLE edits;
ALTER TABLE edits_v2 RENAME TO edits;
)SQL");

constexpr auto kMigrateV2ToV3Text = Join(R"SQL(
-- Version 3: real tracker output (issue 14).
-- Object symmetries as models_info.json declares them, in BOP units (mm):
-- {"symmetries_continuous": [{"axis": [x,y,z], "offset": [x,y,z]}],
--  "symmetries_discrete": [[16 numbers, row-major 4x4, mm]]}; '{}' for none.
ALTER TABLE objects ADD COLUMN symmetries TEXT NOT NULL DEFAULT '{}';

-- The track filter's parameters (JSON name -> value) the demo was imported
-- with; '{}' for demos imported before version 3 (no filter).
ALTER TABLE demos ADD COLUMN track_filter TEXT NOT NULL DEFAULT '{}';

-- 1 when the measured tracking noise could flip the decision, else 0; NULL
-- for decisions computed before version 3 (read as 0).
ALTER TABLE decisions ADD COLUMN uncertain INTEGER;

-- Observations the track filter rejected as gross errors: kept as data,
-- never used as poses. The frame's pose in `poses` stays missing or is
-- interpolated over.
CREATE TABLE rejected_poses (
  demo_id INTEGER NOT NULL REFERENCES demos(id) ON DELETE CASCADE,
  obj_id  INTEGER NOT NULL REFERENCES objects(obj_id),
  frame   INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,             -- metres, world, as reported
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  score  REAL NOT NULL,
  reason TEXT NOT NULL,
  PRIMARY KEY (demo_id, obj_id, frame)
) WITHOUT ROWID;

DROP VIEW pose_view;
CREATE VIEW pose_view AS
SELECT d.name AS demo, o.name AS object, p.frame, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz,
       p.score, CASE p.status WHEN 1 THEN 'observed' ELSE 'interpolated' END AS status, NULL AS reason
FROM poses p JOIN demos d ON d.id = p.demo_id JOIN objects o ON o.obj_id = p.obj_id
UNION ALL
SELECT d.name AS demo, o.name AS object, r.frame, r.x, r.y, r.z, r.qw, r.qx, r.qy, r.qz,
       r.score, 'rejected' AS status, r.reason AS reason
FROM rejected_poses r JOIN demos d ON d.id = r.demo_id JOIN objects o ON o.obj_id = r.obj_id;

-- expected_poses counts only the objects in the demo's scene: those with an
-- observed or a rejected pose (FORMATS.md: absent objects are not missing).
DROP VIEW demo_view;
)SQL",
                                         kDemoViewHead, R"SQL(
       (SELECT COUNT(*) FROM rejected_poses r WHERE r.demo_id = d.id) AS rejected_poses,
       d.num_frames * (SELECT COUNT(*) FROM
          (SELECT obj_id FROM poses p WHERE p.demo_id = d.id AND p.status = 1
           UNION SELECT obj_id FROM rejected_poses r WHERE r.demo_id = d.id)) AS expected_poses,)SQL",
                                         kDemoViewTail,
                                         R"SQL(

DROP VIEW segment_view;
)SQL", kSegmentViewHead, R"SQL(,
       dec.uncertain AS uncertain)SQL",
                                         kSegmentViewFrom, R"SQL(
)SQL");

constexpr char kMigrateV3ToV4Text[] = R"SQL(
-- Version 4: poses corrected by hand (issue 19). 1 on a pose a person set
-- (`motive pose set`, status observed) or interpolated (`motive pose
-- interpolate`, status interpolated); 0 on the tracker's and the import's.
ALTER TABLE poses ADD COLUMN corrected INTEGER NOT NULL DEFAULT 0 CHECK (corrected IN (0, 1));

-- pose_view as in version 3 with `corrected` appended (0 for rejected rows).
DROP VIEW pose_view;
CREATE VIEW pose_view AS
SELECT d.name AS demo, o.name AS object, p.frame, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz,
       p.score, CASE p.status WHEN 1 THEN 'observed' ELSE 'interpolated' END AS status, NULL AS reason,
       p.corrected AS corrected
FROM poses p JOIN demos d ON d.id = p.demo_id JOIN objects o ON o.obj_id = p.obj_id
UNION ALL
SELECT d.name AS demo, o.name AS object, r.frame, r.x, r.y, r.z, r.qw, r.qx, r.qy, r.qz,
       r.score, 'rejected' AS status, r.reason AS reason, 0 AS corrected
FROM rejected_poses r JOIN demos d ON d.id = r.demo_id JOIN objects o ON o.obj_id = r.obj_id;
)SQL";

}  // namespace

const char* const kCreateV1 = kCreateV1Text.data();

const char* const kMigrateV1ToV2 = kMigrateV1ToV2Text.data();

const char* const kMigrateV2ToV3 = kMigrateV2ToV3Text.data();

const char* const kMigrateV3ToV4 = kMigrateV3ToV4Text;

const std::vector<const char*>& Migrations() {
  static const std::vector<const char*> steps = {kMigrateV1ToV2, kMigrateV2ToV3, kMigrateV3ToV4};
  return steps;
}

}  // namespace motive::schema
