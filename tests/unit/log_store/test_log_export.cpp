// mwd-log's time parsing and CSV/JSON formatting, without a process.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "export.hpp"
#include "iso_time.hpp"

namespace mwd::log_export {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class LogExportTest : public ::testing::Test {};

TEST_F(LogExportTest, parses_integer_ns_and_iso_8601_utc) {
  EXPECT_EQ(*parse_time_ns("0"), 0);
  EXPECT_EQ(*parse_time_ns("-1500"), -1500);
  EXPECT_EQ(*parse_time_ns("9223372036854775807"), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(*parse_time_ns("-9223372036854775808"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(*parse_time_ns("1970-01-01T00:00:00Z"), 0);
  // 2026-12-14 is day 20801 since the epoch (date -u -d 2026-12-14 +%s = 1797206400)
  EXPECT_EQ(*parse_time_ns("2026-12-14"), 1797206400LL * 1'000'000'000);
  EXPECT_EQ(*parse_time_ns("2026-12-14T10:00:00Z"), (1797206400LL + 36000) * 1'000'000'000);
  EXPECT_EQ(*parse_time_ns("2026-12-14T10:00:00.25Z"),
            (1797206400LL + 36000) * 1'000'000'000 + 250'000'000);
  EXPECT_EQ(*parse_time_ns("2024-02-29T23:59:59.000000001Z"), 1709251199LL * 1'000'000'000 + 1);
  EXPECT_EQ(*parse_time_ns("1969-12-31T23:59:59Z"), -1'000'000'000);
}

TEST_F(LogExportTest, rejects_malformed_or_out_of_range_times_naming_them) {
  for (const char* bad :
       {"", "abc", "12x", "2026-13-01T00:00:00Z", "2026-02-29T00:00:00Z", "2026-12-14T24:00:00Z",
        "2026-12-14T10:00:60Z", "2026-12-14T10:00:00", "2026-12-14T10:00:00+01:00",
        "2026-12-14T10:00Z", "2026-12-14T10:00:00.Z", "2026-12-14T10:00:00.1234567891Z",
        "2300-01-01T00:00:00Z", "9223372036854775808", "2026-1-14"}) {
    auto t = parse_time_ns(bad);
    EXPECT_FALSE(t.ok()) << "'" << bad << "' parsed as " << (t.ok() ? *t : 0);
    if (!t.ok()) {
      EXPECT_EQ(t.status().code(), core::StatusCode::kParseError);
      EXPECT_NE(t.status().message().find(std::string("'") + bad + "'"), std::string::npos);
    }
  }
}

TEST_F(LogExportTest, formats_utc_that_parses_back_exactly) {
  for (const std::int64_t t : {std::int64_t{0}, std::int64_t{-1}, std::int64_t{1797242400250000000},
                               std::int64_t{-86'400'000'000'001}}) {
    const std::string text = format_utc(t);
    auto back = parse_time_ns(text);
    ASSERT_TRUE(back.ok()) << text << ": " << back.status().message();
    EXPECT_EQ(*back, t) << text;
  }
  EXPECT_EQ(format_utc(1797242400250000000), "2026-12-14T10:00:00.250000000Z");
}

log_store::StoredAttitude sample_row() {
  log_store::StoredAttitude row;
  row.row_id = 7;
  row.t_logged_ns = 123;
  row.attitude.tool_id = "T,1";  // a comma: CSV must quote it
  row.attitude.sequence = 42;
  row.attitude.t_sample_ns = -5;
  row.attitude.inclination_deg = 0.1;
  row.attitude.azimuth_magnetic_deg = kNaN;
  row.attitude.toolface_deg = 359.99;
  row.attitude.toolface_kind = 1;
  row.attitude.qc = 0x100;
  row.attitude.model = "exact";
  row.attitude.reference_source = "wmm2025";
  return row;
}

TEST_F(LogExportTest, csv_has_header_and_empty_cells_for_undefined) {
  std::ostringstream out;
  auto writer = make_attitude_writer(ExportFormat::kCsv, out);
  writer->write(sample_row());
  writer->finish();
  const std::string expected =
      "row_id,tool_id,sequence,t_sample_ns,t_logged_ns,inclination_deg,azimuth_magnetic_deg,"
      "azimuth_true_deg,azimuth_grid_deg,toolface_deg,toolface_kind,gravity_toolface_deg,"
      "magnetic_toolface_deg,total_field_nT,total_gravity_g,dip_deg,qc,qc_flags,model,"
      "reference_source\n"
      "7,\"T,1\",42,-5,123,0.1,,,,359.99,magnetic,,,,,,256,azimuth_undefined,exact,wmm2025\n";
  EXPECT_EQ(out.str(), expected);
}

TEST_F(LogExportTest, json_is_an_array_of_objects_with_null_for_undefined) {
  std::ostringstream out;
  auto writer = make_attitude_writer(ExportFormat::kJson, out);
  writer->write(sample_row());
  writer->write(sample_row());
  writer->finish();
  const auto doc = nlohmann::json::parse(out.str());
  ASSERT_TRUE(doc.is_array());
  ASSERT_EQ(doc.size(), 2u);
  const auto& object = doc[0];
  EXPECT_EQ(object.size(), attitude_columns().size());
  EXPECT_EQ(object["tool_id"], "T,1");
  EXPECT_EQ(object["sequence"], 42);
  EXPECT_EQ(object["inclination_deg"].get<double>(), 0.1);
  EXPECT_TRUE(object["azimuth_magnetic_deg"].is_null());
  EXPECT_TRUE(object["dip_deg"].is_null());
  EXPECT_EQ(object["toolface_kind"], "magnetic");
  EXPECT_EQ(object["qc"], 256);
  EXPECT_EQ(object["qc_flags"], "azimuth_undefined");
  EXPECT_EQ(object["reference_source"], "wmm2025");
}

TEST_F(LogExportTest, empty_json_export_is_an_empty_array) {
  std::ostringstream out;
  make_attitude_writer(ExportFormat::kJson, out)->finish();
  EXPECT_EQ(nlohmann::json::parse(out.str()), nlohmann::json::array());
}

TEST_F(LogExportTest, unknown_format_is_rejected) {
  EXPECT_TRUE(parse_export_format("json").ok());
  EXPECT_FALSE(parse_export_format("xml").ok());
}

}  // namespace
}  // namespace mwd::log_export
