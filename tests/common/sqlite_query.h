// Reading a project file with SQLite itself, beside the store's own code.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <string>
#include <vector>

namespace motive::testing {

/// One column of one row of `sql` on the open connection `handle`, as text
/// ("NULL" for NULL, "<no row>" when there is none).
inline std::string QueryText(sqlite3* handle, const std::string& sql) {
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(handle, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sql;
  std::string out = "<no row>";
  if (sqlite3_step(statement) == SQLITE_ROW)
    out = sqlite3_column_type(statement, 0) == SQLITE_NULL
              ? "NULL"
              : reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
  sqlite3_finalize(statement);
  return out;
}

/// Everything a project file holds, as text: every table's rows in rowid
/// order, every value with its type (blobs in hex). Two files with equal
/// content give equal text whatever their pages, WAL or free lists; "a
/// failing command leaves the project as it was" compares this.
inline std::string ProjectContent(const std::string& path) {
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(handle);
    ADD_FAILURE() << "cannot open " << path;
    return "";
  }
  std::vector<std::string> tables;
  sqlite3_stmt* list = nullptr;
  sqlite3_prepare_v2(handle, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name", -1, &list, nullptr);
  while (sqlite3_step(list) == SQLITE_ROW) tables.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(list, 0)));
  sqlite3_finalize(list);
  std::string out;
  for (const auto& table : tables) {
    out += "table " + table + "\n";
    sqlite3_stmt* rows = nullptr;
    const std::string sql = "SELECT * FROM \"" + table + "\"" + (table.rfind("sqlite_", 0) == 0 ? "" : " ORDER BY rowid");
    if (sqlite3_prepare_v2(handle, sql.c_str(), -1, &rows, nullptr) != SQLITE_OK) {
      out += "<unreadable>\n";
      continue;
    }
    while (sqlite3_step(rows) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(rows); ++c) {
        const int type = sqlite3_column_type(rows, c);
        if (type == SQLITE_NULL) {
          out += "null";
        } else if (type == SQLITE_BLOB) {
          const auto* bytes = static_cast<const unsigned char*>(sqlite3_column_blob(rows, c));
          static const char* kHex = "0123456789abcdef";
          out += "x'";
          for (int i = 0; i < sqlite3_column_bytes(rows, c); ++i) {
            out += kHex[bytes[i] >> 4];
            out += kHex[bytes[i] & 15];
          }
          out += "'";
        } else {
          out += std::to_string(type) + ":" + reinterpret_cast<const char*>(sqlite3_column_text(rows, c));
        }
        out += '|';
      }
      out += '\n';
    }
    sqlite3_finalize(rows);
  }
  sqlite3_close(handle);
  return out;
}

}  // namespace motive::testing
