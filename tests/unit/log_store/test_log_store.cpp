// The log store on real SQLite files: schema, round trips, queries, refusals (migrations:
// test_log_store_migrations.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_store.hpp"

namespace mwd::log_store {
namespace {

using test::LogStoreTest;
using test::make_attitude;
using test::open_or_fail;
using test::RawDb;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expect_same_double(double expected, double actual, const char* field) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << field << " should be undefined, got " << actual;
  } else {
    EXPECT_EQ(expected, actual) << field;
  }
}

void expect_same_attitude(const messages::AttitudeMsg& e, const messages::AttitudeMsg& a) {
  EXPECT_EQ(e.tool_id, a.tool_id);
  EXPECT_EQ(e.sequence, a.sequence);
  EXPECT_EQ(e.t_sample_ns, a.t_sample_ns);
  expect_same_double(e.inclination_deg, a.inclination_deg, "inclination_deg");
  expect_same_double(e.azimuth_magnetic_deg, a.azimuth_magnetic_deg, "azimuth_magnetic_deg");
  expect_same_double(e.azimuth_true_deg, a.azimuth_true_deg, "azimuth_true_deg");
  expect_same_double(e.azimuth_grid_deg, a.azimuth_grid_deg, "azimuth_grid_deg");
  expect_same_double(e.toolface_deg, a.toolface_deg, "toolface_deg");
  EXPECT_EQ(e.toolface_kind, a.toolface_kind);
  expect_same_double(e.gravity_toolface_deg, a.gravity_toolface_deg, "gravity_toolface_deg");
  expect_same_double(e.magnetic_toolface_deg, a.magnetic_toolface_deg, "magnetic_toolface_deg");
  expect_same_double(e.total_field_nT, a.total_field_nT, "total_field_nT");
  expect_same_double(e.total_gravity_g, a.total_gravity_g, "total_gravity_g");
  expect_same_double(e.dip_deg, a.dip_deg, "dip_deg");
  EXPECT_EQ(e.qc, a.qc);
  EXPECT_EQ(e.model, a.model);
}

std::vector<std::uint64_t> sequences(const std::vector<StoredAttitude>& rows) {
  std::vector<std::uint64_t> result;
  for (const StoredAttitude& row : rows) result.push_back(row.attitude.sequence);
  return result;
}

TEST_F(LogStoreTest, fresh_store_has_latest_schema_version_and_tool_time_index) {
  // GIVEN no file WHEN a store is opened
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);

  // THEN it reports the latest version, and the file itself says so
  auto version = store->schema_version();
  ASSERT_TRUE(version.ok()) << version.status().message();
  EXPECT_EQ(*version, kLatestSchemaVersion);
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), std::to_string(kLatestSchemaVersion));
  EXPECT_EQ(raw.scalar("SELECT tbl_name FROM sqlite_master WHERE type = 'index' AND name = "
                       "'attitude_tool_time'"),
            "attitude");
  const auto columns = raw.rows("SELECT name FROM pragma_index_info('attitude_tool_time')");
  ASSERT_EQ(columns.size(), 2u);
  EXPECT_EQ(columns[0][0], "tool_id");
  EXPECT_EQ(columns[1][0], "t_sample_ns");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM sqlite_master WHERE name = 'survey_station'"), "1");
}

TEST_F(LogStoreTest, store_runs_in_wal_mode) {
  // GIVEN an open store WHEN another connection asks the file's journal mode
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->append({make_attitude("T1", 1, 10)}).ok());
  RawDb raw(path_);
  // THEN it is WAL (a property of the file, not of one connection), with its -wal file
  EXPECT_EQ(raw.scalar("PRAGMA journal_mode"), "wal");
  EXPECT_TRUE(std::filesystem::exists(path_ + "-wal"));
}

