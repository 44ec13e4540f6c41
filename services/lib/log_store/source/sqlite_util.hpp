#pragma once
// Thin wrappers over the SQLite C API, private to the log store: owned statements, errors as
// Status values that carry SQLite's message and result code name.

#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::log_store::detail {

struct StatementDeleter {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

// "SQLITE_BUSY" for 5, the primary code's name for an extended one.
const char* result_code_name(int rc);

// "<what>: <sqlite message> (<SQLITE_CODE>)" as kIoError.
core::Status sqlite_error(sqlite3* db, int rc, const std::string& what);

// Runs statements without results (several, separated by semicolons).
core::Status exec(sqlite3* db, const char* sql, const std::string& what);

core::Result<Statement> prepare(sqlite3* db, const std::string& sql);

// The single integer a query such as PRAGMA user_version returns.
core::Result<std::int64_t> query_int(sqlite3* db, const char* sql, const std::string& what);

// Undefined (NaN) is NULL in the store and NaN again when read.
inline int bind_real(sqlite3_stmt* statement, int index, double value) {
  return std::isnan(value) ? sqlite3_bind_null(statement, index)
                           : sqlite3_bind_double(statement, index, value);
}
inline double column_real(sqlite3_stmt* statement, int column) {
  return sqlite3_column_type(statement, column) == SQLITE_NULL
             ? std::numeric_limits<double>::quiet_NaN()
             : sqlite3_column_double(statement, column);
}
inline int bind_text(sqlite3_stmt* statement, int index, const std::string& text) {
  return sqlite3_bind_text(statement, index, text.data(), static_cast<int>(text.size()),
                           SQLITE_TRANSIENT);
}
inline std::string column_text(sqlite3_stmt* statement, int column) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement, column));
  if (text == nullptr) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(statement, column)));
}

}  // namespace mwd::log_store::detail
