// mwd-field as a real process: NOAA's test points in, the field out; bad rows flagged, never
// dropped; one point from flags; models built in or read from a file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "mwd/test/csv_table.hpp"
#include "mwd/test/process.hpp"

namespace mwd {
namespace {

test::ProcessResult field(const std::vector<std::string>& args, const std::string& input = {}) {
  std::vector<std::string> argv{MWD_FIELD_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv, input);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string report_table() {
  return read_file(std::string(MWD_REFS_DIR) + "/wmm/wmm2025_report_table.csv");
}

// A file in a fresh temporary directory, removed with it.
class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    char dir[] = "/tmp/mwd-field-XXXXXX";
    dir_ = ::mkdtemp(dir) ? dir : "";
    path_ = dir_ + "/model.cof";
    std::ofstream(path_) << text;
  }
  ~TempFile() {
    ::unlink(path_.c_str());
    ::rmdir(dir_.c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string dir_, path_;
};

// The report table's inputs: model (a column that only passes through) and the position.
std::string report_inputs(const test::CsvTable& table) {
  std::string text = "model,decimal_year,height_km,lat_deg,lon_deg\n";
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    for (const char* c : {"model", "decimal_year", "height_km", "lat_deg"}) {
      text += table.cell(row, c) + ",";
    }
    text += table.cell(row, "lon_deg") + "\n";
  }
  return text;
}

TEST(MwdFieldTest, the_report_table_matches_noaa_on_every_point) {
  // GIVEN the WMM2025 report's test points
  const test::CsvTable expected = test::parse_csv(report_table());
  ASSERT_EQ(expected.rows.size(), 12U);
  // WHEN mwd-field reads their inputs (default model)
  const auto result = field({}, report_inputs(expected));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const test::CsvTable out = test::parse_csv(result.out);
  // THEN every input column passes through, the field columns follow
  EXPECT_EQ(out.header, (std::vector<std::string>{"model", "decimal_year", "height_km", "lat_deg",
                                                  "lon_deg", "X_nT", "Y_nT", "Z_nT", "H_nT", "F_nT",
                                                  "I_deg", "D_deg", "GV_deg", "status"}));
  ASSERT_EQ(out.rows.size(), 12U);
  for (std::size_t row = 0; row < 12; ++row) {
    EXPECT_EQ(out.cell(row, "status"), "ok");
    EXPECT_EQ(out.cell(row, "model"), "WMM2025");
    // AND each published value is met within 0.3 nT and 0.01 degree
    for (const char* c : {"X_nT", "Y_nT", "Z_nT", "H_nT", "F_nT"}) {
      EXPECT_NEAR(out.number(row, c), expected.number(row, c), 0.3) << c << " row " << row;
    }
    for (const char* c : {"I_deg", "D_deg"}) {
      EXPECT_NEAR(out.number(row, c), expected.number(row, c), 0.01) << c << " row " << row;
    }
    // AND grid variation at +-80 degrees (D - lon north, D + lon south, lon 240 = -120), empty
    // on the equator
    const double lat = expected.number(row, "lat_deg");
    const double d = expected.number(row, "D_deg");
    if (lat == 0.0) {
      EXPECT_EQ(out.cell(row, "GV_deg"), "") << row;
    } else {
      EXPECT_NEAR(out.number(row, "GV_deg"), lat > 0 ? d : d - 120.0, 0.01) << row;
    }
  }
}

TEST(MwdFieldTest, bad_rows_are_flagged_with_their_reason_and_kept) {
  // GIVEN good rows among rows that cannot be evaluated
  const std::string input =
      "decimal_year,height_km,lat_deg,lon_deg,site\n"
      "2026.0,0,45,10,a\n"
      "2024.5,0,45,10,b\n"
      "2026.0,0,91,10,c\n"
      "2026.0,x,45,10,d\n"
      "2026.0,0,45\n"
      "2026.0,2000,45,10,f\n"
      "2026.0,0,-45,-170,g\n";
  // WHEN mwd-field reads them
  const auto result = field({}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const test::CsvTable out = test::parse_csv(result.out);
  // THEN every row is there, in order, each bad one with its reason and no numbers
  ASSERT_EQ(out.rows.size(), 7U);
  const std::string expected_status[] = {
      "ok",
      "bad_row: date 2024.5 is outside WMM-2025's validity window 2025 to 2030",
      "bad_row: latitude must be in [-90, 90] degrees",
      "bad_row: height_km: not a number: \"x\"",
      "bad_row: has 3 fields, the header has 5",
      "bad_row: height must be in [-10, 1000] km above the WGS-84 ellipsoid",
      "ok"};
  for (std::size_t row = 0; row < 7; ++row) {
    EXPECT_EQ(out.cell(row, "status"), expected_status[row]) << row;
    if (expected_status[row] != "ok") {
      EXPECT_EQ(out.cell(row, "F_nT"), "") << row;
    }
  }
  EXPECT_EQ(out.cell(1, "site"), "b");
  EXPECT_EQ(out.cell(4, "lat_deg"), "45");
  EXPECT_NE(result.err.find("mwd-field: line 3: date 2024.5 is outside"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("mwd-field: 5 bad row(s)"), std::string::npos) << result.err;
}

TEST(MwdFieldTest, wmm2020_is_selectable_and_keeps_its_own_window) {
  const std::string input =
      "decimal_year,height_km,lat_deg,lon_deg\n2024.5,0,45,10\n2026.0,0,45,10\n";
  // GIVEN --model wmm2020, WHEN a 2024 and a 2026 date are evaluated
  const auto result = field({"--model", "wmm2020"}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const test::CsvTable out = test::parse_csv(result.out);
  ASSERT_EQ(out.rows.size(), 2U);
  // THEN the first is in its window, the second is refused
  EXPECT_EQ(out.cell(0, "status"), "ok");
  EXPECT_EQ(out.cell(1, "status"),
            "bad_row: date 2026 is outside WMM-2020's validity window 2020 to 2025");
  // AND an unknown model name is a usage error
  const auto unknown = field({"--model", "igrf"}, input);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "mwd-field: unknown geomagnetic model 'igrf' (known: wmm2025, wmm2020)\n");
}

TEST(MwdFieldTest, one_point_from_flags_equals_its_csv_row) {
  // GIVEN a report test point given by flags, its date both ways and its height in metres
  for (const std::string date : {"2027.5", "2027-07-02"}) {
    const auto result =
        field({"--lat-deg", "-80", "--lon-deg", "240", "--height-m", "100000", "--date", date});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const test::CsvTable out = test::parse_csv(result.out);
    ASSERT_EQ(out.rows.size(), 1U);
    // THEN the published values (2027-07-02 is day 183 of 365: 2027.4986, 0.5 day earlier)
    EXPECT_NEAR(out.number(0, "X_nT"), 5984.0, 0.3);
    EXPECT_NEAR(out.number(0, "Y_nT"), 14760.1, 0.3);
    EXPECT_NEAR(out.number(0, "Z_nT"), -49317.7, 0.3);
    EXPECT_NEAR(out.number(0, "F_nT"), 51825.7, 0.3);
    EXPECT_NEAR(out.number(0, "I_deg"), -72.10, 0.01);
    EXPECT_NEAR(out.number(0, "D_deg"), 67.93, 0.01);
    EXPECT_NEAR(out.number(0, "height_km"), 100.0, 1e-9);
    EXPECT_EQ(out.cell(0, "status"), "ok");
  }
  // AND a bad date, a date outside the window and a missing flag are usage errors
  const auto bad_date = field({"--lat-deg", "10", "--lon-deg", "0", "--date", "2026-02-30"});
  EXPECT_EQ(bad_date.exit_code, 2);
  EXPECT_EQ(bad_date.err, "mwd-field: --date: no such date '2026-02-30'\n");
  const auto outside = field({"--lat-deg", "10", "--lon-deg", "0", "--date", "2031-01-01"});
  EXPECT_EQ(outside.exit_code, 2);
  EXPECT_EQ(outside.err,
            "mwd-field: date 2031 is outside WMM-2025's validity window 2025 to 2030\n");
  EXPECT_NE(field({"--lat-deg", "10", "--date", "2026.0"}).exit_code, 0);
}

TEST(MwdFieldTest, a_cof_file_is_read_and_a_bad_one_refused) {
  // GIVEN the installed WMM2025 file given with --cof
  const TempFile good(read_file(std::string(MWD_SOURCE_DIR) + "/deploy/wmm/WMM2025.COF"));
  const auto from_file = field({"--cof", good.path()}, report_table());
  const auto built_in = field({}, report_table());
  // THEN the output is the built-in model's
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_EQ(from_file.out, built_in.out);
  // AND a damaged file is refused with its line and fault
  const TempFile bad("2025.0 WMM-2025 11/13/2024\n 1 0 -29351.8 0.0 12.0\n");
  const auto refused = field({"--cof", bad.path()}, report_table());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.err, "mwd-field: " + bad.path() +
                             ":2: expected 'n m g h g_dot h_dot' (six numbers), got ' 1 0 "
                             "-29351.8 0.0 12.0'\n");
  // AND --cof with --model is a usage error
  EXPECT_NE(field({"--cof", good.path(), "--model", "wmm2020"}, report_table()).exit_code, 0);
}

TEST(MwdFieldTest, unusable_input_exits_2) {
  const auto empty = field({}, "");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_EQ(empty.err, "mwd-field: no input (a CSV header is expected on stdin)\n");
  const auto no_height = field({}, "decimal_year,lat_deg,lon_deg\n2026,1,2\n");
  EXPECT_EQ(no_height.exit_code, 2);
  EXPECT_EQ(no_height.err,
            "mwd-field: the header has no column height_km (needs "
            "decimal_year,height_km,lat_deg,lon_deg)\n");
}

}  // namespace
}  // namespace mwd
