#include "mwd/log_store/log_store.hpp"

#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "attitude_rows.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {

using detail::rollback_if_open;
using detail::wall_clock_ns;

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

}  // namespace mwd::log_store
