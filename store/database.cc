#include "store/database.h"

#include "store/decision_json.h"
#include "store/schema.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <set>
#include <thread>
#include <unordered_map>

namespace motive {
namespace {

using nlohmann::json;
using sqlite::Statement;

double NumberOrNaN(const json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

template <typename T>
std::vector<uint8_t> ToBytes(const std::vector<T>& values) {
  std::vector<uint8_t> bytes(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

template <typename T>
std::vector<T> FromBytes(const std::vector<uint8_t>& bytes) {
  std::vector<T> values(bytes.size() / sizeof(T));
  if (!values.empty()) std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}

std::vector<double> IsometryToDoubles(const Eigen::Isometry3d& X) {
  std::vector<double> out;
  out.reserve(12);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(X.linear()(r, c));
  for (int i = 0; i < 3; ++i) out.push_back(X.translation()(i));
  return out;
}

Eigen::Isometry3d IsometryFromDoubles(const std::vector<double>& v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (v.size() < 12) return X;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = v[static_cast<size_t>(3 * r + c)];
  X.translation() = Eigen::Vector3d(v[9], v[10], v[11]);
  return X;
}

const char* OriginName(SegmentOrigin origin) {
  return origin == SegmentOrigin::kEdited ? "edited" : "automatic";
}

SegmentOrigin OriginFromName(const std::string& name) {
  return name == "edited" ? SegmentOrigin::kEdited : SegmentOrigin::kAutomatic;
}

Segment ReadSegmentRow(const Statement& s) {
  Segment segment;
  segment.id = s.ColumnInt(0);
  segment.obj_id = static_cast<int>(s.ColumnInt(1));
  segment.start_frame = static_cast<int>(s.ColumnInt(2));
  segment.end_frame = static_cast<int>(s.ColumnInt(3));
  segment.origin = OriginFromName(s.ColumnText(4));
  segment.revision = static_cast<int>(s.ColumnInt(5));
  return segment;
}

/// Every row `s` still has, each as `read` makes it.
template <class Read>
auto AllRows(Statement& s, const Read& read) {
  std::vector<std::decay_t<decltype(read(s))>> rows;
  while (s.Step()) rows.push_back(read(s));
  return rows;
}

/// Binds a pose to parameters 4 to 10 of a poses or rejected_poses insert: x, y, z (metres), then qw, qx, qy, qz.
Statement& BindPose(Statement& s, const Eigen::Isometry3d& X_WO) {
  const Eigen::Quaterniond q(X_WO.linear());
  const Eigen::Vector3d& t = X_WO.translation();
  return s.Bind(4, t.x()).Bind(5, t.y()).Bind(6, t.z()).Bind(7, q.w()).Bind(8, q.x()).Bind(9, q.y()).Bind(10, q.z());
}

/// The pose in columns 2 to 8 of a poses or rejected_poses row (x, y, z, qw, qx, qy, qz), the quaternion
/// normalized.
Eigen::Isometry3d ReadPoseColumns(const Statement& s) {
  Eigen::Quaterniond q(s.ColumnDouble(5), s.ColumnDouble(6), s.ColumnDouble(7), s.ColumnDouble(8));
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = q.normalized().toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(s.ColumnDouble(2), s.ColumnDouble(3), s.ColumnDouble(4));
  return X_WO;
}

int64_t QueryInt(sqlite3* db, const char* sql) {
  Statement s(db, sql);
  return s.Step() ? s.ColumnInt(0) : 0;
}

std::vector<std::string> AtomsFromJson(const std::string& text) {
  std::vector<std::string> atoms;
  if (text.empty()) return atoms;
  for (const auto& a : json::parse(text)) atoms.push_back(a.get<std::string>());
  return atoms;
}

}  // namespace

std::string SymmetriesToJson(const ObjectSymmetries& symmetries) {
  json out = json::object();
  if (!symmetries.continuous.empty()) {
    json list = json::array();
    for (const auto& c : symmetries.continuous) {
      const Eigen::Vector3d offset_mm = c.offset * 1e3;
      list.push_back({{"axis", {c.axis.x(), c.axis.y(), c.axis.z()}},
                      {"offset", {offset_mm.x(), offset_mm.y(), offset_mm.z()}}});
    }
    out["symmetries_continuous"] = std::move(list);
  }
  if (!symmetries.discrete.empty()) {
    json list = json::array();
    for (const auto& S : symmetries.discrete) {
      json numbers = json::array();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) numbers.push_back(S.linear()(r, c));
        numbers.push_back(S.translation()(r) * 1e3);
      }
      for (double v : {0.0, 0.0, 0.0, 1.0}) numbers.push_back(v);
      list.push_back(std::move(numbers));
    }
    out["symmetries_discrete"] = std::move(list);
  }
  return out.dump();
}

ObjectSymmetries SymmetriesFromJson(const std::string& text) {
  ObjectSymmetries symmetries;
  if (text.empty()) return symmetries;
  const auto fail = [&](const std::string& what) -> void {
    throw StoreError("objects.symmetries: " + what + " in " + text.substr(0, 200));
  };
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    fail(std::string("JSON does not parse (") + e.what() + ")");
  }
  if (!root.is_object()) fail("expected a JSON object");
  auto numbers = [&](const json& value, size_t n, const std::string& what) {
    if (!value.is_array() || value.size() != n) fail(what + " is not " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& v : value) {
      if (!v.is_number()) fail(what + " is not " + std::to_string(n) + " numbers");
      out.push_back(v.get<double>());
    }
    return out;
  };
  if (const auto it = root.find("symmetries_continuous"); it != root.end()) {
    if (!it->is_array()) fail("symmetries_continuous is not an array");
    for (const auto& entry : *it) {
      if (!entry.is_object() || !entry.contains("axis")) fail("a continuous symmetry has no axis");
      const auto axis = numbers(entry.at("axis"), 3, "axis");
      ContinuousSymmetry c;
      c.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      if (!(c.axis.norm() > 0) || !c.axis.allFinite()) fail("axis is zero");
      c.axis.normalize();
      if (entry.contains("offset")) {
        const auto offset = numbers(entry.at("offset"), 3, "offset");
        c.offset = Eigen::Vector3d(offset[0], offset[1], offset[2]) * 1e-3;
      }
      symmetries.continuous.push_back(c);
    }
  }
  if (const auto it = root.find("symmetries_discrete"); it != root.end()) {
    if (!it->is_array()) fail("symmetries_discrete is not an array");
    for (const auto& entry : *it) {
      const auto m = numbers(entry, 16, "a discrete symmetry");
      Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) S.linear()(r, c) = m[static_cast<size_t>(4 * r + c)];
        S.translation()(r) = m[static_cast<size_t>(4 * r + 3)] * 1e-3;
      }
      symmetries.discrete.push_back(S);
    }
  }
  return symmetries;
}

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

// ---------------------------------------------------------------- Transaction

ScopedTransaction::ScopedTransaction(Database& db, const char* begin) : db_(&db) {
  // A prepared statement that was not stepped to its end keeps the read
  // snapshot it started in. In WAL mode, a write transaction over a snapshot
  // that another process has since committed past fails at once with
  // SQLITE_BUSY_SNAPSHOT ("database is locked"), without waiting for the
  // busy timeout: release every snapshot first, so BEGIN IMMEDIATE waits.
  // A read snapshot would likewise hold an older snapshot of its own.
  db_->ResetStatements();
  sqlite::Exec(db_->db_, begin);
}

void ScopedTransaction::ResetStatements() { db_->ResetStatements(); }

void ScopedTransaction::ExecCommit() { sqlite::Exec(db_->db_, "COMMIT"); }

void ScopedTransaction::RollbackQuietly() { sqlite3_exec(db_->db_, "ROLLBACK", nullptr, nullptr, nullptr); }

Transaction::Transaction(Database& db) : ScopedTransaction(db, "BEGIN IMMEDIATE") {}

Transaction::~Transaction() {
  if (open_) RollbackQuietly();
}

void Transaction::Commit() {
  ExecCommit();
  open_ = false;
}

ReadSnapshot::ReadSnapshot(Database& db) : ScopedTransaction(db, "BEGIN DEFERRED") {}

ReadSnapshot::~ReadSnapshot() {
  if (!open_) return;
  ResetStatements();
  RollbackQuietly();
}

void ReadSnapshot::End() {
  if (!open_) return;
  // An unfinished statement would keep the snapshot alive after the end.
  ResetStatements();
  open_ = false;
  ExecCommit();
}

