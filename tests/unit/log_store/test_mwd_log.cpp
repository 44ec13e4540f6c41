// mwd-log as a real process on a real store file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "log_store_test_support.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/test/csv_table.hpp"
#include "mwd/test/process.hpp"

namespace mwd::log_store {
namespace {

using test::make_attitude;
using test::RawDb;
using test::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kT0 = 1797242400LL * 1'000'000'000;  // 2026-12-14T10:00:00Z

using Table = mwd::test::CsvTable;
using mwd::test::parse_csv;

mwd::test::ProcessResult mwd_log(const std::vector<std::string>& args) {
  std::vector<std::string> argv{MWD_LOG_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return mwd::test::run_process(argv);
}

class MwdLogTest : public ::testing::Test {
 protected:
  // Tool T1 every minute from 10:00 to 10:09, the 10:03 one vertical (no azimuth or
  // gravity toolface); tool T2 once at 10:05.
  void SetUp() override {
    LogStoreConfig config;
    config.path = path_;
    auto store = LogStore::open(config);
    ASSERT_TRUE(store.ok()) << store.status().message();
    std::vector<messages::AttitudeMsg> batch;
    for (std::uint64_t i = 0; i < 10; ++i) {
      auto a = make_attitude("T1", i, kT0 + static_cast<std::int64_t>(i) * 60'000'000'000);
      if (i == 3) {
        a.azimuth_magnetic_deg = a.azimuth_true_deg = a.azimuth_grid_deg = kNaN;
        a.gravity_toolface_deg = kNaN;
        a.toolface_kind = 1;
        a.toolface_deg = a.magnetic_toolface_deg;
        a.qc = 0x300;
      }
      batch.push_back(a);
    }
    batch.push_back(make_attitude("T2", 500, kT0 + 5 * 60'000'000'000LL));
    ASSERT_TRUE(store.value()->append(batch).ok());
  }

  TempDir dir_;
  std::string path_ = dir_.file("attitude.db");
};

TEST_F(MwdLogTest, exports_csv_with_a_header_and_empty_cells_for_undefined_values) {
  // WHEN tool T1 is exported as CSV
  const auto result = mwd_log({path_, "--tool", "T1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // THEN ten rows with their values; the vertical one has empty cells, not zeros
  const Table table = parse_csv(result.out);
  ASSERT_EQ(table.rows.size(), 10u);
  EXPECT_EQ(table.header.front(), "row_id");
  EXPECT_EQ(table.cell(0, "tool_id"), "T1");
  EXPECT_EQ(table.cell(0, "t_sample_ns"), std::to_string(kT0));
  EXPECT_EQ(std::stod(table.cell(0, "azimuth_magnetic_deg")), 120.25);
  EXPECT_EQ(std::stod(table.cell(2, "inclination_deg")), 10.002);
  EXPECT_EQ(std::stod(table.cell(2, "total_field_nT")), 50123.5);
  EXPECT_EQ(table.cell(0, "toolface_kind"), "gravity");
  EXPECT_EQ(table.cell(0, "qc_flags"), "ok");
  EXPECT_EQ(table.cell(3, "sequence"), "3");
  EXPECT_EQ(table.cell(3, "azimuth_magnetic_deg"), "");
  EXPECT_EQ(table.cell(3, "azimuth_true_deg"), "");
  EXPECT_EQ(table.cell(3, "gravity_toolface_deg"), "");
  EXPECT_EQ(std::stod(table.cell(3, "toolface_deg")), 167.375);
  EXPECT_EQ(table.cell(3, "toolface_kind"), "magnetic");
  EXPECT_EQ(table.cell(3, "qc_flags"), "azimuth_undefined|gravity_toolface_undefined");
}

TEST_F(MwdLogTest, exports_json_array_with_null_for_undefined_values) {
  const auto result = mwd_log({"--store", path_, "--format", "json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto doc = nlohmann::json::parse(result.out);
  ASSERT_TRUE(doc.is_array());
  ASSERT_EQ(doc.size(), 11u);
  EXPECT_EQ(doc[0]["tool_id"], "T1");
  EXPECT_EQ(doc[0]["sequence"], 0);
  EXPECT_EQ(doc[0]["dip_deg"].get<double>(), 66.5);
  EXPECT_EQ(doc[3]["sequence"], 3);
  EXPECT_TRUE(doc[3]["azimuth_magnetic_deg"].is_null());
  EXPECT_TRUE(doc[3]["gravity_toolface_deg"].is_null());
  EXPECT_EQ(doc[3]["qc"], 0x300);
  EXPECT_EQ(doc[10]["tool_id"], "T2");
  EXPECT_EQ(doc[10]["sequence"], 500);
}

TEST_F(MwdLogTest, filters_by_tool_and_iso_time_range_and_limit) {
  // WHEN T1 from 10:02 (inclusive) to 10:05 (exclusive), by ISO time and by ns
  for (const std::vector<std::string>& range :
       {std::vector<std::string>{"--from", "2026-12-14T10:02:00Z", "--to", "2026-12-14T10:05:00Z"},
        std::vector<std::string>{"--from", std::to_string(kT0 + 120'000'000'000), "--to",
                                 std::to_string(kT0 + 300'000'000'000)}}) {
    std::vector<std::string> args{path_, "--tool", "T1"};
    args.insert(args.end(), range.begin(), range.end());
    const auto result = mwd_log(args);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const Table table = parse_csv(result.out);
    // THEN the samples of 10:02, 10:03 and 10:04
    ASSERT_EQ(table.rows.size(), 3u);
    EXPECT_EQ(table.cell(0, "sequence"), "2");
    EXPECT_EQ(table.cell(2, "sequence"), "4");
  }
  const auto limited = mwd_log({path_, "--limit", "2", "--format", "json"});
  ASSERT_EQ(limited.exit_code, 0) << limited.err;
  EXPECT_EQ(nlohmann::json::parse(limited.out).size(), 2u);
}

TEST_F(MwdLogTest, writes_the_export_to_an_output_file) {
  const std::string output = dir_.file("out.json");
  const auto result = mwd_log({path_, "--tool", "T2", "--format", "json", "--output", output});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.out.empty());
  std::ifstream in(output);
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc.size(), 1u);
  EXPECT_EQ(doc[0]["sequence"], 500);
  EXPECT_FALSE(std::filesystem::exists(output + ".partial"));
}

TEST_F(MwdLogTest, lists_tools_with_counts_and_time_spans) {
  const auto result = mwd_log({path_, "--tools"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table table = parse_csv(result.out);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.cell(0, "tool_id"), "T1");
  EXPECT_EQ(table.cell(0, "count"), "10");
  EXPECT_EQ(table.cell(0, "t_first_utc"), "2026-12-14T10:00:00.000000000Z");
  EXPECT_EQ(table.cell(0, "t_last_utc"), "2026-12-14T10:09:00.000000000Z");
  EXPECT_EQ(table.cell(1, "count"), "1");
}

TEST_F(MwdLogTest, lists_the_missing_sequences_as_ranges_per_tool) {
  // GIVEN T1 0-9 logged, then 13 and 15 a minute apart each (10-12 and 14 missing)
  {
    LogStoreConfig config;
    config.path = path_;
    auto store = LogStore::open(config);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE(store.value()
                    ->append({make_attitude("T1", 13, kT0 + 13 * 60'000'000'000LL),
                              make_attitude("T1", 15, kT0 + 15 * 60'000'000'000LL)})
                    .ok());
  }
  // WHEN mwd-log lists the gaps, as CSV and as JSON
  const auto result = mwd_log({path_, "--gaps"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table table = parse_csv(result.out);
  // THEN each range is there with its size and the sample times around it
  ASSERT_EQ(table.rows.size(), 2u) << result.out;
  EXPECT_EQ(table.cell(0, "tool_id"), "T1");
  EXPECT_EQ(table.cell(0, "first_missing"), "10");
  EXPECT_EQ(table.cell(0, "last_missing"), "12");
  EXPECT_EQ(table.cell(0, "missing"), "3");
  EXPECT_EQ(table.cell(0, "t_before_ns"), std::to_string(kT0 + 9 * 60'000'000'000LL));
  EXPECT_EQ(table.cell(0, "t_after_ns"), std::to_string(kT0 + 13 * 60'000'000'000LL));
  EXPECT_EQ(table.cell(1, "first_missing"), "14");
  EXPECT_EQ(table.cell(1, "last_missing"), "14");
  EXPECT_EQ(table.cell(1, "t_detected_utc").substr(0, 2), "20") << table.cell(1, "t_detected_utc");
  const auto json = mwd_log({path_, "--gaps", "--tool", "T1", "--format", "json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto parsed = nlohmann::json::parse(json.out);
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_EQ(parsed[1]["first_missing"], 14);
  EXPECT_EQ(parsed[1]["missing"], 1);
  // AND a tool without gaps lists none; --gaps with a time range is refused
  const auto none = mwd_log({path_, "--gaps", "--tool", "T2"});
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_EQ(parse_csv(none.out).rows.size(), 0u);
  EXPECT_EQ(mwd_log({path_, "--gaps", "--from", "2026-12-14"}).exit_code, 2);
}

TEST_F(MwdLogTest, reads_committed_rows_while_a_writer_holds_the_lock) {
  // GIVEN another connection in the middle of a write transaction (WAL: readers go on)
  RawDb writer(path_);
  writer.exec("BEGIN IMMEDIATE");
  writer.exec("DELETE FROM attitude");
  // WHEN exported THEN the committed rows are all there
  const auto result = mwd_log({path_, "--format", "json", "--busy-timeout-ms", "100"});
  writer.exec("ROLLBACK");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out).size(), 11u);
}

TEST_F(MwdLogTest, missing_store_exits_2_with_a_message_and_creates_nothing) {
  const std::string missing = dir_.file("missing.db");
  const auto result = mwd_log({missing});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("missing.db does not exist"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty());
  EXPECT_FALSE(std::filesystem::exists(missing));
}

TEST_F(MwdLogTest, bad_time_exits_2_naming_the_flag_and_the_text) {
  const auto result = mwd_log({path_, "--from", "2026-12-14T25:00:00Z"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--from: bad time '2026-12-14T25:00:00Z'"), std::string::npos)
      << result.err;
  EXPECT_TRUE(result.out.empty());
}

TEST_F(MwdLogTest, file_that_is_not_a_log_store_exits_2) {
  const std::string text_file = dir_.file("notes.txt");
  {
    std::ofstream out(text_file);
    out << "not a database, but long enough to fill the 100-byte header of an SQLite file; "
           "yes, it is quite long enough now\n";
  }
  const auto result = mwd_log({text_file});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("is not an SQLite database"), std::string::npos) << result.err;
}

TEST_F(MwdLogTest, unknown_format_and_missing_store_argument_exit_2) {
  EXPECT_EQ(mwd_log({path_, "--format", "xml"}).exit_code, 2);
  const auto none = mwd_log({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no log store given"), std::string::npos) << none.err;
}

TEST_F(MwdLogTest, help_and_version_exit_0) {
  const auto help = mwd_log({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--from"), std::string::npos);
  const auto version = mwd_log({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find(std::string("mwd-log ") + MWD_VERSION), std::string::npos);
}

TEST_F(MwdLogTest, config_file_sets_the_format_and_rejects_unknown_keys) {
  const std::string config = dir_.file("mwd-log.yaml");
  {
    std::ofstream out(config);
    out << "format: json\nstore: " << path_ << "\n";
  }
  const auto result = mwd_log({"--config", config, "--tool", "T2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out).size(), 1u);
  {
    std::ofstream out(config);
    out << "formt: json\n";
  }
  const auto bad = mwd_log({"--config", config, path_});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown key(s): formt"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace mwd::log_store
