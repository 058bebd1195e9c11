#include "store/sqlite_util.h"

#include <cstring>
#include <utility>

namespace motive::sqlite {

void ThrowError(sqlite3* db, int code, const char* call, const char* file, int line) {
  std::string message = "SQLite error in ";
  message += call;
  message += ": ";
  message += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  message += " (code " + std::to_string(code) + ", " + file + ":" + std::to_string(line) + ")";
  throw StoreError(message);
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
    std::string message = "SQLite error in exec: ";
    message += error != nullptr ? error : sqlite3_errstr(rc);
    sqlite3_free(error);
    throw StoreError(message);
  }
}

}  // namespace motive::sqlite