void Database::ResetStatements() {
  for (auto& entry : statements_) entry.second.Reset();
}

// ------------------------------------------------------------------- Opening

Database::Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}

Database::~Database() {
  statements_.clear();
  if (db_ != nullptr) sqlite3_close_v2(db_);
}

namespace {

/// Runs `sql`, trying again for up to `budget` while another connection
/// holds a lock SQLite will not wait for: where waiting could deadlock it
/// answers SQLITE_BUSY at once without calling the busy handler, e.g. when
/// a new file is switched to WAL while another process creates its schema
/// (two imports into a new file at once).
void ExecRetryingBusy(sqlite3* db, const char* sql, std::chrono::milliseconds budget) {
  const auto deadline = std::chrono::steady_clock::now() + budget;
  while ((sqlite3_exec(db, sql, nullptr, nullptr, nullptr) & 0xff) == SQLITE_BUSY &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // Once more, reporting what stands in the way (or doing nothing: the mode is set).
  sqlite::Exec(db, sql);
}

}  // namespace

namespace {

namespace fs = std::filesystem;

/// The folder a path names a file in ("." for a bare name).
std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/// errno of access(path, how), or 0 when allowed.
int AccessError(const std::string& path, int how) { return ::access(path.c_str(), how) == 0 ? 0 : errno; }

std::string Reason(int error) { return std::string(" (") + std::strerror(error) + ")"; }

/// Refuses, before any work, a project file that a writing command could
/// not write: the file itself, or the folder SQLite keeps F-wal and F-shm in.
void CheckWritable(const std::string& path, bool exists) {
  const std::string folder = FolderOf(path);
  if (exists) {
    if (const int error = AccessError(path, W_OK); error != 0)
      throw StoreError(path + ": the project file is read-only" + Reason(error) +
                           ": this command writes to it (make it writable, or work on a copy)",
                       StoreError::Kind::kReadOnly);
  } else {
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
      throw StoreError(path + ": cannot create the project file: folder " + folder + " does not exist");
  }
  if (const int error = AccessError(folder, W_OK | X_OK); error != 0) {
    if (!exists)
      throw StoreError(path + ": cannot create the project file: folder " + folder + " is not writable" + Reason(error),
                       StoreError::Kind::kReadOnly);
    // With both beside it and writable, SQLite needs nothing new in the folder.
    const bool journals_writable = AccessError(path + "-wal", W_OK) == 0 && AccessError(path + "-shm", W_OK) == 0;
    if (!journals_writable)
      throw StoreError(path + ": folder " + folder + " is not writable" + Reason(error) +
                           ", and SQLite writes its journal (" + fs::path(path).filename().string() +
                           "-wal, -shm) beside the project file: make the folder writable, or work on a copy",
                       StoreError::Kind::kReadOnly);
  }
}

/// `path` as an SQLite URI (file:...), percent-encoding what a URI reserves.
std::string FileUri(const std::string& path) {
  std::string uri = "file:";
  for (const unsigned char c : fs::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) {
      static const char* kHex = "0123456789ABCDEF";
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 15];
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri;
}

}  // namespace

std::unique_ptr<Database> Database::Open(const std::string& path, Mode mode) {
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (!exists && mode != Mode::kCreate)
    throw StoreError(path + ": no such project file (run `motive import` first)");
  if (exists && fs::is_directory(path, ec)) throw StoreError(path + ": is a directory, not a project file");
  if (exists)
    if (const int error = AccessError(path, R_OK); error != 0)
      throw StoreError(path + ": cannot read the project file" + Reason(error), StoreError::Kind::kReadOnly);
  if (mode != Mode::kReadOnly) CheckWritable(path, exists);

  int flags = SQLITE_OPEN_NOMUTEX;
  flags |= mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == Mode::kCreate) flags |= SQLITE_OPEN_CREATE;
  std::string name = path;
  // A reader of a file in a folder nobody can write, without a journal
  // beside it: SQLite could not make the shared-memory file a WAL reader
  // needs, and nobody can write the file meanwhile (a writer would need that
  // folder too), so it is read as immutable.
  if (mode == Mode::kReadOnly && AccessError(FolderOf(path), W_OK | X_OK) != 0 && !fs::exists(path + "-wal", ec) &&
      !fs::exists(path + "-shm", ec)) {
    name = FileUri(path) + "?immutable=1";
    flags |= SQLITE_OPEN_URI;
  }
  sqlite3* handle = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &handle, flags, nullptr);
  if (rc != SQLITE_OK) {
    const int system_errno = handle != nullptr ? sqlite3_system_errno(handle) : 0;
    std::string message = sqlite::DescribeFailure(sqlite::KindOf(rc, system_errno), path, system_errno);
    if (message.empty())
      message = path + ": cannot open: " + (handle ? sqlite3_errmsg(handle) : sqlite3_errstr(rc)) +
                (system_errno != 0 ? Reason(system_errno) : "");
    if (handle) sqlite3_close_v2(handle);
    throw StoreError(message, sqlite::KindOf(rc, system_errno));
  }
  std::unique_ptr<Database> db(new Database(handle, path));
  db->created_file_ = !exists;
  try {
    db->Configure(mode);
  } catch (...) {
    db->DiscardIfNewAndEmpty();
    throw;
  }
  return db;
}

bool Database::DiscardIfNewAndEmpty() noexcept {
  if (!created_file_ || db_ == nullptr) return false;
  try {
    // Nothing but the schema: no table other than meta has a row.
    std::vector<std::string> tables;
    {
      Statement list(db_, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
      while (list.Step()) tables.push_back(list.ColumnText(0));
    }
    for (const auto& table : tables) {
      if (table == "meta") continue;
      std::string quoted = "\"";
      for (const char c : table) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      Statement any(db_, "SELECT EXISTS(SELECT 1 FROM " + quoted + "\")");
      if (any.Step() && any.ColumnInt(0) != 0) return false;
    }
  } catch (...) {
    return false;
  }
  // Every connection to a WAL file holds a shared lock on the DMS byte of
  // F-shm (SQLite's os_unix.c, UNIX_SHM_DMS = 128) for as long as it is
  // open; a conflicting lock of another process means someone else has the
  // new file open (two imports into a new file at once) and it stays.
  const std::string shm = path_ + "-shm";
  const int fd = ::open(shm.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    struct flock probe = {};
    probe.l_type = F_WRLCK;
    probe.l_whence = SEEK_SET;
    probe.l_start = 128;
    probe.l_len = 1;
    const bool other = ::fcntl(fd, F_GETLK, &probe) != 0 || probe.l_type != F_UNLCK;
    ::close(fd);
    if (other) return false;
  }
  statements_.clear();
  sqlite3_close_v2(db_);
  db_ = nullptr;
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path_ + suffix, ignored);
  return true;
}

void Database::Configure(Mode mode) {
  sqlite3_busy_timeout(db_, 10000);
  sqlite3_extended_result_codes(db_, 1);
  // Read the header before changing anything: a file we refuse must be left
  // byte-identical (journal_mode=WAL would rewrite its header).
  int64_t application_id = 0;
  int64_t user_version = 0;
  int64_t num_tables = 0;
  try {
    // One statement, so one read: a schema another process creates meanwhile
    // (two imports into a new file at once) is seen whole or not at all.
    Statement header(db_,
                     "SELECT (SELECT application_id FROM pragma_application_id), "
                     "(SELECT user_version FROM pragma_user_version), (SELECT COUNT(*) FROM sqlite_master)");
    if (header.Step()) {
      application_id = header.ColumnInt(0);
      user_version = header.ColumnInt(1);
      num_tables = header.ColumnInt(2);
    }
  } catch (const StoreError& e) {
    // A file that cannot be read, or whose journal cannot be made, says so.
    if (e.kind() == StoreError::Kind::kReadOnly || e.kind() == StoreError::Kind::kIo ||
        e.kind() == StoreError::Kind::kDiskFull)
      throw;
    if (e.kind() == StoreError::Kind::kCorrupt)
      throw StoreError(path_ + ": the project file is damaged or not an SQLite database (restore it from a copy)",
                       e.kind());
    throw StoreError(path_ + ": not a motive project file (" + e.what() + ")", e.kind());
  }
  const bool fresh = application_id == 0 && num_tables == 0;
  if (!fresh && application_id != kApplicationId)
    throw StoreError(path_ + ": not a motive project file (SQLite application_id " +
                     std::to_string(application_id) + ", expected " + std::to_string(kApplicationId) + ")");
  if (user_version > kSchemaVersion)
    throw StoreError(path_ + ": written by a newer motive (schema version " + std::to_string(user_version) +
                     "; this program reads up to version " + std::to_string(kSchemaVersion) + ")");
  // Only import makes a project of an empty file: any other command would
  // write a schema into a file it then fails on.
  if (fresh && mode != Mode::kCreate) throw StoreError(path_ + ": empty file, not a motive project file");

  sqlite::Exec(db_, "PRAGMA foreign_keys = ON");
  if (mode != Mode::kReadOnly) {
    ExecRetryingBusy(db_, "PRAGMA journal_mode = WAL", std::chrono::milliseconds(10000));
    sqlite::Exec(db_, "PRAGMA synchronous = NORMAL");
  }
  if (fresh) {
    CreateSchema();
  } else if (user_version < kSchemaVersion) {
    if (mode == Mode::kReadOnly)
      throw StoreError(path_ + ": schema version " + std::to_string(user_version) +
                       " needs migrating; open it for writing once");
    Migrate();
  }
}

