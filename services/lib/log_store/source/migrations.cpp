#include "migrations.hpp"

#include "attitude_rows.hpp"
#include "schema.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store::detail {

core::Result<int> read_version(sqlite3* db, const std::string& path) {
  auto version = query_int(db, "PRAGMA user_version", "reading the schema version");
  if (!version.ok()) {
    const int rc = sqlite3_errcode(db);
    if (rc == SQLITE_NOTADB) {
      return core::Status{core::StatusCode::kParseError,
                          path + " is not an SQLite database (" + sqlite3_errmsg(db) + ")"};
    }
    // SQLite checks the header's page count against the file's size: a copy cut short.
    if (rc == SQLITE_CORRUPT) {
      return core::Status{core::StatusCode::kParseError,
                          path + " is a damaged SQLite database (" + sqlite3_errmsg(db) +
                              "; cut short or overwritten?): move it aside, or restore a copy"};
    }
    return core::Status{version.status().code(), path + ": " + version.status().message()};
  }
  return static_cast<int>(*version);
}

core::Status check_known_version(int version, const std::string& path) {
  if (version > kLatestSchemaVersion) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        path + " has log store schema version " + std::to_string(version) +
                            ", newer than this build knows (" +
                            std::to_string(kLatestSchemaVersion) +
                            "); open it with a newer mwd release"};
  }
  if (version < 0) {
    return core::Status{core::StatusCode::kParseError,
                        path + " has an invalid schema version " + std::to_string(version)};
  }
  return {};
}

core::Status check_unversioned_is_empty(sqlite3* db, const std::string& path) {
  auto objects = query_int(db, "SELECT count(*) FROM sqlite_master WHERE name NOT LIKE 'sqlite_%'",
                           "reading schema");
  if (!objects.ok()) return objects.status();
  if (*objects != 0) {
    return core::Status{core::StatusCode::kParseError,
                        path + " is an SQLite database but not a log store (it has " +
                            std::to_string(*objects) + " schema objects and no schema version)"};
  }
  return {};
}

core::Status migrate(sqlite3* db, const std::string& path) {
  for (const Migration& migration : kMigrations) {
    // IMMEDIATE takes the write lock first, so the version read inside it is the one we
    // change: two processes opening the same old file cannot both run a migration.
    if (auto s = exec(db, "BEGIN IMMEDIATE", "starting migration"); !s.ok()) {
      return core::Status{s.code(), path + ": " + s.message()};
    }
    auto current = read_version(db, path);
    if (!current.ok()) {
      rollback_if_open(db);
      return current.status();
    }
    if (auto s = check_known_version(*current, path); !s.ok()) {
      rollback_if_open(db);
      return s;
    }
    if (*current >= migration.version) {
      rollback_if_open(db);
      continue;
    }
    const std::string set_version = "PRAGMA user_version = " + std::to_string(migration.version);
    core::Status s = exec(db, migration.sql, "migration");
    if (s.ok()) s = exec(db, set_version.c_str(), "setting the schema version");
    if (s.ok()) s = exec(db, "COMMIT", "committing the migration");
    if (!s.ok()) {
      rollback_if_open(db);
      return core::Status{s.code(), path + ": migration to schema version " +
                                        std::to_string(migration.version) + " (" +
                                        migration.description + ") failed, the file stays at " +
                                        "version " + std::to_string(*current) + ": " + s.message()};
    }
  }
  return {};
}

core::Status enable_wal(sqlite3* db, const std::string& path) {
  auto mode = prepare(db, "PRAGMA journal_mode=WAL");
  if (!mode.ok()) return core::Status{mode.status().code(), path + ": " + mode.status().message()};
  if (const int rc = sqlite3_step(mode->get()); rc != SQLITE_ROW) {
    return sqlite_error(db, rc, path + ": setting journal_mode=WAL");
  }
  const std::string journal = column_text(mode->get(), 0);
  if (journal != "wal") {
    return core::Status{
        core::StatusCode::kIoError,
        path + ": the file system does not support WAL (journal mode '" + journal + "')"};
  }
  return {};
}

}  // namespace mwd::log_store::detail
