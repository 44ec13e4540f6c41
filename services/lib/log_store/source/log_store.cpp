#include "mwd/log_store/log_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>
#include <utility>

#include "schema.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {
namespace {

using detail::Statement;

// The attitude values shared by both tables, in bind and column order.
constexpr const char* kAttitudeValueColumns =
    "inclination_deg, azimuth_magnetic_deg, azimuth_true_deg, azimuth_grid_deg, toolface_deg, "
    "toolface_kind, gravity_toolface_deg, magnetic_toolface_deg, total_field_nT, "
    "total_gravity_g, dip_deg, qc, model";
constexpr int kAttitudeValueCount = 13;

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Binds the attitude values from parameter `first` on; the first failing rc, or SQLITE_OK.
int bind_attitude_values(sqlite3_stmt* s, int first, const transport::AttitudeMsg& a) {
  const int rcs[kAttitudeValueCount] = {
      detail::bind_real(s, first + 0, a.inclination_deg),
      detail::bind_real(s, first + 1, a.azimuth_magnetic_deg),
      detail::bind_real(s, first + 2, a.azimuth_true_deg),
      detail::bind_real(s, first + 3, a.azimuth_grid_deg),
      detail::bind_real(s, first + 4, a.toolface_deg),
      sqlite3_bind_int(s, first + 5, a.toolface_kind),
      detail::bind_real(s, first + 6, a.gravity_toolface_deg),
      detail::bind_real(s, first + 7, a.magnetic_toolface_deg),
      detail::bind_real(s, first + 8, a.total_field_nT),
      detail::bind_real(s, first + 9, a.total_gravity_g),
      detail::bind_real(s, first + 10, a.dip_deg),
      sqlite3_bind_int64(s, first + 11, static_cast<sqlite3_int64>(a.qc)),
      detail::bind_text(s, first + 12, a.model),
  };
  for (const int rc : rcs) {
    if (rc != SQLITE_OK) return rc;
  }
  return SQLITE_OK;
}

void read_attitude_values(sqlite3_stmt* s, int first, transport::AttitudeMsg& a) {
  a.inclination_deg = detail::column_real(s, first + 0);
  a.azimuth_magnetic_deg = detail::column_real(s, first + 1);
  a.azimuth_true_deg = detail::column_real(s, first + 2);
  a.azimuth_grid_deg = detail::column_real(s, first + 3);
  a.toolface_deg = detail::column_real(s, first + 4);
  a.toolface_kind = static_cast<std::uint8_t>(sqlite3_column_int(s, first + 5));
  a.gravity_toolface_deg = detail::column_real(s, first + 6);
  a.magnetic_toolface_deg = detail::column_real(s, first + 7);
  a.total_field_nT = detail::column_real(s, first + 8);
  a.total_gravity_g = detail::column_real(s, first + 9);
  a.dip_deg = detail::column_real(s, first + 10);
  a.qc = static_cast<std::uint32_t>(sqlite3_column_int64(s, first + 11));
  a.model = detail::column_text(s, first + 12);
}

void rollback_if_open(sqlite3* db) {
  if (sqlite3_get_autocommit(db) == 0) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
}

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
    hint = "; is directory " + dir.string() + " writable?";
  }
  const core::Status status = detail::sqlite_error(db, rc, "cannot open log store " + path);
  return core::Status{status.code(), status.message() + hint};
}