void Database::CreateSchema() {
  Transaction tx(*this);
  // Another process may have created the schema since Configure looked at
  // the empty file (two imports into a new file at once): use theirs.
  if (QueryInt(db_, "SELECT COUNT(*) FROM sqlite_master") > 0) {
    const int64_t application_id = QueryInt(db_, "PRAGMA application_id");
    if (application_id != kApplicationId)
      throw StoreError(path_ + ": not a motive project file (SQLite application_id " +
                       std::to_string(application_id) + ", expected " + std::to_string(kApplicationId) + ")");
    tx.Commit();
    return;
  }
  sqlite::Exec(db_, schema::kCreateV1);
  for (const char* step : schema::Migrations()) sqlite::Exec(db_, step);
  sqlite::Exec(db_, "PRAGMA application_id = " + std::to_string(kApplicationId));
  sqlite::Exec(db_, "PRAGMA user_version = " + std::to_string(kSchemaVersion));
  Prepared("meta.put", "INSERT OR REPLACE INTO meta(key, value) VALUES (?1, ?2)")
      .Reset().Bind(1, "created_at").Bind(2, UtcNow()).Run();
  tx.Commit();
}

void Database::Migrate() {
  // Each step upgrades one version; all of them run in one transaction, so
  // a failure leaves the file at its old version. Another process may have
  // migrated the file since Configure read its version: read it again under
  // the write lock.
  Transaction tx(*this);
  const int64_t version_now = QueryInt(db_, "PRAGMA user_version");
  if (version_now >= kSchemaVersion) {
    tx.Commit();
    return;
  }
  const auto& steps = schema::Migrations();
  for (int64_t version = version_now; version < kSchemaVersion; ++version) {
    if (version < 1 || static_cast<size_t>(version - 1) >= steps.size())
      throw StoreError(path_ + ": no migration from schema version " + std::to_string(version));
    sqlite::Exec(db_, steps[static_cast<size_t>(version - 1)]);
  }
  sqlite::Exec(db_, "PRAGMA user_version = " + std::to_string(kSchemaVersion));
  tx.Commit();
}

int Database::SchemaVersion() { return static_cast<int>(QueryInt(db_, "PRAGMA user_version")); }

Statement& Database::Prepared(const char* key, std::string_view sql) {
  auto it = statements_.find(key);
  if (it == statements_.end()) it = statements_.emplace(key, Statement(db_, sql)).first;
  return it->second.Reset();
}

// -------------------------------------------------------------------- Domain

bool Database::HasDomain() { return QueryInt(db_, "SELECT COUNT(*) FROM domain") > 0; }

std::string Database::ReadDomainSha256() {
  auto& s = Prepared("domain.sha", "SELECT sha256 FROM domain WHERE id = 1");
  return s.Step() ? s.ColumnText(0) : std::string();
}

std::string Database::ReadDomainSourceJson() {
  auto& s = Prepared("domain.source", "SELECT source_json FROM domain WHERE id = 1");
  return s.Step() ? s.ColumnText(0) : std::string();
}

void Database::WriteDomain(const Domain& domain, const std::string& source_json, const std::string& sha256) {
  sqlite::Exec(db_, "DELETE FROM regions; DELETE FROM region_predicates; DELETE FROM domain;");
  Prepared("domain.insert",
           "INSERT INTO domain(id, name, table_min_x, table_min_y, table_max_x, table_max_y, cook_seconds, "
           "source_json, sha256) VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")
      .Bind(1, domain.name).Bind(2, domain.table_min.x()).Bind(3, domain.table_min.y())
      .Bind(4, domain.table_max.x()).Bind(5, domain.table_max.y()).Bind(6, domain.cook_seconds)
      .Bind(7, source_json).Bind(8, sha256).Run();
  int ordinal = 0;
  for (const auto& region : domain.regions) {
    json polygon = json::array();
    for (const auto& p : region.polygon) polygon.push_back({p.x(), p.y()});
    Prepared("region.insert", "INSERT INTO regions(name, ordinal, polygon) VALUES (?1, ?2, ?3)")
        .Bind(1, region.name).Bind(2, ordinal++).Bind(3, polygon.dump()).Run();
  }
  ordinal = 0;
  for (const auto& predicate : domain.region_predicates) {
    Prepared("predicate.insert", "INSERT INTO region_predicates(name, ordinal, regions) VALUES (?1, ?2, ?3)")
        .Bind(1, predicate.name).Bind(2, ordinal++).Bind(3, json(predicate.regions).dump()).Run();
  }
  for (const auto& object : domain.objects) {
    std::vector<double> vertices;
    for (const auto& v : object.mesh.vertices) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    std::vector<int32_t> triangles;
    for (const auto& t : object.mesh.triangles) triangles.insert(triangles.end(), {t.x(), t.y(), t.z()});
    const auto vertex_bytes = ToBytes(vertices);
    const auto triangle_bytes = ToBytes(triangles);
    Prepared("object.upsert",
             "INSERT INTO objects(obj_id, name, ingredient, container, mesh_file, size_x, size_y, size_z, "
             "diameter, mesh_vertices, mesh_triangles, symmetries) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
             "?10, ?11, ?12) "
             "ON CONFLICT(obj_id) DO UPDATE SET name = excluded.name, ingredient = excluded.ingredient, "
             "container = excluded.container, mesh_file = excluded.mesh_file, size_x = excluded.size_x, "
             "size_y = excluded.size_y, size_z = excluded.size_z, diameter = excluded.diameter, "
             "mesh_vertices = excluded.mesh_vertices, mesh_triangles = excluded.mesh_triangles, "
             "symmetries = excluded.symmetries")
        .Bind(1, object.obj_id).Bind(2, object.name).Bind(3, object.ingredient ? 1 : 0)
        .Bind(4, object.container ? 1 : 0).Bind(5, object.mesh_file).Bind(6, object.size.x())
        .Bind(7, object.size.y()).Bind(8, object.size.z()).Bind(9, object.diameter)
        .BindBlob(10, vertex_bytes.data(), vertex_bytes.size())
        .BindBlob(11, triangle_bytes.data(), triangle_bytes.size())
        .Bind(12, SymmetriesToJson(object.symmetries))
        .Run();
  }
}

