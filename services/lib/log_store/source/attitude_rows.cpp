#include "attitude_rows.hpp"

#include <chrono>
#include <limits>

#include "sqlite_util.hpp"

namespace mwd::log_store::detail {

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int bind_attitude_values(sqlite3_stmt* s, int first, const messages::AttitudeMsg& a) {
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
      detail::bind_text(s, first + 13, a.reference_source),
  };
  for (const int rc : rcs) {
    if (rc != SQLITE_OK) return rc;
  }
  return SQLITE_OK;
}

void read_attitude_values(sqlite3_stmt* s, int first, messages::AttitudeMsg& a) {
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
  a.reference_source = detail::column_text(s, first + 13);
}

std::string attitude_value_columns(int version) {
  if (version >= 5) return kAttitudeValueColumns;
  return "inclination_deg, azimuth_magnetic_deg, azimuth_true_deg, azimuth_grid_deg, "
         "toolface_deg, toolface_kind, gravity_toolface_deg, magnetic_toolface_deg, "
         "total_field_nT, total_gravity_g, dip_deg, qc, model, 'typed'";
}

void rollback_if_open(sqlite3* db) {
  if (sqlite3_get_autocommit(db) == 0) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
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
    rc = bind_text(s, index(":tool"), query.tool_id);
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

}  // namespace mwd::log_store::detail
