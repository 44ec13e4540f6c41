#pragma once
// What the attitude and survey station tables share, private to the log store: the attitude
// value columns (bound and read in one order), the WHERE clause of a Query and its binding, the
// wall clock that stamps rows and edits, and a rollback that leaves no transaction open.

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "mwd/log_store/log_store.hpp"
#include "mwd/messages/messages.hpp"

namespace mwd::log_store::detail {

// The attitude values shared by both tables, in bind and column order.
inline constexpr const char* kAttitudeValueColumns =
    "inclination_deg, azimuth_magnetic_deg, azimuth_true_deg, azimuth_grid_deg, toolface_deg, "
    "toolface_kind, gravity_toolface_deg, magnetic_toolface_deg, total_field_nT, "
    "total_gravity_g, dip_deg, qc, model, reference_source";
inline constexpr int kAttitudeValueCount = 14;
// The same columns to read from a file of schema `version`: one opened read-only may be older,
// its missing columns are read as their migration's default.
std::string attitude_value_columns(int version);

std::int64_t wall_clock_ns();

// Binds the attitude values from parameter `first` on; the first failing rc, or SQLITE_OK.
int bind_attitude_values(sqlite3_stmt* s, int first, const messages::AttitudeMsg& a);
// Reads them from column `first` on.
void read_attitude_values(sqlite3_stmt* s, int first, messages::AttitudeMsg& a);

void rollback_if_open(sqlite3* db);

// " WHERE 1 AND tool_id = :tool AND <time_column> >= :from ...", for what the query sets.
std::string attitude_where(const LogStore::Query& query, const char* time_column);
// Binds :tool, :from, :to and :limit as the query sets them; the first failing rc, or SQLITE_OK.
int bind_query(sqlite3_stmt* s, const LogStore::Query& query);

}  // namespace mwd::log_store::detail