// Reads user_version; the first read of the file, so it is where "not a database" shows.
core::Result<int> read_version(sqlite3* db, const std::string& path) {
  auto version = detail::query_int(db, "PRAGMA user_version", "reading the schema version");
  if (!version.ok()) {
    const int rc = sqlite3_errcode(db);
    if (rc == SQLITE_NOTADB || rc == SQLITE_CORRUPT) {
      return core::Status{core::StatusCode::kParseError,
                          path + " is not an SQLite database (" + sqlite3_errmsg(db) + ")"};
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

// A database without a version must be empty to become a log store: never migrate into
// someone else's tables.
core::Status check_unversioned_is_empty(sqlite3* db, const std::string& path) {
  auto objects = detail::query_int(
      db, "SELECT count(*) FROM sqlite_master WHERE name NOT LIKE 'sqlite_%'", "reading schema");
  if (!objects.ok()) return objects.status();
  if (*objects != 0) {
    return core::Status{core::StatusCode::kParseError,
                        path + " is an SQLite database but not a log store (it has " +
                            std::to_string(*objects) + " schema objects and no schema version)"};
  }
  return {};
}

core::Status migrate(sqlite3* db, const std::string& path) {
  for (const detail::Migration& migration : detail::kMigrations) {
    // IMMEDIATE takes the write lock first, so the version read inside it is the one we
    // change: two processes opening the same old file cannot both run a migration.
    if (auto s = detail::exec(db, "BEGIN IMMEDIATE", "starting migration"); !s.ok()) {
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
    core::Status s = detail::exec(db, migration.sql, "migration");
    if (s.ok()) s = detail::exec(db, set_version.c_str(), "setting the schema version");
    if (s.ok()) s = detail::exec(db, "COMMIT", "committing the migration");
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
  auto mode = detail::prepare(db, "PRAGMA journal_mode=WAL");
  if (!mode.ok()) return core::Status{mode.status().code(), path + ": " + mode.status().message()};
  if (const int rc = sqlite3_step(mode->get()); rc != SQLITE_ROW) {
    return detail::sqlite_error(db, rc, path + ": setting journal_mode=WAL");
  }
  const std::string journal = detail::column_text(mode->get(), 0);
  if (journal != "wal") {
    return core::Status{
        core::StatusCode::kIoError,
        path + ": the file system does not support WAL (journal mode '" + journal + "')"};
  }
  return {};
}

std::string attitude_where(const LogStore::Query& query, const char* time_column) {
  std::string where = " WHERE 1";
  if (!query.tool_id.empty()) where += " AND tool_id = :tool";
  if (query.t_from_ns) where += std::string(" AND ") + time_column + " >= :from";
  if (query.t_to_ns) where += std::string(" AND ") + time_column + " < :to";
  return where;
}

int bind_query(sqlite3_stmt* s, const LogStore::Query& query) {
  int rc = SQLITE_OK;
  auto index = [s](const char* name) { return sqlite3_bind_parameter_index(s, name); };
  if (!query.tool_id.empty() && rc == SQLITE_OK) {
    rc = detail::bind_text(s, index(":tool"), query.tool_id);
  }
  if (query.t_from_ns && rc == SQLITE_OK)
    rc = sqlite3_bind_int64(s, index(":from"), *query.t_from_ns);
  if (query.t_to_ns && rc == SQLITE_OK) rc = sqlite3_bind_int64(s, index(":to"), *query.t_to_ns);
  if (query.limit && rc == SQLITE_OK) {
    const auto limit =
        *query.limit > static_cast<std::size_t>(std::numeric_limits<sqlite3_int64>::max())
            ? std::numeric_limits<sqlite3_int64>::max()
            : static_cast<sqlite3_int64>(*query.limit);
    rc = sqlite3_bind_int64(s, index(":limit"), limit);
  }
  return rc;
}

}  // namespace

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
                            "?14, ?15, ?16, ?17)";
    auto statement = detail::prepare(store->db_, sql);
    if (!statement.ok()) return statement.status();
    store->insert_attitude_ = std::move(statement).value().release();
  }
  return core::Result<std::unique_ptr<LogStore>>(std::move(store));
}

core::Status LogStore::append(const std::vector<transport::AttitudeMsg>& batch) {
  if (read_only_) {
    return core::Status{core::StatusCode::kInvalidArgument, path_ + " is open read-only"};
  }
  if (batch.empty()) return {};
  const std::string what = "writing " + std::to_string(batch.size()) + " attitudes to " + path_;
  if (auto s = detail::exec(db_, "BEGIN IMMEDIATE", what); !s.ok()) return s;
  const std::int64_t t_logged_ns = wall_clock_ns();
  sqlite3_stmt* s = insert_attitude_;
  for (const transport::AttitudeMsg& a : batch) {
    sqlite3_reset(s);
    int rc = detail::bind_text(s, 1, a.tool_id);
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(a.sequence));
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 3, a.t_sample_ns);
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 4, t_logged_ns);
    if (rc == SQLITE_OK) rc = bind_attitude_values(s, 5, a);
    if (rc == SQLITE_OK) rc = sqlite3_step(s);
    if (rc != SQLITE_DONE) {
      core::Status status = detail::sqlite_error(db_, rc, what);
      sqlite3_reset(s);
      rollback_if_open(db_);
      return status;
    }
  }
  sqlite3_reset(s);
  if (auto status = detail::exec(db_, "COMMIT", what); !status.ok()) {
    rollback_if_open(db_);
    return status;
  }
  return {};
}