Domain Database::ReadDomain() {
  Domain domain;
  auto& d = Prepared("domain.read",
                     "SELECT name, table_min_x, table_min_y, table_max_x, table_max_y, cook_seconds FROM domain "
                     "WHERE id = 1");
  if (!d.Step()) throw StoreError(path_ + ": no domain imported yet (run `motive import DATASET`)");
  domain.name = d.ColumnText(0);
  domain.table_min = Eigen::Vector2d(d.ColumnDouble(1), d.ColumnDouble(2));
  domain.table_max = Eigen::Vector2d(d.ColumnDouble(3), d.ColumnDouble(4));
  domain.cook_seconds = d.ColumnDouble(5);

  auto& r = Prepared("regions.read", "SELECT name, polygon FROM regions ORDER BY ordinal");
  while (r.Step()) {
    Region region;
    region.name = r.ColumnText(0);
    for (const auto& p : json::parse(r.ColumnText(1)))
      region.polygon.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    domain.regions.push_back(std::move(region));
  }
  auto& p = Prepared("predicates.read", "SELECT name, regions FROM region_predicates ORDER BY ordinal");
  while (p.Step()) {
    RegionPredicate predicate;
    predicate.name = p.ColumnText(0);
    predicate.regions = json::parse(p.ColumnText(1)).get<std::vector<std::string>>();
    domain.region_predicates.push_back(std::move(predicate));
  }
  auto& o = Prepared("objects.read",
                     "SELECT obj_id, name, ingredient, container, mesh_file, size_x, size_y, size_z, diameter, "
                     "mesh_vertices, mesh_triangles, symmetries FROM objects ORDER BY obj_id");
  while (o.Step()) {
    ObjectModel object;
    object.obj_id = static_cast<int>(o.ColumnInt(0));
    object.name = o.ColumnText(1);
    object.ingredient = o.ColumnInt(2) != 0;
    object.container = o.ColumnInt(3) != 0;
    object.mesh_file = o.ColumnText(4);
    object.size = Eigen::Vector3d(o.ColumnDouble(5), o.ColumnDouble(6), o.ColumnDouble(7));
    object.diameter = o.ColumnDouble(8);
    const auto vertices = FromBytes<double>(o.ColumnBlob(9));
    for (size_t i = 0; i + 2 < vertices.size(); i += 3)
      object.mesh.vertices.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
    const auto triangles = FromBytes<int32_t>(o.ColumnBlob(10));
    for (size_t i = 0; i + 2 < triangles.size(); i += 3)
      object.mesh.triangles.emplace_back(triangles[i], triangles[i + 1], triangles[i + 2]);
    object.symmetries = SymmetriesFromJson(o.ColumnText(11));
    domain.objects.push_back(std::move(object));
  }
  return domain;
}

// --------------------------------------------------------------------- Demos

namespace {
constexpr const char* kDemoColumns =
    "id, name, task, fps, num_frames, goal, blocking_object, video, width, height, source_sha256, pose_source, "
    "track_filter";

DemoRecord ReadDemoRow(const Statement& s) {
  DemoRecord demo;
  demo.id = s.ColumnInt(0);
  demo.info.id = s.ColumnText(1);
  demo.info.task = s.ColumnText(2);
  demo.info.fps = s.ColumnDouble(3);
  demo.info.num_frames = static_cast<int>(s.ColumnInt(4));
  demo.info.has_goal = !s.ColumnIsNull(5);
  demo.info.goal = AtomsFromJson(s.ColumnText(5));
  demo.info.blocking_object = s.ColumnText(6);
  demo.info.video = s.ColumnText(7);
  demo.width = static_cast<int>(s.ColumnInt(8));
  demo.height = static_cast<int>(s.ColumnInt(9));
  demo.source_sha256 = s.ColumnText(10);
  demo.pose_source = s.ColumnText(11);
  demo.track_filter_json = s.ColumnText(12);
  return demo;
}
}  // namespace

std::vector<DemoRecord> Database::ReadAllDemos() {
  auto& s = Prepared("demos.all", std::string("SELECT ") + kDemoColumns + " FROM demos ORDER BY name");
  return AllRows(s, ReadDemoRow);
}

std::optional<DemoRecord> Database::ReadDemo(const std::string& name) {
  auto& s = Prepared("demos.by_name", std::string("SELECT ") + kDemoColumns + " FROM demos WHERE name = ?1");
  s.Bind(1, name);
  if (!s.Step()) return std::nullopt;
  return ReadDemoRow(s);
}

std::optional<DemoRecord> Database::ReadDemoById(int64_t id) {
  auto& s = Prepared("demos.by_id", std::string("SELECT ") + kDemoColumns + " FROM demos WHERE id = ?1");
  s.Bind(1, id);
  if (!s.Step()) return std::nullopt;
  return ReadDemoRow(s);
}

int64_t Database::WriteDemo(const DemoRecord& demo) {
  auto& s = Prepared("demos.insert",
                     "INSERT INTO demos(name, task, fps, num_frames, goal, blocking_object, video, width, height, "
                     "source_sha256, pose_source, imported_at, track_filter) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
                     "?9, ?10, ?11, ?12, ?13)");
  s.Bind(1, demo.info.id).Bind(2, demo.info.task).Bind(3, demo.info.fps).Bind(4, demo.info.num_frames);
  if (demo.info.has_goal) {
    std::vector<std::string> goal = demo.info.goal;
    std::sort(goal.begin(), goal.end());
    s.Bind(5, json(goal).dump());
  } else {
    s.BindNull(5);
  }
  s.Bind(6, demo.info.blocking_object).Bind(7, demo.info.video).Bind(8, demo.width).Bind(9, demo.height)
      .Bind(10, demo.source_sha256).Bind(11, demo.pose_source).Bind(12, UtcNow())
      .Bind(13, demo.track_filter_json.empty() ? std::string("{}") : demo.track_filter_json);
  s.Run();
  return sqlite3_last_insert_rowid(db_);
}

void Database::DeleteDemo(int64_t demo_id) {
  Prepared("demos.delete", "DELETE FROM demos WHERE id = ?1").Bind(1, demo_id).Run();
}

int64_t Database::NumDemos() { return QueryInt(db_, "SELECT COUNT(*) FROM demos"); }

void Database::WriteCamera(int64_t demo_id, const DemoCamera& camera) {
  Prepared("cameras.delete", "DELETE FROM cameras WHERE demo_id = ?1").Bind(1, demo_id).Run();
  for (size_t frame = 0; frame < camera.frames.size(); ++frame) {
    const auto& c = camera.frames[frame];
    const auto X = IsometryToDoubles(c.X_CW);
    const auto bytes = ToBytes(X);
    Prepared("cameras.insert",
             "INSERT INTO cameras(demo_id, frame, fx, fy, cx, cy, skew, X_CW) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")
        .Bind(1, demo_id).Bind(2, static_cast<int64_t>(frame)).Bind(3, c.K(0, 0)).Bind(4, c.K(1, 1))
        .Bind(5, c.K(0, 2)).Bind(6, c.K(1, 2)).Bind(7, c.K(0, 1)).BindBlob(8, bytes.data(), bytes.size())
        .Run();
  }
}

DemoCamera Database::ReadCamera(int64_t demo_id) {
  DemoCamera camera;
  auto& s = Prepared("cameras.read",
                     "SELECT fx, fy, cx, cy, skew, X_CW FROM cameras WHERE demo_id = ?1 ORDER BY frame");
  s.Bind(1, demo_id);
  while (s.Step()) {
    CameraFrame c;
    c.K << s.ColumnDouble(0), s.ColumnDouble(4), s.ColumnDouble(2), 0, s.ColumnDouble(1), s.ColumnDouble(3), 0, 0, 1;
    c.X_CW = IsometryFromDoubles(FromBytes<double>(s.ColumnBlob(5)));
    camera.frames.push_back(c);
  }
  if (auto demo = ReadDemoById(demo_id)) {
    camera.width = demo->width;
    camera.height = demo->height;
  }
  return camera;
}

void Database::WriteVideo(int64_t demo_id, const VideoRecord& video) {
  Prepared("videos.upsert",
           "INSERT OR REPLACE INTO videos(demo_id, path, sha256, frame_count, fps, width, height, codec) "
           "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")
      .Bind(1, demo_id).Bind(2, video.path).Bind(3, video.sha256).Bind(4, video.frame_count)
      .Bind(5, video.fps).Bind(6, video.width).Bind(7, video.height).Bind(8, video.codec).Run();
}

std::optional<VideoRecord> Database::ReadVideo(int64_t demo_id) {
  auto& s = Prepared("videos.read",
                     "SELECT path, sha256, frame_count, fps, width, height, codec FROM videos WHERE demo_id = ?1");
  s.Bind(1, demo_id);
  if (!s.Step()) return std::nullopt;
  VideoRecord v;
  v.path = s.ColumnText(0);
  v.sha256 = s.ColumnText(1);
  v.frame_count = static_cast<int>(s.ColumnInt(2));
  v.fps = s.ColumnDouble(3);
  v.width = static_cast<int>(s.ColumnInt(4));
  v.height = static_cast<int>(s.ColumnInt(5));
  v.codec = s.ColumnText(6);
  return v;
}

// --------------------------------------------------------------------- Poses