TEST_F(LogStoreTest, round_trips_every_field_and_keeps_undefined_as_null) {
  // GIVEN attitudes with defined and undefined (NaN) values
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  messages::AttitudeMsg defined = make_attitude("T1", 41, 1'000'000'000);
  defined.toolface_kind = 1;
  defined.qc = 0x101;
  defined.model = "paper-corrected";
  defined.sequence = std::numeric_limits<std::uint64_t>::max();  // all 64 bits survive
  messages::AttitudeMsg vertical = make_attitude("T1", 42, 2'000'000'000);
  vertical.azimuth_magnetic_deg = kNaN;
  vertical.azimuth_true_deg = kNaN;
  vertical.azimuth_grid_deg = kNaN;
  vertical.gravity_toolface_deg = kNaN;
  vertical.toolface_deg = kNaN;
  messages::AttitudeMsg nothing;  // every angle undefined
  nothing.tool_id = "T1";
  nothing.sequence = 43;
  nothing.t_sample_ns = 3'000'000'000;

  // WHEN written and read back
  ASSERT_TRUE(store->append({defined, vertical, nothing}).ok());
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();

  // THEN every field is as written (ordered by time), and undefined is NULL in the file
  ASSERT_EQ(rows->size(), 3u);
  expect_same_attitude(defined, (*rows)[0].attitude);
  expect_same_attitude(vertical, (*rows)[1].attitude);
  expect_same_attitude(nothing, (*rows)[2].attitude);
  EXPECT_GT((*rows)[0].row_id, 0);
  EXPECT_NE((*rows)[0].row_id, (*rows)[1].row_id);
  EXPECT_GT((*rows)[0].t_logged_ns, 1'600'000'000'000'000'000);  // a wall-clock time
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT typeof(azimuth_magnetic_deg) FROM attitude WHERE sequence = 42"),
            "null");
  EXPECT_EQ(raw.scalar("SELECT typeof(inclination_deg) FROM attitude WHERE sequence = 42"), "real");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM attitude WHERE sequence = 43 AND "
                       "inclination_deg IS NULL AND dip_deg IS NULL AND total_field_nT IS NULL"),
            "1");
}

TEST_F(LogStoreTest, queries_by_tool_and_half_open_time_range) {
  // GIVEN two tools sampled every second from t = 0 to 9 s
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  std::vector<messages::AttitudeMsg> batch;
  for (std::uint64_t i = 0; i < 10; ++i) {
    const auto t = static_cast<std::int64_t>(i) * 1'000'000'000;
    batch.push_back(make_attitude("A", i, t));
    batch.push_back(make_attitude("B", 100 + i, t));
  }
  ASSERT_TRUE(store->append(batch).ok());

  // WHEN tool B from 2 s (inclusive) to 5 s (exclusive) is asked for
  LogStore::Query query;
  query.tool_id = "B";
  query.t_from_ns = 2'000'000'000;
  query.t_to_ns = 5'000'000'000;
  auto rows = store->query(query);
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  // THEN exactly B's samples at 2, 3 and 4 s come back
  EXPECT_EQ(sequences(*rows), (std::vector<std::uint64_t>{102, 103, 104}));
  for (const StoredAttitude& row : *rows) EXPECT_EQ(row.attitude.tool_id, "B");

  // AND an open upper bound with a limit takes the first rows of all tools, A before B
  LogStore::Query all_from;
  all_from.t_from_ns = 8'000'000'000;
  all_from.limit = 3;
  auto limited = store->query(all_from);
  ASSERT_TRUE(limited.ok());
  EXPECT_EQ(sequences(*limited), (std::vector<std::uint64_t>{8, 9, 108}));

  // AND an unknown tool gives nothing, not an error
  LogStore::Query unknown;
  unknown.tool_id = "C";
  auto none = store->query(unknown);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST_F(LogStoreTest, orders_by_tool_then_time_then_sequence_whatever_the_write_order) {
  // GIVEN rows written out of order, two of them at the same time
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store
                  ->append({make_attitude("B", 1, 50), make_attitude("A", 5, 300),
                            make_attitude("A", 4, 300), make_attitude("A", 9, 100)})
                  .ok());
  ASSERT_TRUE(store->append({make_attitude("A", 2, 200)}).ok());
  // WHEN all are read
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  // THEN tool, then time, then sequence decide
  EXPECT_EQ(sequences(*rows), (std::vector<std::uint64_t>{9, 2, 4, 5, 1}));
}

