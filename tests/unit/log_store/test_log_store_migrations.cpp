// The log store's migrations on real SQLite files: hand-made old versions brought to the latest
// schema with their rows, a failed migration that leaves the file as it was, newer versions
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_store.hpp"

namespace mwd::log_store {
namespace {

using test::LogStoreTest;
using test::make_attitude;
using test::open_or_fail;
using test::RawDb;

// The schema of version 1 exactly as it was released: a test fixture, deliberately not shared
// with the migration code, so that a change to migration 1 shows up here.
constexpr const char* kVersion1Schema = R"sql(
CREATE TABLE attitude (
  id INTEGER PRIMARY KEY, tool_id TEXT NOT NULL, sequence INTEGER NOT NULL,
  t_sample_ns INTEGER NOT NULL, t_logged_ns INTEGER NOT NULL, inclination_deg REAL,
  azimuth_magnetic_deg REAL, azimuth_true_deg REAL, azimuth_grid_deg REAL, toolface_deg REAL,
  toolface_kind INTEGER NOT NULL, gravity_toolface_deg REAL, magnetic_toolface_deg REAL,
  total_field_nT REAL, total_gravity_g REAL, dip_deg REAL, qc INTEGER NOT NULL,
  model TEXT NOT NULL);
CREATE INDEX attitude_tool_time ON attitude (tool_id, t_sample_ns);
INSERT INTO attitude VALUES (1, 'T1', 7, 1000, 5000, 30.5, 89.4, NULL, NULL, 132.1, 0, 132.1,
                             NULL, 50000.0, 1.0, 66.0, 0, 'exact');
INSERT INTO attitude VALUES (2, 'T1', 8, 2000, 5001, 30.6, NULL, NULL, NULL, NULL, 1, NULL,
                             12.5, 50001.0, 1.0, 66.1, 256, 'paper');
INSERT INTO attitude VALUES (3, 'T2', 1, 1500, 5002, 1.5, 10.0, 11.0, 12.0, 13.0, 1, 14.0,
                             13.0, 49999.0, 0.999, 65.9, 0, 'exact');
PRAGMA user_version = 1;
)sql";

TEST_F(LogStoreTest, migrates_hand_made_version_1_database_keeping_its_rows) {
  // GIVEN a version 1 file made with raw SQL, in the rollback journal of its time
  {
    RawDb raw(path_);
    raw.exec(kVersion1Schema);
  }
  // WHEN the store opens it
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);

  // THEN it is at the latest version, in WAL, and the old rows read as before
  auto version = store->schema_version();
  ASSERT_TRUE(version.ok());
  EXPECT_EQ(*version, kLatestSchemaVersion);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].row_id, 1);
  EXPECT_EQ((*rows)[0].t_logged_ns, 5000);
  EXPECT_DOUBLE_EQ((*rows)[0].attitude.inclination_deg, 30.5);
  EXPECT_TRUE(std::isnan((*rows)[0].attitude.azimuth_true_deg));
  EXPECT_EQ((*rows)[1].attitude.qc, 256u);
  EXPECT_EQ((*rows)[1].attitude.model, "paper");
  EXPECT_TRUE(std::isnan((*rows)[1].attitude.azimuth_magnetic_deg));
  EXPECT_EQ((*rows)[2].attitude.tool_id, "T2");
  // AND the new table of version 2 works, and new rows go after the old ones
  messages::SurveyStationMsg station;
  station.tool_id = "T1";
  station.attitude = make_attitude("T1", 9, 3000);
  EXPECT_TRUE(store->append_survey_station(station).ok());
  ASSERT_TRUE(store->append({make_attitude("T1", 9, 3000)}).ok());
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT max(id) FROM attitude"), "4");
  EXPECT_EQ(raw.scalar("PRAGMA journal_mode"), "wal");
}

TEST_F(LogStoreTest, rows_older_than_the_reference_source_column_say_typed) {
  // GIVEN a version 1 file (no reference_source column), read read-only as it is
  {
    RawDb raw(path_);
    raw.exec(kVersion1Schema);
  }
  {
    LogStoreConfig config;
    config.path = path_;
    config.read_only = true;
    auto old = LogStore::open(config);
    ASSERT_TRUE(old.ok()) << old.status().message();
    auto rows = (*old)->query({});
    ASSERT_TRUE(rows.ok()) << rows.status().message();
    ASSERT_EQ(rows->size(), 3u);
    // THEN its rows used the typed reference, the only one the solver had then
    EXPECT_EQ((*rows)[0].attitude.reference_source, "typed");
    EXPECT_EQ((*old)->schema_version().value(), 1);
  }
  // WHEN it is opened for writing: migrated, the column added with that default
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT group_concat(reference_source) FROM attitude"), "typed,typed,typed");
  // AND new rows, attitudes and stations, keep the reference each used
  messages::AttitudeMsg model = make_attitude("T1", 9, 3000);
  model.reference_source = "wmm2025";
  ASSERT_TRUE(store->append({model}).ok());
  messages::SurveyStationMsg station;
  station.tool_id = "T1";
  station.attitude = model;
  ASSERT_TRUE(store->append_survey_station(station).ok());
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 4u);
  EXPECT_EQ((*rows)[2].attitude.reference_source, "wmm2025");  // T1 at 3000, before T2
  auto stations = store->query_survey_stations({});
  ASSERT_TRUE(stations.ok()) << stations.status().message();
  ASSERT_EQ(stations->size(), 1u);
  EXPECT_EQ((*stations)[0].station.attitude.reference_source, "wmm2025");
  EXPECT_EQ(raw.scalar("SELECT reference_source FROM survey_station"), "wmm2025");
}

