#pragma once
// The log store's schema as an ordered list of migrations. Each runs in its own transaction
// that also sets PRAGMA user_version, so an interrupted one leaves the previous version whole.
// Append new versions at the end; never edit a released one.

#include <array>

#include "mwd/log_store/log_store.hpp"

namespace mwd::log_store::detail {

struct Migration {
  int version;  // the user_version after it ran
  const char* description;
  const char* sql;
};

inline constexpr std::array<Migration, 6> kMigrations{{
    {1, "attitude table",
     R"sql(
CREATE TABLE attitude (
  id INTEGER PRIMARY KEY,
  tool_id TEXT NOT NULL,
  sequence INTEGER NOT NULL,
  t_sample_ns INTEGER NOT NULL,
  t_logged_ns INTEGER NOT NULL,
  inclination_deg REAL,
  azimuth_magnetic_deg REAL,
  azimuth_true_deg REAL,
  azimuth_grid_deg REAL,
  toolface_deg REAL,
  toolface_kind INTEGER NOT NULL,
  gravity_toolface_deg REAL,
  magnetic_toolface_deg REAL,
  total_field_nT REAL,
  total_gravity_g REAL,
  dip_deg REAL,
  qc INTEGER NOT NULL,
  model TEXT NOT NULL
);
CREATE INDEX attitude_tool_time ON attitude (tool_id, t_sample_ns);
)sql"},
    {2, "survey_station table",
     R"sql(
CREATE TABLE survey_station (
  id INTEGER PRIMARY KEY,
  tool_id TEXT NOT NULL,
  t_first_ns INTEGER NOT NULL,
  t_last_ns INTEGER NOT NULL,
  t_logged_ns INTEGER NOT NULL,
  sample_count INTEGER NOT NULL,
  sequence INTEGER NOT NULL,
  t_sample_ns INTEGER NOT NULL,
  inclination_deg REAL,
  azimuth_magnetic_deg REAL,
  azimuth_true_deg REAL,
  azimuth_grid_deg REAL,
  toolface_deg REAL,
  toolface_kind INTEGER NOT NULL,
  gravity_toolface_deg REAL,
  magnetic_toolface_deg REAL,
  total_field_nT REAL,
  total_gravity_g REAL,
  dip_deg REAL,
  qc INTEGER NOT NULL,
  model TEXT NOT NULL,
  inclination_spread_deg REAL,
  azimuth_spread_deg REAL,
  toolface_spread_deg REAL
);
CREATE INDEX survey_station_tool_time ON survey_station (tool_id, t_last_ns);
)sql"},
    // A solution delivered twice (a gateway restarted and given the solver's recent history
    // again) is the same solution: it is kept once. Earlier duplicates are folded first.
    {3, "one row per solution",
     R"sql(
DELETE FROM attitude WHERE id NOT IN
  (SELECT MIN(id) FROM attitude GROUP BY tool_id, sequence, t_sample_ns);
CREATE UNIQUE INDEX attitude_solution ON attitude (tool_id, sequence, t_sample_ns);
)sql"},
    // Survey stations get their measured depth, and can be excluded or given a depth by hand,
    // never deleted; every such edit is kept in survey_station_edit with its reason. A station
    // delivered twice (its topic is durable) is kept once.
    {4, "survey depth and edits",
     R"sql(
ALTER TABLE survey_station ADD COLUMN measured_depth_m REAL;
ALTER TABLE survey_station ADD COLUMN depth_source TEXT NOT NULL DEFAULT 'none';
ALTER TABLE survey_station ADD COLUMN excluded INTEGER NOT NULL DEFAULT 0;
ALTER TABLE survey_station ADD COLUMN exclude_reason TEXT;
DELETE FROM survey_station WHERE id NOT IN
  (SELECT MIN(id) FROM survey_station GROUP BY tool_id, t_first_ns, t_last_ns);
CREATE UNIQUE INDEX survey_station_once ON survey_station (tool_id, t_first_ns, t_last_ns);
CREATE TABLE survey_station_edit (
  id INTEGER PRIMARY KEY,
  station_id INTEGER NOT NULL REFERENCES survey_station (id),
  t_edited_ns INTEGER NOT NULL,
  what TEXT NOT NULL,
  old_value TEXT,
  new_value TEXT,
  reason TEXT NOT NULL
);
CREATE INDEX survey_station_edit_station ON survey_station_edit (station_id);
)sql"},
    // Which reference field each solution used (typed values, or a geomagnetic model). Rows
    // logged before the solver had a model used the typed values.
    {5, "reference source",
     R"sql(
ALTER TABLE attitude ADD COLUMN reference_source TEXT NOT NULL DEFAULT 'typed';
ALTER TABLE survey_station ADD COLUMN reference_source TEXT NOT NULL DEFAULT 'typed';
)sql"},
    // Sequences missing in the log, as ranges per tool (filled ones shrink or go), and each tool's
    // last sequence, so that a reopened store goes on where it was. The gaps already in older rows
    // are found as a reader would have: per tool in sample-time order, a jump forward.
    {6, "sequence gaps",
     R"sql(
CREATE TABLE sequence_track (
  tool_id TEXT PRIMARY KEY,
  last_sequence INTEGER NOT NULL,
  last_t_sample_ns INTEGER NOT NULL
);
CREATE TABLE sequence_gap (
  id INTEGER PRIMARY KEY,
  tool_id TEXT NOT NULL,
  first_missing INTEGER NOT NULL,
  last_missing INTEGER NOT NULL,
  t_before_ns INTEGER NOT NULL,
  t_after_ns INTEGER NOT NULL,
  t_detected_ns INTEGER NOT NULL
);
CREATE INDEX sequence_gap_tool ON sequence_gap (tool_id, t_before_ns);
INSERT INTO sequence_gap (tool_id, first_missing, last_missing, t_before_ns, t_after_ns,
                          t_detected_ns)
  SELECT tool_id, sequence + 1, next_sequence - 1, t_sample_ns, next_t_sample_ns, next_t_logged_ns
  FROM (SELECT tool_id, sequence, t_sample_ns,
               lead(sequence) OVER w AS next_sequence,
               lead(t_sample_ns) OVER w AS next_t_sample_ns,
               lead(t_logged_ns) OVER w AS next_t_logged_ns
        FROM attitude WINDOW w AS (PARTITION BY tool_id ORDER BY t_sample_ns, sequence, id))
  WHERE next_sequence > sequence + 1;
INSERT INTO sequence_track (tool_id, last_sequence, last_t_sample_ns)
  SELECT tool_id, sequence, t_sample_ns
  FROM (SELECT tool_id, sequence, t_sample_ns, row_number() OVER (PARTITION BY tool_id
               ORDER BY t_sample_ns DESC, sequence DESC, id DESC) AS newest
        FROM attitude)
  WHERE newest = 1;
)sql"},
}};

static_assert(kMigrations.back().version == kLatestSchemaVersion,
              "kLatestSchemaVersion must name the last migration");

}  // namespace mwd::log_store::detail
