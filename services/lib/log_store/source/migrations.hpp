#pragma once
// The log store's schema versions (PRAGMA user_version) and the steps between them, private to
// the log store. Every migration in schema.hpp runs in its own IMMEDIATE transaction, so two
// processes opening the same old file cannot both run one.
//
// Failures: kParseError (not an SQLite database, a database that is not a log store, a negative
// version), kInvalidArgument (a version newer than this build knows), kIoError (SQLite errors,
// a file system without WAL); each names the file.

#include <sqlite3.h>

#include <string>

#include "mwd/core/status.hpp"

namespace mwd::log_store::detail {

// Reads user_version; the first read of the file, so it is where "not a database" shows.
core::Result<int> read_version(sqlite3* db, const std::string& path);

core::Status check_known_version(int version, const std::string& path);

// A database without a version must be empty to become a log store: never migrate into
// someone else's tables.
core::Status check_unversioned_is_empty(sqlite3* db, const std::string& path);

// Runs every migration newer than the file's version, in order.
core::Status migrate(sqlite3* db, const std::string& path);

core::Status enable_wal(sqlite3* db, const std::string& path);

}  // namespace mwd::log_store::detail