core::Status LogStore::append_survey_station(const transport::SurveyStationMsg& station) {
  if (read_only_) {
    return core::Status{core::StatusCode::kInvalidArgument, path_ + " is open read-only"};
  }
  const std::string what = "writing a survey station to " + path_;
  const std::string sql =
      std::string(
          "INSERT OR IGNORE INTO survey_station (tool_id, t_first_ns, t_last_ns, t_logged_ns, "
          "sample_count, sequence, t_sample_ns, ") +
      kAttitudeValueColumns +
      ", inclination_spread_deg, azimuth_spread_deg, toolface_spread_deg, measured_depth_m, "
      "depth_source) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, "
      "?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25)";
  auto statement = detail::prepare(db_, sql);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const transport::AttitudeMsg& a = station.attitude;
  int rc = detail::bind_text(s, 1, station.tool_id);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 2, station.t_first_ns);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 3, station.t_last_ns);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 4, wall_clock_ns());
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 5, station.sample_count);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 6, static_cast<sqlite3_int64>(a.sequence));
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 7, a.t_sample_ns);
  if (rc == SQLITE_OK) rc = bind_attitude_values(s, 8, a);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 21, station.inclination_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 22, station.azimuth_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 23, station.toolface_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 24, station.measured_depth_m);
  if (rc == SQLITE_OK) {
    rc = detail::bind_text(s, 25, std::isfinite(station.measured_depth_m) ? "rig" : "none");
  }
  if (rc == SQLITE_OK) rc = sqlite3_step(s);
  if (rc != SQLITE_DONE) return detail::sqlite_error(db_, rc, what);
  return {};
}

core::Status LogStore::for_each(const Query& query,
                                const std::function<bool(const StoredAttitude&)>& visit) const {
  std::string sql = std::string("SELECT id, tool_id, sequence, t_sample_ns, t_logged_ns, ") +
                    kAttitudeValueColumns + " FROM attitude" +
                    attitude_where(query, "t_sample_ns") +
                    " ORDER BY tool_id, t_sample_ns, sequence, id";
  if (query.limit) sql += " LIMIT :limit";
  auto statement = detail::prepare(db_, sql);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "querying " + path_;
  if (const int rc = bind_query(s, query); rc != SQLITE_OK)
    return detail::sqlite_error(db_, rc, what);
  StoredAttitude row;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return {};
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    row.row_id = sqlite3_column_int64(s, 0);
    row.attitude.tool_id = detail::column_text(s, 1);
    row.attitude.sequence = static_cast<std::uint64_t>(sqlite3_column_int64(s, 2));
    row.attitude.t_sample_ns = sqlite3_column_int64(s, 3);
    row.t_logged_ns = sqlite3_column_int64(s, 4);
    read_attitude_values(s, 5, row.attitude);
    if (!visit(row)) return {};
  }
}

core::Result<std::vector<StoredAttitude>> LogStore::query(const Query& query) const {
  std::vector<StoredAttitude> rows;
  core::Status status = for_each(query, [&rows](const StoredAttitude& row) {
    rows.push_back(row);
    return true;
  });
  if (!status.ok()) return status;
  return rows;
}

