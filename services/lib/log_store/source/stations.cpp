#include "mwd/log_store/log_store.hpp"

#include <sqlite3.h>

#include <string>
#include <vector>

#include "attitude_rows.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {

using detail::attitude_where;
using detail::bind_attitude_values;
using detail::bind_query;
using detail::kAttitudeValueColumns;
using detail::read_attitude_values;
using detail::wall_clock_ns;

core::Status LogStore::append_survey_station(const messages::SurveyStationMsg& station) {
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
      "?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26)";
  auto statement = detail::prepare(db_, sql);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const messages::AttitudeMsg& a = station.attitude;
  int rc = detail::bind_text(s, 1, station.tool_id);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 2, station.t_first_ns);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 3, station.t_last_ns);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 4, wall_clock_ns());
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 5, station.sample_count);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 6, static_cast<sqlite3_int64>(a.sequence));
  if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 7, a.t_sample_ns);
  if (rc == SQLITE_OK) rc = bind_attitude_values(s, 8, a);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 22, station.inclination_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 23, station.azimuth_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 24, station.toolface_spread_deg);
  if (rc == SQLITE_OK) rc = detail::bind_real(s, 25, station.measured_depth_m);
  if (rc == SQLITE_OK) {
    rc = detail::bind_text(s, 26, std::isfinite(station.measured_depth_m) ? "rig" : "none");
  }
  if (rc == SQLITE_OK) rc = sqlite3_step(s);
  if (rc != SQLITE_DONE) return detail::sqlite_error(db_, rc, what);
  return {};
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
                    detail::attitude_value_columns(*version) +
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
    row.station.inclination_spread_deg = detail::column_real(s, 22);
    row.station.azimuth_spread_deg = detail::column_real(s, 23);
    row.station.toolface_spread_deg = detail::column_real(s, 24);
    row.station.measured_depth_m = detail::column_real(s, 25);
    row.depth_source = detail::column_text(s, 26);
    row.excluded = sqlite3_column_int64(s, 27) != 0;
    row.exclude_reason = detail::column_text(s, 28);
    rows.push_back(std::move(row));
  }
}

}  // namespace mwd::log_store
