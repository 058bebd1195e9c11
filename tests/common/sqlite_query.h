// Reading a project file with SQLite itself, beside the store's own code.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>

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

}  // namespace motive::testing