core::Result<std::vector<StoredSurveyStation>> LogStore::query_survey_stations(
    const Query& query) const {
  std::vector<StoredSurveyStation> rows;
  auto version = schema_version();
  if (!version.ok()) return version.status();
  if (*version < 2) return rows;  // an old file opened read-only has no stations table yet
  // An old file opened read-only has no depth columns: read them as absent.
  const char* depth_columns = *version >= 4
                                  ? ", measured_depth_m, depth_source, excluded, exclude_reason"
                                  : ", NULL, 'none', 0, NULL";
  std::string sql = std::string(
                        "SELECT id, tool_id, t_first_ns, t_last_ns, t_logged_ns, sample_count, "
                        "sequence, t_sample_ns, ") +
                    kAttitudeValueColumns +
                    ", inclination_spread_deg, azimuth_spread_deg, toolface_spread_deg" +
                    depth_columns + " FROM survey_station" + attitude_where(query, "t_last_ns") +
                    " ORDER BY tool_id, t_last_ns, id";
  if (query.limit) sql += " LIMIT :limit";
  auto statement = detail::prepare(db_, sql);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "querying survey stations in " + path_;
  if (const int rc = bind_query(s, query); rc != SQLITE_OK)
    return detail::sqlite_error(db_, rc, what);
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return rows;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    StoredSurveyStation row;
    row.row_id = sqlite3_column_int64(s, 0);
    row.station.tool_id = detail::column_text(s, 1);
    row.station.t_first_ns = sqlite3_column_int64(s, 2);
    row.station.t_last_ns = sqlite3_column_int64(s, 3);
    row.t_logged_ns = sqlite3_column_int64(s, 4);
    row.station.sample_count = static_cast<std::uint32_t>(sqlite3_column_int64(s, 5));
    row.station.attitude.tool_id = row.station.tool_id;
    row.station.attitude.sequence = static_cast<std::uint64_t>(sqlite3_column_int64(s, 6));
    row.station.attitude.t_sample_ns = sqlite3_column_int64(s, 7);
    read_attitude_values(s, 8, row.station.attitude);
    row.station.inclination_spread_deg = detail::column_real(s, 21);
    row.station.azimuth_spread_deg = detail::column_real(s, 22);
    row.station.toolface_spread_deg = detail::column_real(s, 23);
    row.station.measured_depth_m = detail::column_real(s, 24);
    row.depth_source = detail::column_text(s, 25);
    row.excluded = sqlite3_column_int64(s, 26) != 0;
    row.exclude_reason = detail::column_text(s, 27);
    rows.push_back(std::move(row));
  }
}

namespace {

std::string depth_text(double depth) {
  if (!std::isfinite(depth)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.3f", depth);
  return text;
}

}  // namespace

core::Status LogStore::edit_survey_station(std::int64_t station_id, const std::string& what,
                                           const std::string& set_sql,
                                           const std::function<int(sqlite3_stmt*)>& bind_new,
                                           const std::string& new_value,
                                           const std::string& reason) {
  if (read_only_) {
    return core::Status{core::StatusCode::kInvalidArgument, path_ + " is open read-only"};
  }
  if (reason.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "a survey edit needs a reason (it is kept with the edit)"};
  }
  const std::string where = "editing survey station " + std::to_string(station_id) + " in " + path_;
  if (auto s = detail::exec(db_, "BEGIN IMMEDIATE", where); !s.ok()) return s;
  // The old value, for the trail; an unknown id stops here.
  auto old_statement =
      detail::prepare(db_, "SELECT excluded, measured_depth_m FROM survey_station WHERE id = ?1");
  if (!old_statement.ok()) {
    rollback_if_open(db_);
    return old_statement.status();
  }
  sqlite3_bind_int64(old_statement->get(), 1, station_id);
  int rc = sqlite3_step(old_statement->get());
  if (rc != SQLITE_ROW) {
    rollback_if_open(db_);
    if (rc == SQLITE_DONE) {
      return core::Status{core::StatusCode::kInvalidArgument,
                          path_ + ": no survey station " + std::to_string(station_id)};
    }
    return detail::sqlite_error(db_, rc, where);
  }
  const std::string old_value =
      what == "depth"
          ? depth_text(detail::column_real(old_statement->get(), 1))
          : (sqlite3_column_int64(old_statement->get(), 0) != 0 ? "excluded" : "included");
  auto update = detail::prepare(db_, "UPDATE survey_station SET " + set_sql + " WHERE id = ?1");
  if (!update.ok()) {
    rollback_if_open(db_);
    return update.status();
  }
  rc = sqlite3_bind_int64(update->get(), 1, station_id);
  if (rc == SQLITE_OK) rc = bind_new(update->get());
  if (rc == SQLITE_OK) rc = sqlite3_step(update->get());
  if (rc != SQLITE_DONE) {
    core::Status status = detail::sqlite_error(db_, rc, where);
    rollback_if_open(db_);
    return status;
  }
  auto trail = detail::prepare(db_,
                               "INSERT INTO survey_station_edit (station_id, t_edited_ns, what, "
                               "old_value, new_value, reason) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  if (!trail.ok()) {
    rollback_if_open(db_);
    return trail.status();
  }
  sqlite3_stmt* t = trail->get();
  rc = sqlite3_bind_int64(t, 1, station_id);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(t, 2, wall_clock_ns());
  if (rc == SQLITE_OK) rc = detail::bind_text(t, 3, what);
  if (rc == SQLITE_OK) rc = detail::bind_text(t, 4, old_value);
  if (rc == SQLITE_OK) rc = detail::bind_text(t, 5, new_value);
  if (rc == SQLITE_OK) rc = detail::bind_text(t, 6, reason);
  if (rc == SQLITE_OK) rc = sqlite3_step(t);
  if (rc != SQLITE_DONE) {
    core::Status status = detail::sqlite_error(db_, rc, where);
    rollback_if_open(db_);
    return status;
  }
  if (auto s = detail::exec(db_, "COMMIT", where); !s.ok()) {
    rollback_if_open(db_);
    return s;
  }
  return {};
}