TEST_F(LogStoreTest, lists_tools_with_counts_and_time_spans) {
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store
                  ->append({make_attitude("T2", 1, 700), make_attitude("T1", 1, 100),
                            make_attitude("T1", 2, 400), make_attitude("T1", 3, 250)})
                  .ok());
  auto tools = store->tool_summaries();
  ASSERT_TRUE(tools.ok()) << tools.status().message();
  ASSERT_EQ(tools->size(), 2u);
  EXPECT_EQ((*tools)[0].tool_id, "T1");
  EXPECT_EQ((*tools)[0].count, 3u);
  EXPECT_EQ((*tools)[0].t_first_ns, 100);
  EXPECT_EQ((*tools)[0].t_last_ns, 400);
  EXPECT_EQ((*tools)[1].tool_id, "T2");
  EXPECT_EQ((*tools)[1].count, 1u);
  auto ids = store->tools();
  ASSERT_TRUE(ids.ok());
  EXPECT_EQ(*ids, (std::vector<std::string>{"T1", "T2"}));
  auto t1 = store->count("T1");
  ASSERT_TRUE(t1.ok());
  EXPECT_EQ(*t1, 3u);
}

TEST_F(LogStoreTest, refuses_file_that_is_not_sqlite_and_leaves_it_alone) {
  // GIVEN a text file where the store should be
  const std::string text =
      "tool_id,inc\nT1,30.0\n This is not a database, and it is long enough "
      "to fill SQLite's 100-byte header check, is it not? Yes it is.\n";
  {
    std::ofstream out(path_);
    out << text;
  }
  // WHEN opened
  LogStoreConfig config;
  config.path = path_;
  auto store = LogStore::open(config);
  // THEN it is refused as not SQLite, and the file keeps its content
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), core::StatusCode::kParseError);
  EXPECT_NE(store.status().message().find("is not an SQLite database"), std::string::npos)
      << store.status().message();
  std::ifstream in(path_);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, text);
}

TEST_F(LogStoreTest, refuses_sqlite_database_that_is_not_a_log_store) {
  // GIVEN someone else's SQLite database
  {
    RawDb raw(path_);
    raw.exec("CREATE TABLE customers (name TEXT); INSERT INTO customers VALUES ('x');");
  }
  LogStoreConfig config;
  config.path = path_;
  auto store = LogStore::open(config);
  // THEN no attitude table is added to it
  ASSERT_FALSE(store.ok());
  EXPECT_NE(store.status().message().find("not a log store"), std::string::npos)
      << store.status().message();
  RawDb raw(path_);
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM sqlite_master WHERE name = 'attitude'"), "0");
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), "0");
}

TEST_F(LogStoreTest, fails_clearly_when_the_directory_does_not_exist) {
  LogStoreConfig config;
  config.path = dir_.file("no/such/dir/attitude.db");
  auto store = LogStore::open(config);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(store.status().message().find("does not exist"), std::string::npos)
      << store.status().message();
  EXPECT_NE(store.status().message().find(config.path), std::string::npos);
}

TEST_F(LogStoreTest, read_only_open_of_a_missing_file_fails_and_creates_nothing) {
  LogStoreConfig config;
  config.path = path_;
  config.read_only = true;
  auto store = LogStore::open(config);
  ASSERT_FALSE(store.ok());
  EXPECT_NE(store.status().message().find("does not exist"), std::string::npos)
      << store.status().message();
  EXPECT_FALSE(std::filesystem::exists(path_));
}