TEST_F(LogStoreTest, a_version_4_store_gains_the_reference_source_column_keeping_its_rows) {
  // GIVEN a version 4 file (the release before the column) with an attitude and a station
  {
    auto fresh = open_or_fail(path_);
    ASSERT_NE(fresh, nullptr);
  }
  {
    RawDb raw(path_);
    raw.exec(
        "DROP TABLE sequence_gap; DROP TABLE sequence_track; "
        "ALTER TABLE attitude DROP COLUMN reference_source; "
        "ALTER TABLE survey_station DROP COLUMN reference_source; PRAGMA user_version = 4;");
    raw.exec(
        "INSERT INTO attitude (tool_id, sequence, t_sample_ns, t_logged_ns, toolface_kind, qc, "
        "model, azimuth_true_deg) VALUES ('T1', 1, 10, 11, 0, 0, 'exact', 12.5);"
        "INSERT INTO survey_station (tool_id, t_first_ns, t_last_ns, t_logged_ns, sample_count, "
        "sequence, t_sample_ns, toolface_kind, qc, model) VALUES ('T1', 1, 2, 3, 50, 7, 2, 0, 0, "
        "'exact');");
  }
  // WHEN it is opened for writing
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  // THEN it is at the latest version, its rows whole and saying typed
  EXPECT_EQ(store->schema_version().value(), kLatestSchemaVersion);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].attitude.azimuth_true_deg, 12.5);
  EXPECT_EQ((*rows)[0].attitude.reference_source, "typed");
  auto stations = store->query_survey_stations({});
  ASSERT_TRUE(stations.ok()) << stations.status().message();
  ASSERT_EQ(stations->size(), 1u);
  EXPECT_EQ((*stations)[0].station.attitude.reference_source, "typed");
  EXPECT_EQ((*stations)[0].station.sample_count, 50u);
}

TEST_F(LogStoreTest, failed_migration_leaves_previous_version_and_rows_intact) {
  // GIVEN a version 1 file that already has an object in the way of migration 2
  {
    RawDb raw(path_);
    raw.exec(kVersion1Schema);
    raw.exec("CREATE TABLE survey_station (x INTEGER)");
  }
  // WHEN the store tries to migrate it
  LogStoreConfig config;
  config.path = path_;
  auto store = LogStore::open(config);
  // THEN opening fails, saying which migration and that the file stays at version 1
  ASSERT_FALSE(store.ok());
  EXPECT_NE(store.status().message().find("migration to schema version 2"), std::string::npos)
      << store.status().message();
  EXPECT_NE(store.status().message().find("stays at version 1"), std::string::npos);
  // AND the file is still a whole version 1 store
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), "1");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude"), "3");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM sqlite_master WHERE name = "
                       "'survey_station_tool_time'"),
            "0");
}

TEST_F(LogStoreTest, refuses_schema_version_newer_than_this_build_knows) {
  // GIVEN a store written by a later release
  {
    RawDb raw(path_);
    raw.exec(kVersion1Schema);
    raw.exec("PRAGMA user_version = " + std::to_string(kLatestSchemaVersion + 5));
  }
  // WHEN opened for writing, and read-only
  for (const bool read_only : {false, true}) {
    LogStoreConfig config;
    config.path = path_;
    config.read_only = read_only;
    auto store = LogStore::open(config);
    // THEN both refuse, naming both versions
    ASSERT_FALSE(store.ok());
    EXPECT_EQ(store.status().code(), core::StatusCode::kInvalidArgument);
    const std::string& message = store.status().message();
    EXPECT_NE(message.find("version " + std::to_string(kLatestSchemaVersion + 5)),
              std::string::npos)
        << message;
    EXPECT_NE(
        message.find("newer than this build knows (" + std::to_string(kLatestSchemaVersion) + ")"),
        std::string::npos)
        << message;
  }
  // AND the file is untouched
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), std::to_string(kLatestSchemaVersion + 5));
}

TEST_F(LogStoreTest, migration_to_version_3_folds_duplicate_rows_of_version_2) {
  // GIVEN a version 1 database with a solution stored twice
  {
    RawDb raw(path_);
    raw.exec(kVersion1Schema);
    raw.exec(
        "INSERT INTO attitude VALUES (4, 'T1', 7, 1000, 6000, 30.5, 89.4, NULL, NULL, 132.1, 0, "
        "132.1, NULL, 50000.0, 1.0, 66.0, 0, 'exact');");
  }
  // WHEN the store opens and migrates it
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  // THEN the first copy stays and the duplicate is gone
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 3u);
  EXPECT_EQ((*rows)[0].row_id, 1);
}

}  // namespace
}  // namespace mwd::log_store