core::Status LogStore::exclude_survey_station(std::int64_t station_id, const std::string& reason) {
  return edit_survey_station(
      station_id, "exclude", "excluded = 1, exclude_reason = ?2",
      [&reason](sqlite3_stmt* s) { return detail::bind_text(s, 2, reason); }, "excluded", reason);
}

core::Status LogStore::include_survey_station(std::int64_t station_id, const std::string& reason) {
  return edit_survey_station(
      station_id, "include", "excluded = 0, exclude_reason = NULL",
      [](sqlite3_stmt*) { return SQLITE_OK; }, "included", reason);
}

core::Status LogStore::set_survey_station_depth(std::int64_t station_id, double measured_depth_m,
                                                const std::string& reason) {
  if (!std::isfinite(measured_depth_m) || measured_depth_m < 0.0) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "a measured depth must be a finite number >= 0"};
  }
  return edit_survey_station(
      station_id, "depth", "measured_depth_m = ?2, depth_source = 'manual'",
      [measured_depth_m](sqlite3_stmt* s) { return sqlite3_bind_double(s, 2, measured_depth_m); },
      depth_text(measured_depth_m), reason);
}

core::Result<std::vector<SurveyStationEdit>> LogStore::survey_station_edits(
    std::int64_t station_id) const {
  std::vector<SurveyStationEdit> edits;
  auto version = schema_version();
  if (!version.ok()) return version.status();
  if (*version < 4) return edits;
  auto statement = detail::prepare(
      db_, std::string("SELECT station_id, t_edited_ns, what, old_value, new_value, reason FROM "
                       "survey_station_edit") +
               (station_id != 0 ? " WHERE station_id = ?1" : "") + " ORDER BY id");
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  if (station_id != 0) sqlite3_bind_int64(s, 1, station_id);
  const std::string what = "reading survey edits in " + path_;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return edits;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    SurveyStationEdit edit;
    edit.station_id = sqlite3_column_int64(s, 0);
    edit.t_edited_ns = sqlite3_column_int64(s, 1);
    edit.what = detail::column_text(s, 2);
    edit.old_value = detail::column_text(s, 3);
    edit.new_value = detail::column_text(s, 4);
    edit.reason = detail::column_text(s, 5);
    edits.push_back(std::move(edit));
  }
}

core::Result<std::uint64_t> LogStore::count(const std::string& tool_id) const {
  Query query;
  query.tool_id = tool_id;
  auto statement =
      detail::prepare(db_, "SELECT count(*) FROM attitude" + attitude_where(query, "t_sample_ns"));
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "counting rows in " + path_;
  if (const int rc = bind_query(s, query); rc != SQLITE_OK)
    return detail::sqlite_error(db_, rc, what);
  if (const int rc = sqlite3_step(s); rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
  return static_cast<std::uint64_t>(sqlite3_column_int64(s, 0));
}

core::Result<std::vector<ToolSummary>> LogStore::tool_summaries() const {
  auto statement =
      detail::prepare(db_,
                      "SELECT tool_id, count(*), min(t_sample_ns), max(t_sample_ns) FROM attitude "
                      "GROUP BY tool_id ORDER BY tool_id");
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  std::vector<ToolSummary> tools;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return tools;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, "listing tools in " + path_);
    tools.push_back({detail::column_text(s, 0),
                     static_cast<std::uint64_t>(sqlite3_column_int64(s, 1)),
                     sqlite3_column_int64(s, 2), sqlite3_column_int64(s, 3)});
  }
}

core::Result<std::vector<std::string>> LogStore::tools() const {
  auto summaries = tool_summaries();
  if (!summaries.ok()) return summaries.status();
  std::vector<std::string> ids;
  for (const ToolSummary& summary : *summaries) ids.push_back(summary.tool_id);
  return ids;
}

core::Result<int> LogStore::schema_version() const {
  return read_version(db_, path_);
}

}  // namespace mwd::log_store
