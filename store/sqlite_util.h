// Thin RAII helpers over the SQLite C API, after COLMAP's database code:
// statements prepared once and reset by a guard, and one checking macro that
// turns any unexpected result code into a StoreError naming the call and
// SQLite's message. Only store/ includes this header.
#pragma once

#include "store/store_error.h"

#include <sqlite3.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace motive {

namespace sqlite {

[[noreturn]] void ThrowError(sqlite3* db, int code, const char* call, const char* file, int line);

/// Checks an SQLite return code; anything but OK, ROW or DONE throws.
#define MOTIVE_SQLITE_CALL(db, expr)                                               \
  do {                                                                             \
    const int motive_sqlite_rc_ = (expr);                                          \
    if (motive_sqlite_rc_ != SQLITE_OK && motive_sqlite_rc_ != SQLITE_ROW &&       \
        motive_sqlite_rc_ != SQLITE_DONE)                                          \
      ::motive::sqlite::ThrowError((db), motive_sqlite_rc_, #expr, __FILE__, __LINE__); \
  } while (false)

/// A prepared statement, prepared once and reused; Reset() before each use.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;

  /// Resets the statement and clears its bindings.
  Statement& Reset();
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<int64_t>(value)); }
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, const char* text) { return Bind(index, std::string_view(text)); }
  Statement& Bind(int index, const std::string& text) { return Bind(index, std::string_view(text)); }
  Statement& BindBlob(int index, const void* data, size_t bytes);
  Statement& BindNull(int index);

  /// Steps once; true while a row is available.
  bool Step();
  /// Steps to completion of a statement that returns no rows.
  void Run();

  int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;
  bool ColumnIsNull(int column) const;
  std::vector<uint8_t> ColumnBlob(int column) const;

  sqlite3_stmt* handle() const { return stmt_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

/// Runs one or more SQL statements that return no rows.
void Exec(sqlite3* db, std::string_view sql);

/// What kind of failure an SQLite result code is, with the operating
/// system's errno of the connection's last I/O failure (sqlite3_system_errno)
/// telling a full disk or a read-only file from other I/O errors.
StoreError::Kind KindOf(int code, int system_errno);

/// The words for a failure of `kind` on `file` (e.g. "F: the disk is full
/// (No space left on device)"), or "" for kOther, whose SQLite message says
/// more.
std::string DescribeFailure(StoreError::Kind kind, const std::string& file, int system_errno);

}  // namespace sqlite
}  // namespace motive
