// Survey stations in the log store: their depth, exclusion and hand-entered depth, never deleted,
// every edit kept with its reason; a station delivered twice kept once; the migration to v4.
#include <gtest/gtest.h>

#include <cmath>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_store.hpp"

namespace mwd::log_store {
namespace {

using test::RawDb;
using test::TempDir;

messages::SurveyStationMsg station(const std::string& tool, std::int64_t t_last_ns, double md) {
  messages::SurveyStationMsg s;
  s.tool_id = tool;
  s.t_first_ns = t_last_ns - 1000;
  s.t_last_ns = t_last_ns;
  s.sample_count = 50;
  s.attitude = test::make_attitude(tool, static_cast<std::uint64_t>(t_last_ns), t_last_ns);
  s.measured_depth_m = md;
  return s;
}

class SurveyEditsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    LogStoreConfig config;
    config.path = dir_.file("log.db");
    auto opened = LogStore::open(config);
    ASSERT_TRUE(opened.ok()) << opened.status().message();
    store_ = std::move(opened).value();
  }
  std::vector<StoredSurveyStation> stations() {
    auto rows = store_->query_survey_stations({});
    EXPECT_TRUE(rows.ok()) << rows.status().message();
    return rows.ok() ? rows.value() : std::vector<StoredSurveyStation>{};
  }
  TempDir dir_;
  std::unique_ptr<LogStore> store_;
};

TEST_F(SurveyEditsTest, a_station_keeps_its_rig_depth_and_says_where_it_came_from) {
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 1523.42)).ok());
  ASSERT_TRUE(store_->append_survey_station(station("T1", 9000, std::nan(""))).ok());
  const auto rows = stations();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].station.measured_depth_m, 1523.42);
  EXPECT_EQ(rows[0].depth_source, "rig");
  EXPECT_TRUE(std::isnan(rows[1].station.measured_depth_m));
  EXPECT_EQ(rows[1].depth_source, "none");
  EXPECT_FALSE(rows[0].excluded);
}

TEST_F(SurveyEditsTest, a_station_delivered_twice_is_kept_once) {
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 100.0)).ok());
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 100.0)).ok());
  EXPECT_EQ(stations().size(), 1u);
}

TEST_F(SurveyEditsTest, a_bad_survey_is_excluded_with_its_reason_never_deleted) {
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 100.0)).ok());
  ASSERT_TRUE(store_->append_survey_station(station("T1", 9000, 130.0)).ok());
  const std::int64_t id = stations().at(1).row_id;
  // WHEN the second is excluded, then included again, then excluded for good
  ASSERT_TRUE(store_->exclude_survey_station(id, "magnetic interference: casing").ok());
  ASSERT_TRUE(stations().at(1).excluded);
  EXPECT_EQ(stations().at(1).exclude_reason, "magnetic interference: casing");
  ASSERT_TRUE(store_->include_survey_station(id, "checked: field within limits").ok());
  EXPECT_FALSE(stations().at(1).excluded);
  ASSERT_TRUE(store_->exclude_survey_station(id, "retaken at 131 m").ok());
  // THEN both stations are still there and the trail holds the three edits, in order
  const auto rows = stations();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[1].excluded);
  auto edits = store_->survey_station_edits(id);
  ASSERT_TRUE(edits.ok()) << edits.status().message();
  ASSERT_EQ(edits->size(), 3u);
  EXPECT_EQ((*edits)[0].what, "exclude");
  EXPECT_EQ((*edits)[0].old_value, "included");
  EXPECT_EQ((*edits)[0].new_value, "excluded");
  EXPECT_EQ((*edits)[1].what, "include");
  EXPECT_EQ((*edits)[1].reason, "checked: field within limits");
  EXPECT_EQ((*edits)[2].reason, "retaken at 131 m");
  EXPECT_GT((*edits)[0].t_edited_ns, 0);
}

TEST_F(SurveyEditsTest, a_depth_entered_by_hand_replaces_the_rigs_and_is_recorded) {
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 100.0)).ok());
  const std::int64_t id = stations().at(0).row_id;
  ASSERT_TRUE(store_->set_survey_station_depth(id, 101.25, "tally corrected").ok());
  const auto row = stations().at(0);
  EXPECT_EQ(row.station.measured_depth_m, 101.25);
  EXPECT_EQ(row.depth_source, "manual");
  auto edits = store_->survey_station_edits(0);
  ASSERT_TRUE(edits.ok());
  ASSERT_EQ(edits->size(), 1u);
  EXPECT_EQ((*edits)[0].what, "depth");
  EXPECT_EQ((*edits)[0].old_value, "100.000");
  EXPECT_EQ((*edits)[0].new_value, "101.250");
}

TEST_F(SurveyEditsTest, refuses_edits_without_reason_of_unknown_stations_and_bad_depths) {
  ASSERT_TRUE(store_->append_survey_station(station("T1", 5000, 100.0)).ok());
  const std::int64_t id = stations().at(0).row_id;
  EXPECT_EQ(store_->exclude_survey_station(id, "").code(), core::StatusCode::kInvalidArgument);
  const core::Status unknown = store_->exclude_survey_station(id + 99, "x");
  EXPECT_EQ(unknown.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.message().find("no survey station"), std::string::npos) << unknown.message();
  EXPECT_FALSE(store_->set_survey_station_depth(id, std::nan(""), "x").ok());
  EXPECT_FALSE(store_->set_survey_station_depth(id, -3.0, "x").ok());
  // Nothing changed, nothing recorded.
  EXPECT_FALSE(stations().at(0).excluded);
  EXPECT_EQ(stations().at(0).station.measured_depth_m, 100.0);
  EXPECT_TRUE(store_->survey_station_edits(0).value().empty());
}

TEST_F(SurveyEditsTest, migration_to_version_4_keeps_earlier_stations_without_depth) {
  // GIVEN a version 3 file with one station (written with the v3 columns only)
  const std::string path = dir_.file("v3.db");
  {
    LogStoreConfig config;
    config.path = path;
    auto fresh = LogStore::open(config);
    ASSERT_TRUE(fresh.ok());
  }
  {
    RawDb raw(path);
    raw.exec(
        "DROP TABLE sequence_gap; DROP TABLE sequence_track; "
        "DROP TABLE survey_station_edit; DROP INDEX survey_station_once; "
        "ALTER TABLE attitude DROP COLUMN reference_source; "
        "ALTER TABLE survey_station DROP COLUMN reference_source; "
        "ALTER TABLE survey_station DROP COLUMN measured_depth_m; "
        "ALTER TABLE survey_station DROP COLUMN depth_source; "
        "ALTER TABLE survey_station DROP COLUMN excluded; "
        "ALTER TABLE survey_station DROP COLUMN exclude_reason; PRAGMA user_version = 3;");
    raw.exec(
        "INSERT INTO survey_station (tool_id, t_first_ns, t_last_ns, t_logged_ns, sample_count, "
        "sequence, t_sample_ns, toolface_kind, qc, model) VALUES ('T1', 1, 2, 3, 50, 7, 2, 0, 0, "
        "'exact');");
  }
  // WHEN it is opened (and migrated)
  LogStoreConfig config;
  config.path = path;
  auto store = LogStore::open(config);
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_EQ(store.value()->schema_version().value(), kLatestSchemaVersion);
  auto rows = store.value()->query_survey_stations({});
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_TRUE(std::isnan((*rows)[0].station.measured_depth_m));
  EXPECT_EQ((*rows)[0].depth_source, "none");
  EXPECT_FALSE((*rows)[0].excluded);
}

}  // namespace
}  // namespace mwd::log_store