void Database::WriteTracks(int64_t demo_id, const DemoTracks& tracks) {
  Prepared("poses.delete", "DELETE FROM poses WHERE demo_id = ?1").Bind(1, demo_id).Run();
  auto& s = Prepared("poses.insert",
                     "INSERT INTO poses(demo_id, obj_id, frame, x, y, z, qw, qx, qy, qz, score, status, corrected) "
                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
  for (const auto& track : tracks.tracks) {
    for (size_t frame = 0; frame < track.samples.size(); ++frame) {
      const auto& sample = track.samples[frame];
      if (!sample.known()) continue;
      BindPose(s.Reset().Bind(1, demo_id).Bind(2, track.obj_id).Bind(3, static_cast<int64_t>(frame)), sample.X_WO)
          .Bind(11, sample.score).Bind(12, static_cast<int>(sample.status)).Bind(13, sample.corrected ? 1 : 0);
      s.Run();
    }
  }
  Prepared("rejected.delete", "DELETE FROM rejected_poses WHERE demo_id = ?1").Bind(1, demo_id).Run();
  auto& r = Prepared("rejected.insert",
                     "INSERT INTO rejected_poses(demo_id, obj_id, frame, x, y, z, qw, qx, qy, qz, score, reason) "
                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
  for (const auto& track : tracks.tracks) {
    for (const auto& rejected : track.rejected) {
      BindPose(r.Reset().Bind(1, demo_id).Bind(2, track.obj_id).Bind(3, rejected.frame), rejected.X_WO)
          .Bind(11, rejected.score).Bind(12, rejected.reason);
      r.Run();
    }
  }
}

DemoTracks Database::ReadTracks(int64_t demo_id) {
  const auto demo = ReadDemoById(demo_id);
  if (!demo) throw StoreError(path_ + ": no demo with id " + std::to_string(demo_id));
  DemoTracks tracks;
  tracks.num_frames = demo->info.num_frames;
  tracks.fps = demo->info.fps;
  std::unordered_map<int, size_t> index;
  auto& o = Prepared("objects.ids", "SELECT obj_id FROM objects ORDER BY obj_id");
  while (o.Step()) {
    ObjectTrack track;
    track.obj_id = static_cast<int>(o.ColumnInt(0));
    track.samples.resize(static_cast<size_t>(tracks.num_frames));
    index[track.obj_id] = tracks.tracks.size();
    tracks.tracks.push_back(std::move(track));
  }
  // Steps `rows` over the demo's rows and calls take(row, track, frame) for each whose object (column 0) has a
  // track and whose frame (column 1) is in the demo; the others are passed over.
  auto for_each_row = [&](Statement& rows, auto&& take) {
    rows.Bind(1, demo_id);
    while (rows.Step()) {
      const auto it = index.find(static_cast<int>(rows.ColumnInt(0)));
      const int64_t frame = rows.ColumnInt(1);
      if (it == index.end() || frame < 0 || frame >= tracks.num_frames) continue;
      take(rows, tracks.tracks[it->second], frame);
    }
  };
  for_each_row(Prepared("poses.read",
                        "SELECT obj_id, frame, x, y, z, qw, qx, qy, qz, score, status, corrected FROM poses "
                        "WHERE demo_id = ?1"),
               [](const Statement& row, ObjectTrack& track, int64_t frame) {
                 PoseSample& sample = track.samples[static_cast<size_t>(frame)];
                 sample.X_WO = ReadPoseColumns(row);
                 sample.score = row.ColumnDouble(9);
                 sample.status = static_cast<PoseStatus>(row.ColumnInt(10));
                 sample.corrected = row.ColumnInt(11) != 0;
               });
  for_each_row(Prepared("rejected.read",
                        "SELECT obj_id, frame, x, y, z, qw, qx, qy, qz, score, reason FROM rejected_poses "
                        "WHERE demo_id = ?1 ORDER BY obj_id, frame"),
               [](const Statement& row, ObjectTrack& track, int64_t frame) {
                 RejectedPose rejected;
                 rejected.frame = static_cast<int>(frame);
                 rejected.X_WO = ReadPoseColumns(row);
                 rejected.score = row.ColumnDouble(9);
                 rejected.reason = row.ColumnText(10);
                 track.rejected.push_back(std::move(rejected));
               });
  return tracks;
}

PoseCounts Database::CountPoses(int64_t demo_id) {
  PoseCounts counts;
  // An object is in the demo's scene when the tracker reported it at least
  // once (observed or rejected); the others are absent, not missing.
  auto& s = Prepared("poses.count",
                     "SELECT (SELECT num_frames FROM demos WHERE id = ?1), "
                     "(SELECT COUNT(*) FROM (SELECT obj_id FROM poses WHERE demo_id = ?1 AND status = 1 "
                     "UNION SELECT obj_id FROM rejected_poses WHERE demo_id = ?1)), "
                     "(SELECT COUNT(*) FROM poses WHERE demo_id = ?1 AND status = 1), "
                     "(SELECT COUNT(*) FROM poses WHERE demo_id = ?1 AND status = 2), "
                     "(SELECT COUNT(*) FROM rejected_poses WHERE demo_id = ?1)");
  s.Bind(1, demo_id);
  if (s.Step()) {
    counts.objects_present = s.ColumnInt(1);
    counts.expected = s.ColumnInt(0) * counts.objects_present;
    counts.observed = s.ColumnInt(2);
    counts.interpolated = s.ColumnInt(3);
    counts.rejected = s.ColumnInt(4);
  }
  return counts;
}

Database::ObservedPoseStats Database::ReadObservedPoseStats(int64_t demo_id) {
  ObservedPoseStats stats;
  auto& s = Prepared("poses.observed_stats",
                     "SELECT COUNT(DISTINCT frame), MIN(score), MAX(score) FROM poses WHERE demo_id = ?1 AND status = 1");
  s.Bind(1, demo_id);
  if (s.Step()) {
    stats.frames = s.ColumnInt(0);
    if (!s.ColumnIsNull(1)) stats.min_score = s.ColumnDouble(1);
    if (!s.ColumnIsNull(2)) stats.max_score = s.ColumnDouble(2);
  }
  return stats;
}

std::vector<int> Database::ReadPresentObjects(int64_t demo_id) {
  auto& s = Prepared("poses.present",
                     "SELECT obj_id FROM poses WHERE demo_id = ?1 AND status = 1 "
                     "UNION SELECT obj_id FROM rejected_poses WHERE demo_id = ?1 ORDER BY obj_id");
  s.Bind(1, demo_id);
  return AllRows(s, [](const Statement& row) { return static_cast<int>(row.ColumnInt(0)); });
}

int64_t Database::NumRejectedPoses() { return QueryInt(db_, "SELECT COUNT(*) FROM rejected_poses"); }

int64_t Database::NumPoses() { return QueryInt(db_, "SELECT COUNT(*) FROM poses"); }

std::vector<FramePoseRows> Database::ReadFramePoseRows(int64_t demo_id, int obj_id, int first, int last) {
  std::vector<FramePoseRows> rows;
  if (last < first) return rows;
  for (int frame = first; frame <= last; ++frame) rows.push_back({frame, std::nullopt, std::nullopt});
  const auto values = [](const Statement& row) {
    PoseRow r;
    r.x = row.ColumnDouble(1), r.y = row.ColumnDouble(2), r.z = row.ColumnDouble(3);
    r.qw = row.ColumnDouble(4), r.qx = row.ColumnDouble(5), r.qy = row.ColumnDouble(6), r.qz = row.ColumnDouble(7);
    r.score = row.ColumnDouble(8);
    return r;
  };
  auto& p = Prepared("poses.range",
                     "SELECT frame, x, y, z, qw, qx, qy, qz, score, status, corrected FROM poses "
                     "WHERE demo_id = ?1 AND obj_id = ?2 AND frame BETWEEN ?3 AND ?4");
  p.Bind(1, demo_id).Bind(2, obj_id).Bind(3, first).Bind(4, last);
  while (p.Step()) {
    PoseRow r = values(p);
    r.status = static_cast<int>(p.ColumnInt(9));
    r.corrected = p.ColumnInt(10) != 0;
    rows[static_cast<size_t>(p.ColumnInt(0) - first)].pose = r;
  }
  auto& q = Prepared("rejected.range",
                     "SELECT frame, x, y, z, qw, qx, qy, qz, score, reason FROM rejected_poses "
                     "WHERE demo_id = ?1 AND obj_id = ?2 AND frame BETWEEN ?3 AND ?4");
  q.Bind(1, demo_id).Bind(2, obj_id).Bind(3, first).Bind(4, last);
  while (q.Step()) {
    PoseRow r = values(q);
    r.status = 0;
    r.reason = q.ColumnText(9);
    rows[static_cast<size_t>(q.ColumnInt(0) - first)].rejected = r;
  }
  return rows;
}

void Database::WriteFramePoseRows(int64_t demo_id, int obj_id, const std::vector<FramePoseRows>& rows) {
  const auto bind_values = [](Statement& s, const PoseRow& r) -> Statement& {
    return s.Bind(4, r.x).Bind(5, r.y).Bind(6, r.z).Bind(7, r.qw).Bind(8, r.qx).Bind(9, r.qy).Bind(10, r.qz)
        .Bind(11, r.score);
  };
  for (const FramePoseRows& at : rows) {
    Prepared("poses.delete_frame", "DELETE FROM poses WHERE demo_id = ?1 AND obj_id = ?2 AND frame = ?3")
        .Bind(1, demo_id).Bind(2, obj_id).Bind(3, at.frame).Run();
    Prepared("rejected.delete_frame", "DELETE FROM rejected_poses WHERE demo_id = ?1 AND obj_id = ?2 AND frame = ?3")
        .Bind(1, demo_id).Bind(2, obj_id).Bind(3, at.frame).Run();
    if (at.pose) {
      auto& s = Prepared("poses.insert_row",
                         "INSERT INTO poses(demo_id, obj_id, frame, x, y, z, qw, qx, qy, qz, score, status, corrected) "
                         "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)");
      bind_values(s.Reset().Bind(1, demo_id).Bind(2, obj_id).Bind(3, at.frame), *at.pose)
          .Bind(12, at.pose->status).Bind(13, at.pose->corrected ? 1 : 0);
      s.Run();
    }
    if (at.rejected) {
      auto& r = Prepared("rejected.insert_row",
                         "INSERT INTO rejected_poses(demo_id, obj_id, frame, x, y, z, qw, qx, qy, qz, score, reason) "
                         "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
      bind_values(r.Reset().Bind(1, demo_id).Bind(2, obj_id).Bind(3, at.frame), *at.rejected)
          .Bind(12, at.rejected->reason);
      r.Run();
    }
  }
}

// ------------------------------------------------------------------ Segments

std::vector<Segment> Database::ReadSegments(int64_t demo_id) {
  auto& s = Prepared("segments.read",
                     "SELECT id, obj_id, start_frame, end_frame, origin, revision FROM segments WHERE demo_id = ?1 "
                     "ORDER BY start_frame, obj_id, id");
  s.Bind(1, demo_id);
  return AllRows(s, ReadSegmentRow);
}

std::optional<Segment> Database::ReadSegmentById(int64_t segment_id) {
  auto& s = Prepared("segments.by_id",
                     "SELECT id, obj_id, start_frame, end_frame, origin, revision FROM segments WHERE id = ?1");
  s.Bind(1, segment_id);
  if (!s.Step()) return std::nullopt;
  return ReadSegmentRow(s);
}

int64_t Database::InsertSegment(int64_t demo_id, const Segment& segment) {
  auto& s = Prepared("segments.insert",
                     "INSERT INTO segments(demo_id, obj_id, start_frame, end_frame, origin, revision) "
                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  s.Bind(1, demo_id).Bind(2, segment.obj_id).Bind(3, segment.start_frame).Bind(4, segment.end_frame)
      .Bind(5, OriginName(segment.origin)).Bind(6, std::max(1, segment.revision));
  if (segment.id != 0) {
    // Re-inserting a deleted segment (undo) keeps its id.
    Prepared("segments.insert_id",
             "INSERT INTO segments(id, demo_id, obj_id, start_frame, end_frame, origin, revision) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")
        .Bind(1, segment.id).Bind(2, demo_id).Bind(3, segment.obj_id).Bind(4, segment.start_frame)
        .Bind(5, segment.end_frame).Bind(6, OriginName(segment.origin)).Bind(7, std::max(1, segment.revision))
        .Run();
    return segment.id;
  }
  s.Run();
  return sqlite3_last_insert_rowid(db_);
}

void Database::UpdateSegment(const Segment& segment) {
  Prepared("segments.update",
           "UPDATE segments SET obj_id = ?2, start_frame = ?3, end_frame = ?4, origin = ?5, "
           "revision = revision + 1 WHERE id = ?1")
      .Bind(1, segment.id).Bind(2, segment.obj_id).Bind(3, segment.start_frame).Bind(4, segment.end_frame)
      .Bind(5, OriginName(segment.origin)).Run();
  if (sqlite3_changes(db_) != 1) throw StoreError("no segment with id " + std::to_string(segment.id));
}

void Database::DeleteSegment(int64_t segment_id) {
  Prepared("segments.delete", "DELETE FROM segments WHERE id = ?1").Bind(1, segment_id).Run();
}

void Database::ReplaceAutomaticSegments(int64_t demo_id, const std::vector<Segment>& segments) {
  Prepared("segments.delete_auto", "DELETE FROM segments WHERE demo_id = ?1 AND origin = 'automatic'")
      .Bind(1, demo_id).Run();
  for (Segment segment : segments) {
    segment.id = 0;
    segment.origin = SegmentOrigin::kAutomatic;
    InsertSegment(demo_id, segment);
  }
}

int64_t Database::DemoOfSegment(int64_t segment_id) {
  auto& s = Prepared("segments.demo", "SELECT demo_id FROM segments WHERE id = ?1");
  s.Bind(1, segment_id);
  if (!s.Step()) throw StoreError("no segment with id " + std::to_string(segment_id));
  return s.ColumnInt(0);
}

// -------------------------------------------------------------------- Labels

void Database::WriteLabel(const LabelRecord& label) {
  Prepared("labels.upsert",
           "INSERT OR REPLACE INTO labels(segment_id, judgement, note, updated_at) VALUES (?1, ?2, ?3, ?4)")
      .Bind(1, label.segment_id).Bind(2, label.judgement).Bind(3, label.note)
      .Bind(4, label.updated_at.empty() ? UtcNow() : label.updated_at).Run();
}

void Database::DeleteLabel(int64_t segment_id) {
  Prepared("labels.delete", "DELETE FROM labels WHERE segment_id = ?1").Bind(1, segment_id).Run();
}

std::optional<LabelRecord> Database::ReadLabel(int64_t segment_id) {
  auto& s = Prepared("labels.read", "SELECT segment_id, judgement, note, updated_at FROM labels WHERE segment_id = ?1");
  s.Bind(1, segment_id);
  if (!s.Step()) return std::nullopt;
  return LabelRecord{s.ColumnInt(0), s.ColumnText(1), s.ColumnText(2), s.ColumnText(3)};
}

std::vector<LabelRecord> Database::ReadLabels(int64_t demo_id) {
  auto& s = Prepared("labels.demo",
                     "SELECT l.segment_id, l.judgement, l.note, l.updated_at FROM labels l JOIN segments s ON "
                     "s.id = l.segment_id WHERE s.demo_id = ?1 ORDER BY s.start_frame, s.obj_id, s.id");
  s.Bind(1, demo_id);
  return AllRows(s, [](const Statement& row) {
    return LabelRecord{row.ColumnInt(0), row.ColumnText(1), row.ColumnText(2), row.ColumnText(3)};
  });
}

// ---------------------------------------------------------------------- Runs

namespace {
constexpr const char* kRunColumns =
    "id, method, params, seed, program_version, started_at, COALESCE(finished_at, ''), status, note";
RunRecord ReadRunRow(const Statement& s) {
  RunRecord run;
  run.id = s.ColumnInt(0);
  run.method = s.ColumnText(1);
  run.params_json = s.ColumnText(2);
  run.seed = static_cast<uint64_t>(s.ColumnInt(3));
  run.program_version = s.ColumnText(4);
  run.started_at = s.ColumnText(5);
  run.finished_at = s.ColumnText(6);
  run.status = s.ColumnText(7);
  run.note = s.ColumnText(8);
  return run;
}
}  // namespace

int64_t Database::WriteRun(const RunRecord& run) {
  Prepared("runs.insert",
           "INSERT INTO runs(method, params, seed, program_version, started_at, finished_at, status, note) "
           "VALUES (?1, ?2, ?3, ?4, ?5, NULLIF(?6, ''), ?7, ?8)")
      .Bind(1, run.method).Bind(2, run.params_json).Bind(3, static_cast<int64_t>(run.seed))
      .Bind(4, run.program_version).Bind(5, run.started_at.empty() ? UtcNow() : run.started_at)
      .Bind(6, run.finished_at).Bind(7, run.status).Bind(8, run.note).Run();
  return sqlite3_last_insert_rowid(db_);
}

void Database::UpdateRun(const RunRecord& run) {
  Prepared("runs.update",
           "UPDATE runs SET params = ?2, finished_at = NULLIF(?3, ''), status = ?4, note = ?5 WHERE id = ?1")
      .Bind(1, run.id).Bind(2, run.params_json).Bind(3, run.finished_at).Bind(4, run.status)
      .Bind(5, run.note).Run();
}

std::vector<RunRecord> Database::ReadRuns() {
  auto& s = Prepared("runs.all", std::string("SELECT ") + kRunColumns + " FROM runs ORDER BY id");
  return AllRows(s, ReadRunRow);
}

std::optional<RunRecord> Database::ReadRun(int64_t run_id) {
  auto& s = Prepared("runs.by_id", std::string("SELECT ") + kRunColumns + " FROM runs WHERE id = ?1");
  s.Bind(1, run_id);
  if (!s.Step()) return std::nullopt;
  return ReadRunRow(s);
}

std::optional<RunRecord> Database::ReadLatestRun(const std::string& method) {
  auto& s = Prepared("runs.latest", std::string("SELECT ") + kRunColumns +
                                        " FROM runs WHERE status = 'complete' AND (?1 = '' OR method = ?1) "
                                        "ORDER BY id DESC LIMIT 1");
  s.Bind(1, method);
  if (!s.Step()) return std::nullopt;
  return ReadRunRow(s);
}

std::optional<RunRecord> Database::ReadLatestRunCovering(int64_t demo_id, RunCoverage coverage,
                                                        const std::string& method) {
  // ?3: 0 a goal or a decision, 1 a decision, 2 a goal.
  auto& s = Prepared(
      "runs.latest_covering",
      std::string("SELECT ") + kRunColumns +
          " FROM runs WHERE status = 'complete' AND (?2 = '' OR method = ?2) AND ("
          "(?3 IN (0, 2) AND EXISTS (SELECT 1 FROM goals g WHERE g.run_id = runs.id AND (?1 = 0 OR g.demo_id = ?1)))"
          " OR (?3 IN (0, 1) AND EXISTS (SELECT 1 FROM decisions dec JOIN segments s ON s.id = dec.segment_id "
          "WHERE dec.run_id = runs.id AND (?1 = 0 OR s.demo_id = ?1)))) ORDER BY id DESC LIMIT 1");
  const int wanted = coverage == RunCoverage::kAny ? 0 : coverage == RunCoverage::kDecisions ? 1 : 2;
  s.Bind(1, demo_id).Bind(2, method).Bind(3, wanted);
  if (!s.Step()) return std::nullopt;
  return ReadRunRow(s);
}

std::vector<std::string> Database::ReadRunDemoNames(int64_t run_id) {
  auto& s = Prepared("runs.demo_names",
                     "SELECT d.name FROM demos d WHERE "
                     "EXISTS (SELECT 1 FROM goals g WHERE g.run_id = ?1 AND g.demo_id = d.id) OR "
                     "EXISTS (SELECT 1 FROM decisions dec JOIN segments s ON s.id = dec.segment_id "
                     "WHERE dec.run_id = ?1 AND s.demo_id = d.id) ORDER BY d.name");
  s.Bind(1, run_id);
  return AllRows(s, [](const Statement& row) { return row.ColumnText(0); });
}

int64_t Database::NumRuns() { return QueryInt(db_, "SELECT COUNT(*) FROM runs"); }

// ----------------------------------------------------------------- Decisions

void Database::WriteDecision(int64_t run_id, int64_t segment_id, int segment_revision,
                             const SegmentDecision& decision, const std::vector<int64_t>& segment_ids) {
  auto ids_of = [&](const std::vector<int>& indices) {
    json ids = json::array();
    for (int index : indices)
      if (index >= 0 && index < static_cast<int>(segment_ids.size())) ids.push_back(segment_ids[static_cast<size_t>(index)]);
    return ids;
  };
  json hypotheses = json::array();
  std::vector<double> paths;
  for (const auto& h : decision.hypotheses) {
    json hypothesis = HypothesisJson(h);
    hypothesis["path_from_start_points"] = h.path_from_start.size();
    hypothesis["path_from_end_points"] = h.path_from_end.size();
    hypotheses.push_back(std::move(hypothesis));
    for (const auto* path : {&h.path_from_start, &h.path_from_end})
      for (const auto& p : *path) paths.insert(paths.end(), {p.x(), p.y(), p.z()});
  }
  json evidence = {{"task_predicates", decision.task_predicates},
                         {"blocked", ids_of(decision.blocked)},
                         {"unblocks", ids_of(decision.unblocks)},
                         {"hypotheses", hypotheses},
                         {"intended", decision.intended},
                         {"reason", decision.reason},
                         {"uncertain", decision.uncertain},
                         {"uncertainty", decision.uncertainty},
                         {"unreliable", decision.unreliable}};
  if (decision.recognition) evidence["recognition"] = RecognitionJson(*decision.recognition);
  const auto path_bytes = ToBytes(paths);
  Prepared("decisions.upsert",
           "INSERT OR REPLACE INTO decisions(run_id, segment_id, segment_revision, decision, margin, "
           "observed_cost, evidence, paths, stale, computed_at, uncertain) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
           "0, ?9, ?10)")
      .Bind(1, run_id).Bind(2, segment_id).Bind(3, segment_revision).Bind(4, decision.decision)
      .Bind(5, decision.margin).Bind(6, decision.observed_cost).Bind(7, evidence.dump())
      .BindBlob(8, path_bytes.data(), path_bytes.size()).Bind(9, UtcNow()).Bind(10, decision.uncertain ? 1 : 0)
      .Run();
}

std::vector<StoredDecision> Database::ReadDecisions(int64_t run_id, int64_t demo_id) {
  const auto segments = ReadSegments(demo_id);
  std::unordered_map<int64_t, int> index_of;
  for (size_t i = 0; i < segments.size(); ++i) index_of[segments[i].id] = static_cast<int>(i);
  auto indices_of = [&](const json& ids) {
    std::vector<int> indices;
    for (const auto& id : ids) {
      const auto it = index_of.find(id.get<int64_t>());
      if (it != index_of.end()) indices.push_back(it->second);
    }
    return indices;
  };
  auto& s = Prepared("decisions.read",
                     "SELECT dec.segment_id, dec.segment_revision, dec.decision, dec.margin, dec.observed_cost, "
                     "dec.evidence, dec.paths, dec.stale, dec.uncertain FROM decisions dec JOIN segments s ON "
                     "s.id = dec.segment_id "
                     "WHERE dec.run_id = ?1 AND s.demo_id = ?2 ORDER BY s.start_frame, s.obj_id, s.id");
  s.Bind(1, run_id).Bind(2, demo_id);
  std::vector<StoredDecision> out;
  while (s.Step()) {
    StoredDecision stored;
    stored.run_id = run_id;
    stored.segment_id = s.ColumnInt(0);
    stored.segment_revision = static_cast<int>(s.ColumnInt(1));
    stored.stale = s.ColumnInt(7) != 0;
    SegmentDecision& d = stored.decision;
    d.segment_index = index_of.at(stored.segment_id);
    d.decision = s.ColumnText(2);
    d.margin = s.ColumnIsNull(3) ? std::numeric_limits<double>::quiet_NaN() : s.ColumnDouble(3);
    d.observed_cost = s.ColumnIsNull(4) ? std::numeric_limits<double>::quiet_NaN() : s.ColumnDouble(4);
    const json evidence = json::parse(s.ColumnText(5));
    d.task_predicates = evidence.at("task_predicates").get<std::vector<std::string>>();
    d.blocked = indices_of(evidence.at("blocked"));
    d.unblocks = indices_of(evidence.at("unblocks"));
    d.intended = evidence.at("intended").get<std::vector<std::string>>();
    d.reason = evidence.value("reason", "");
    // Decisions computed before schema version 3 have no uncertainty (NULL): not uncertain.
    d.uncertain = !s.ColumnIsNull(8) && s.ColumnInt(8) != 0;
    const auto uncertainty = evidence.find("uncertainty");
    d.uncertainty = uncertainty != evidence.end() && uncertainty->is_string() ? uncertainty->get<std::string>() : "";
    d.unreliable = evidence.value("unreliable", false);  // absent before planner failures were recorded
    const auto paths = FromBytes<double>(s.ColumnBlob(6));
    size_t cursor = 0;
    auto take = [&](size_t points) {
      Path3 path;
      for (size_t i = 0; i < points && cursor + 2 < paths.size() + 0; ++i, cursor += 3)
        path.emplace_back(paths[cursor], paths[cursor + 1], paths[cursor + 2]);
      return path;
    };
    for (const auto& h : evidence.at("hypotheses")) {
      Hypothesis hypothesis;
      hypothesis.kind = h.at("kind") == "motion" ? HypothesisKind::kMotion : HypothesisKind::kTask;
      hypothesis.atom = h.at("atom").is_string() ? h.at("atom").get<std::string>() : std::string();
      hypothesis.cost_from_start = NumberOrNaN(h.at("cost_from_start"));
      hypothesis.cost_from_end = NumberOrNaN(h.at("cost_from_end"));
      hypothesis.log_likelihood = NumberOrNaN(h.at("log_likelihood"));
      hypothesis.log_prior = NumberOrNaN(h.value("log_prior", json(0.0)));
      hypothesis.planner_status = h.value("planner_status", "");
      hypothesis.failed_queries = h.value("planner_failed_queries", 0);
      hypothesis.exact_cost_from_start = NumberOrNaN(h.value("exact_cost_from_start", json(nullptr)));
      hypothesis.path_from_start = take(h.value("path_from_start_points", size_t{0}));
      hypothesis.path_from_end = take(h.value("path_from_end_points", size_t{0}));
      d.hypotheses.push_back(std::move(hypothesis));
    }
    if (const auto recognition = evidence.find("recognition"); recognition != evidence.end()) {
      const Segment& segment = segments[static_cast<size_t>(d.segment_index)];
      d.recognition = RecognitionFromJson(*recognition, segment.start_frame, segment.end_frame);
    }
    out.push_back(std::move(stored));
  }
  return out;
}

void Database::DeleteDecisions(int64_t run_id, int64_t demo_id) {
  Prepared("decisions.delete_demo",
           "DELETE FROM decisions WHERE run_id = ?1 AND segment_id IN (SELECT id FROM segments WHERE demo_id = ?2)")
      .Bind(1, run_id).Bind(2, demo_id).Run();
}

void Database::WriteGoal(int64_t run_id, int64_t demo_id, const std::vector<std::string>& atoms) {
  std::vector<std::string> sorted = atoms;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  Prepared("goals.upsert", "INSERT OR REPLACE INTO goals(run_id, demo_id, atoms, stale) VALUES (?1, ?2, ?3, 0)")
      .Bind(1, run_id).Bind(2, demo_id).Bind(3, json(sorted).dump()).Run();
}

std::optional<StoredGoal> Database::ReadGoal(int64_t run_id, int64_t demo_id) {
  auto& s = Prepared("goals.read", "SELECT atoms, stale FROM goals WHERE run_id = ?1 AND demo_id = ?2");
  s.Bind(1, run_id).Bind(2, demo_id);
  if (!s.Step()) return std::nullopt;
  return StoredGoal{run_id, demo_id, AtomsFromJson(s.ColumnText(0)), s.ColumnInt(1) != 0};
}

void Database::MarkStale(int64_t demo_id, const std::vector<int64_t>& segment_ids) {
  for (int64_t id : segment_ids)
    Prepared("decisions.stale", "UPDATE decisions SET stale = 1 WHERE segment_id = ?1").Bind(1, id).Run();
  Prepared("goals.stale", "UPDATE goals SET stale = 1 WHERE demo_id = ?1").Bind(1, demo_id).Run();
}

std::string Database::ReadDemoFingerprint(int64_t demo_id, int64_t run_id) {
  auto& d = Prepared("fingerprint.demo",
                     "SELECT name, task, fps, num_frames, COALESCE(goal, 'null'), blocking_object, source_sha256, "
                     "pose_source, imported_at, track_filter FROM demos WHERE id = ?1");
  d.Bind(1, demo_id);
  if (!d.Step()) return std::string();
  // JSON keeps the fields apart whatever text they hold.
  json fingerprint = json::array();
  json row = json::array();
  for (int column = 0; column < 10; ++column)
    row.push_back(column == 2 ? json(d.ColumnDouble(column)) : json(d.ColumnText(column)));
  fingerprint.push_back(row);
  d.Reset();
  json segments = json::array();
  auto& s = Prepared("fingerprint.segments",
                     "SELECT id, obj_id, start_frame, end_frame, origin, revision FROM segments WHERE demo_id = ?1 "
                     "ORDER BY id");
  s.Bind(1, demo_id);
  while (s.Step())
    segments.push_back({s.ColumnInt(0), s.ColumnInt(1), s.ColumnInt(2), s.ColumnInt(3), s.ColumnText(4), s.ColumnInt(5)});
  fingerprint.push_back(segments);
  json pose_edits = json::array();
  auto& e = Prepared("fingerprint.pose_edits",
                     "SELECT id, undone FROM edits WHERE demo_id = ?1 AND kind LIKE 'pose.%' ORDER BY id");
  e.Bind(1, demo_id);
  while (e.Step()) pose_edits.push_back({e.ColumnInt(0), e.ColumnInt(1)});
  fingerprint.push_back(pose_edits);
  if (run_id > 0) {
    json decisions = json::array();
    auto& r = Prepared("fingerprint.decisions",
                       "SELECT segment_id, segment_revision, stale FROM decisions WHERE run_id = ?1 AND segment_id IN "
                       "(SELECT id FROM segments WHERE demo_id = ?2) ORDER BY segment_id");
    r.Bind(1, run_id).Bind(2, demo_id);
    while (r.Step()) decisions.push_back({r.ColumnInt(0), r.ColumnInt(1), r.ColumnInt(2)});
    fingerprint.push_back(decisions);
    auto& g = Prepared("fingerprint.goal", "SELECT stale FROM goals WHERE run_id = ?1 AND demo_id = ?2");
    g.Bind(1, run_id).Bind(2, demo_id);
    fingerprint.push_back(g.Step() ? json(g.ColumnInt(0)) : json(nullptr));
    g.Reset();
  }
  return fingerprint.dump();
}

// --------------------------------------------------------------------- Edits

int64_t Database::WriteEdit(const EditRecord& edit) {
  Prepared("edits.insert", "INSERT INTO edits(demo_id, kind, before, after, at, undone) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
      .Bind(1, edit.demo_id).Bind(2, edit.kind).Bind(3, edit.before_json).Bind(4, edit.after_json)
      .Bind(5, edit.at.empty() ? UtcNow() : edit.at).Bind(6, edit.undone ? 1 : 0).Run();
  return sqlite3_last_insert_rowid(db_);
}

std::vector<EditRecord> Database::ReadEdits(std::optional<int64_t> demo_id) {
  auto& s = Prepared("edits.read",
                     "SELECT id, demo_id, kind, before, after, at, undone FROM edits WHERE ?1 IS NULL OR demo_id = ?1 "
                     "ORDER BY id");
  if (demo_id) s.Bind(1, *demo_id);
  else s.BindNull(1);
  std::vector<EditRecord> edits;
  while (s.Step())
    edits.push_back({s.ColumnInt(0), s.ColumnInt(1), s.ColumnText(2), s.ColumnText(3), s.ColumnText(4),
                     s.ColumnText(5), s.ColumnInt(6) != 0});
  return edits;
}

void Database::SetEditUndone(int64_t edit_id, bool undone) {
  Prepared("edits.undone", "UPDATE edits SET undone = ?2 WHERE id = ?1").Bind(1, edit_id).Bind(2, undone ? 1 : 0).Run();
}

void Database::DeleteUndoneEdits() { sqlite::Exec(db_, "DELETE FROM edits WHERE undone = 1"); }

std::vector<std::string> Database::CheckIntegrity() {
  std::vector<std::string> problems;
  Statement integrity(db_, "PRAGMA integrity_check");
  while (integrity.Step()) {
    const std::string row = integrity.ColumnText(0);
    if (row != "ok") problems.push_back("integrity_check: " + row);
  }
  Statement foreign(db_, "PRAGMA foreign_key_check");
  while (foreign.Step())
    problems.push_back("foreign_key_check: table " + foreign.ColumnText(0) + " row " +
                       std::to_string(foreign.ColumnInt(1)) + " references missing " + foreign.ColumnText(2));
  return problems;
}

}  // namespace motive
