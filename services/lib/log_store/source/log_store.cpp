#include "mwd/log_store/log_store.hpp"

#include <sqlite3.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <system_error>
#include <utility>

#include "attitude_rows.hpp"
#include "migrations.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {
namespace {

using detail::check_known_version;
using detail::check_unversioned_is_empty;
using detail::enable_wal;
using detail::kAttitudeValueColumns;
using detail::migrate;
using detail::read_version;

struct Connection {
  sqlite3* db = nullptr;
  ~Connection() {
    if (db != nullptr) sqlite3_close_v2(db);
  }
  sqlite3* release() { return std::exchange(db, nullptr); }
};

core::Status open_failure(const std::string& path, int rc, sqlite3* db) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path file(path);
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::string hint;
  if (!fs::is_directory(dir, ec)) {
    hint = "; directory " + dir.string() + " does not exist";
  } else if (fs::is_directory(file, ec)) {
    hint = "; it is a directory";
  } else if (!fs::exists(file, ec)) {
    // access() answers for root too: a read-only file system is EROFS even to root.
    hint = ::access(dir.c_str(), W_OK) == 0
               ? "; is directory " + dir.string() + " writable?"
               : "; directory " + dir.string() + " is not writable (" + std::strerror(errno) + ")";
  }
  const core::Status status = detail::sqlite_error(db, rc, "cannot open log store " + path);
  return core::Status{status.code(), status.message() + hint};
}

}  // namespace

bool file_system_full(const std::string& path) {
  const std::filesystem::path file(path);
  const std::string dir = file.has_parent_path() ? file.parent_path().string() : ".";
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return false;
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize < (64U << 10);
}

LogStore::LogStore(sqlite3* db, std::string path, bool read_only)
    : db_(db), path_(std::move(path)), read_only_(read_only) {}

LogStore::~LogStore() {
  sqlite3_finalize(insert_attitude_);
  sqlite3_close_v2(db_);
}

core::Result<std::unique_ptr<LogStore>> LogStore::open(const LogStoreConfig& config) {
  const std::string& path = config.path;
  if (path.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "log store path is empty"};
  }
  if (config.read_only) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      return core::Status{core::StatusCode::kIoError, "log store " + path + " does not exist"};
    }
  }
  Connection connection;
  const int flags =
      config.read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (const int rc = sqlite3_open_v2(path.c_str(), &connection.db, flags, nullptr);
      rc != SQLITE_OK) {
    return open_failure(path, rc, connection.db);
  }
  sqlite3_busy_timeout(connection.db, config.busy_timeout_ms);
  // SQLite quietly opens a file it may not write (a read-only file system, a file or directory
  // without write permission) read-only: every write would fail later, so say it now.
  if (!config.read_only && sqlite3_db_readonly(connection.db, "main") == 1) {
    const std::string dir = std::filesystem::path(path).has_parent_path()
                                ? std::filesystem::path(path).parent_path().string()
                                : std::string(".");
    std::string reason = "SQLite opened it read-only";
    if (::access(path.c_str(), W_OK) != 0) {
      reason = std::string("the file is not writable (") + std::strerror(errno) + ")";
    } else if (::access(dir.c_str(), W_OK) != 0) {
      reason = std::string("its directory is not writable (") + std::strerror(errno) + ")";
    }
    return core::Status{core::StatusCode::kIoError,
                        "log store " + path + " cannot be written: " + reason};
  }

  auto version = read_version(connection.db, path);
  if (!version.ok()) return version.status();
  if (auto s = check_known_version(*version, path); !s.ok()) return s;

  if (config.read_only) {
    if (*version == 0) {
      return core::Status{core::StatusCode::kParseError,
                          path + " is not a log store (no schema version)"};
    }
  } else {
    if (*version == 0) {
      if (auto s = check_unversioned_is_empty(connection.db, path); !s.ok()) return s;
    }
    // WAL: readers (mwd-log) never block the writer, and a crash loses at most the last
    // transactions; NORMAL is durable across application crashes and cheap per commit.
    if (auto s = enable_wal(connection.db, path); !s.ok()) return s;
    if (auto s = detail::exec(connection.db, "PRAGMA synchronous=NORMAL", path); !s.ok()) return s;
    if (auto s = migrate(connection.db, path); !s.ok()) return s;
  }

  std::unique_ptr<LogStore> store(new LogStore(connection.release(), path, config.read_only));
  if (!config.read_only) {
    const std::string sql = std::string(
                                "INSERT OR IGNORE INTO attitude (tool_id, sequence, t_sample_ns, "
                                "t_logged_ns, ") +
                            kAttitudeValueColumns +
                            ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
                            "?14, ?15, ?16, ?17, ?18)";
    auto statement = detail::prepare(store->db_, sql);
    if (!statement.ok()) return statement.status();
    store->insert_attitude_ = std::move(statement).value().release();
    if (auto s = store->load_gap_tracker(); !s.ok()) return s;
  }
  return core::Result<std::unique_ptr<LogStore>>(std::move(store));
}

core::Result<int> LogStore::schema_version() const {
  return read_version(db_, path_);
}

}  // namespace mwd::log_store
