#include "store/sqlite_util.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace motive::sqlite {

StoreError::Kind KindOf(int code, int system_errno) {
  using Kind = StoreError::Kind;
  const int primary = code & 0xff;
  const bool no_space = system_errno == ENOSPC || system_errno == EFBIG || system_errno == EDQUOT;
  const bool not_writable = system_errno == EROFS || system_errno == EACCES || system_errno == EPERM;
  if (primary == SQLITE_FULL) return Kind::kDiskFull;
  if (primary == SQLITE_IOERR && no_space) return Kind::kDiskFull;
  if (primary == SQLITE_READONLY) return Kind::kReadOnly;
  if ((primary == SQLITE_IOERR || primary == SQLITE_CANTOPEN) && not_writable) return Kind::kReadOnly;
  if (primary == SQLITE_IOERR) return Kind::kIo;
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) return Kind::kCorrupt;
  return Kind::kOther;
}

std::string DescribeFailure(StoreError::Kind kind, const std::string& file, int system_errno) {
  const std::string cause = system_errno != 0 ? std::string(" (") + std::strerror(system_errno) + ")" : "";
  switch (kind) {
    case StoreError::Kind::kDiskFull:
      return file + ": the disk is full" + (system_errno == EFBIG ? " (the file-size limit was reached)" : cause);
    case StoreError::Kind::kReadOnly:
      return file + ": cannot be written" + (cause.empty() ? " (read-only)" : cause);
    case StoreError::Kind::kIo:
      return file + ": the operating system failed to read or write it" + cause;
    case StoreError::Kind::kCorrupt:
      return file + ": the project file is damaged or not an SQLite database (restore it from a copy)";
    case StoreError::Kind::kOther:
      break;
  }
  return "";
}

namespace {

/// The connection's main file, as SQLite opened it ("" for none).
std::string FileOf(sqlite3* db) {
  const char* name = db != nullptr ? sqlite3_db_filename(db, "main") : nullptr;
  return name != nullptr ? name : "";
}

/// The errno behind a failed write. SQLite keeps the connection's last one
/// (sqlite3_system_errno), but a failure that surfaces in COMMIT through
/// sqlite3_exec can arrive without it; then the file system is asked: a
/// file at the process's file-size limit (EFBIG) or a file system with less
/// than 16 MiB left (ENOSPC).
int SystemErrnoOf(sqlite3* db, int code) {
  const int recorded = db != nullptr ? sqlite3_system_errno(db) : 0;
  const int primary = code & 0xff;
  if (recorded == ENOSPC || recorded == EFBIG || recorded == EDQUOT || recorded == EROFS || recorded == EACCES ||
      recorded == EPERM || (primary != SQLITE_IOERR && primary != SQLITE_FULL))
    return recorded;
  const std::string file = FileOf(db);
  if (file.empty()) return recorded;
  struct rlimit limit = {};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    for (const std::string& name : {file, file + "-wal", file + "-journal"}) {
      struct stat status = {};
      if (::stat(name.c_str(), &status) == 0 &&
          static_cast<uint64_t>(status.st_size) + (64u << 10) >= static_cast<uint64_t>(limit.rlim_cur))
        return EFBIG;
    }
  }
  std::string folder = file.substr(0, file.find_last_of('/') + 1);
  if (folder.empty()) folder = ".";
  struct statvfs space = {};
  if (::statvfs(folder.c_str(), &space) == 0) {
    const uint64_t blocks = ::geteuid() == 0 ? space.f_bfree : space.f_bavail;
    if (blocks * static_cast<uint64_t>(space.f_frsize) < (16u << 20)) return ENOSPC;
  }
  return recorded;
}

}  // namespace

void ThrowError(sqlite3* db, int code, const char* call, const char* file, int line) {
  const int system_errno = SystemErrnoOf(db, code);
  const StoreError::Kind kind = KindOf(code, system_errno);
  // A full disk or a read-only file is the user's to act on: say it in their
  // words, without the statement that happened to meet it.
  if (std::string words = DescribeFailure(kind, FileOf(db), system_errno); !words.empty())
    throw StoreError(words, kind, system_errno);
  std::string message = "SQLite error in ";
  message += call;
  message += ": ";
  message += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  message += " (code " + std::to_string(code) + ", " + file + ":" + std::to_string(line) + ")";
  throw StoreError(message, kind, system_errno);
}

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_prepare_v2(db_, sql_.c_str(), static_cast<int>(sql_.size()),
                                             &stmt_, nullptr));
}

Statement::~Statement() {
  if (stmt_ != nullptr) sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)), sql_(std::move(other.sql_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_ != nullptr) sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
    sql_ = std::move(other.sql_);
  }
  return *this;
}

Statement& Statement::Reset() {
  sqlite3_reset(stmt_);  // returns the last step's error, already reported
  sqlite3_clear_bindings(stmt_);
  return *this;
}

Statement& Statement::Bind(int index, int64_t value) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, std::string_view text) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()),
                                            SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::BindBlob(int index, const void* data, size_t bytes) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_bind_blob(stmt_, index, bytes ? data : "", static_cast<int>(bytes),
                                            SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::BindNull(int index) {
  MOTIVE_SQLITE_CALL(db_, sqlite3_bind_null(stmt_, index));
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  ThrowError(db_, rc, sql_.c_str(), __FILE__, __LINE__);
}

void Statement::Run() {
  while (Step()) {
  }
}

int64_t Statement::ColumnInt(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::ColumnDouble(int column) const { return sqlite3_column_double(stmt_, column); }
bool Statement::ColumnIsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::string Statement::ColumnText(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::vector<uint8_t> Statement::ColumnBlob(int column) const {
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int bytes = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || bytes <= 0) return {};
  return std::vector<uint8_t>(data, data + bytes);
}

void Exec(sqlite3* db, std::string_view sql) {
  std::string owned(sql);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, owned.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    const int system_errno = SystemErrnoOf(db, rc);
    const StoreError::Kind kind = KindOf(rc, system_errno);
    std::string message = DescribeFailure(kind, FileOf(db), system_errno);
    if (message.empty()) {
      message = "SQLite error in exec: ";
      message += error != nullptr ? error : sqlite3_errstr(rc);
    }
    sqlite3_free(error);
    throw StoreError(message, kind, system_errno);
  }
}

}  // namespace motive::sqlite