TEST_F(LogStoreTest, read_only_store_reads_but_refuses_to_write) {
  // GIVEN a store with one row, closed
  {
    auto writer = open_or_fail(path_);
    ASSERT_NE(writer, nullptr);
    ASSERT_TRUE(writer->append({make_attitude("T1", 1, 10)}).ok());
  }
  LogStoreConfig config;
  config.path = path_;
  config.read_only = true;
  auto store = LogStore::open(config);
  ASSERT_TRUE(store.ok()) << store.status().message();
  auto rows = store.value()->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  EXPECT_EQ(rows->size(), 1u);
  const core::Status write = store.value()->append({make_attitude("T1", 2, 20)});
  EXPECT_FALSE(write.ok());
  EXPECT_NE(write.message().find("read-only"), std::string::npos);
}

TEST_F(LogStoreTest, append_fails_with_busy_and_writes_nothing_while_another_connection_locks) {
  // GIVEN a store with a short busy timeout and another connection holding the write lock
  auto store = open_or_fail(path_, 10);
  ASSERT_NE(store, nullptr);
  RawDb other(path_);
  other.exec("BEGIN EXCLUSIVE");
  // WHEN a batch is appended
  const core::Status status =
      store->append({make_attitude("T1", 1, 10), make_attitude("T1", 2, 20)});
  // THEN it fails, saying why, and nothing of it is in the file
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.code(), core::StatusCode::kIoError);
  EXPECT_NE(status.message().find("SQLITE_BUSY"), std::string::npos) << status.message();
  other.exec("COMMIT");
  auto count = store->count();
  ASSERT_TRUE(count.ok());
  EXPECT_EQ(*count, 0u);
  // AND the same batch succeeds once the lock is gone
  EXPECT_TRUE(store->append({make_attitude("T1", 1, 10), make_attitude("T1", 2, 20)}).ok());
  count = store->count();
  ASSERT_TRUE(count.ok());
  EXPECT_EQ(*count, 2u);
}

TEST_F(LogStoreTest, survey_stations_round_trip_with_undefined_spreads) {
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  messages::SurveyStationMsg station;
  station.tool_id = "T1";
  station.t_first_ns = 100;
  station.t_last_ns = 900;
  station.sample_count = 42;
  station.attitude = make_attitude("T1", 17, 900);
  station.attitude.azimuth_true_deg = kNaN;
  station.inclination_spread_deg = 0.02;
  station.azimuth_spread_deg = kNaN;
  station.toolface_spread_deg = 1.5;
  ASSERT_TRUE(store->append_survey_station(station).ok());
  auto stations = store->query_survey_stations({});
  ASSERT_TRUE(stations.ok()) << stations.status().message();
  ASSERT_EQ(stations->size(), 1u);
  const messages::SurveyStationMsg& back = (*stations)[0].station;
  EXPECT_EQ(back.tool_id, "T1");
  EXPECT_EQ(back.t_first_ns, 100);
  EXPECT_EQ(back.t_last_ns, 900);
  EXPECT_EQ(back.sample_count, 42u);
  expect_same_attitude(station.attitude, back.attitude);
  EXPECT_EQ(back.inclination_spread_deg, 0.02);
  EXPECT_TRUE(std::isnan(back.azimuth_spread_deg));
  EXPECT_EQ(back.toolface_spread_deg, 1.5);
}

}  // namespace
}  // namespace mwd::log_store

namespace mwd::log_store {
namespace {

TEST_F(LogStoreTest, keeps_a_solution_delivered_twice_once) {
  // GIVEN a store holding two solutions
  auto store = open_or_fail(path_);
  ASSERT_NE(store, nullptr);
  const auto first = test::make_attitude("T1", 1, 100);
  const auto second = test::make_attitude("T1", 2, 200);
  ASSERT_TRUE(store->append({first, second}).ok());
  // WHEN the same solutions arrive again (a restarted gateway given the recent history)
  ASSERT_TRUE(store->append({second, test::make_attitude("T1", 3, 300)}).ok());
  // THEN each solution is there once
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(sequences(*rows), (std::vector<std::uint64_t>{1, 2, 3}));
}

}  // namespace
}  // namespace mwd::log_store
