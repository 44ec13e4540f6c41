// mwd-solve as a real process: CSV in on stdin, CSV out, diagnostics on stderr.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "mwd/common/calibration_file.hpp"
#include "mwd/core/angles.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/test/csv_table.hpp"
#include "mwd/test/process.hpp"

namespace mwd {
namespace {

using Table = mwd::test::CsvTable;
using mwd::test::parse_csv;

std::string fixed(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9f", value);
  return buffer;
}

test::ProcessResult solve(const std::vector<std::string>& args, const std::string& input) {
  std::vector<std::string> argv{MWD_SOLVE_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv, input);
}

class MwdSolveTest : public ::testing::Test {};

TEST_F(MwdSolveTest, solves_the_public_reference_vectors) {
  // GIVEN the ISCWSA-convention reference vectors as accelerometer CSV
  std::ifstream ref(std::string(MWD_REFS_DIR) + "/attitude_vectors_iscwsa_convention_DERIVED.csv");
  ASSERT_TRUE(ref);
  std::string line;
  std::getline(ref, line);
  std::string input = "case,gx,gy,gz,hx,hy,hz\n";
  std::vector<std::vector<double>> expected;
  while (std::getline(ref, line)) {
    std::istringstream ss(line);
    std::vector<double> v;
    std::string cell;
    for (int c = 0; c < 11 && std::getline(ss, cell, ','); ++c) v.push_back(std::stod(cell));
    input += std::to_string(static_cast<int>(v[0])) + "," + fixed(v[5]) + "," + fixed(v[6]) + "," +
             fixed(v[7]) + "," + fixed(v[8]) + "," + fixed(v[9]) + "," + fixed(v[10]) + "\n";
    expected.push_back(v);
  }
  // WHEN mwd-solve reads it
  const auto result = solve({}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN every row carries the published angles
  ASSERT_EQ(out.rows.size(), expected.size());
  EXPECT_EQ(out.header.front(), "case");
  EXPECT_EQ(out.header.back(), "qc");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& v = expected[i];
    EXPECT_EQ(out.cell(i, "case"), std::to_string(static_cast<int>(v[0])));
    EXPECT_NEAR(out.number(i, "inc_deg"), v[1], 1e-4) << i;
    if (v[1] == 0.0) {
      EXPECT_EQ(out.cell(i, "azi_mag_deg"), "");  // undefined is empty, never zero
      EXPECT_EQ(out.cell(i, "gtf_deg"), "");
      EXPECT_NE(out.cell(i, "qc").find("azimuth_undefined"), std::string::npos);
    } else {
      EXPECT_NEAR(core::angle_difference_deg(out.number(i, "azi_mag_deg"), v[2]), 0.0, 1e-4) << i;
      EXPECT_NEAR(core::angle_difference_deg(out.number(i, "gtf_deg"), v[3]), 0.0, 1e-4) << i;
    }
    EXPECT_NEAR(core::angle_difference_deg(out.number(i, "mtf_deg"), v[4]), 0.0, 1e-4) << i;
    EXPECT_EQ(out.cell(i, "tf_kind"), v[1] < 2.0 ? "magnetic" : "gravity") << i;
  }
}

TEST_F(MwdSolveTest, passes_other_columns_through_and_solves_inclinometer_rows) {
  // GIVEN simulated inclinometer readings with extra columns before, between and after
  core::SensorSimulator sim({}, {});
  std::string input = "note,ax_deg,ay_deg,depth,hx,hy,hz,tail\n";
  std::vector<core::TrueAttitude> truths;
  int n = 0;
  for (double inc : {0.5, 1.9, 2.1, 10.0, 45.0, 89.9}) {
    for (double az : {0.0, 90.0, 359.9}) {
      const core::TrueAttitude t{inc, az, 30.0};
      const auto s = sim.sample(t);
      input += "\"row, " + std::to_string(n) + "\"," + fixed(s.inclinometer.alpha_x_deg) + "," +
               fixed(s.inclinometer.alpha_y_deg) + ",12" + std::to_string(n) + "," +
               fixed(s.field_nT.x()) + "," + fixed(s.field_nT.y()) + "," + fixed(s.field_nT.z()) +
               ",x\n";
      truths.push_back(t);
      ++n;
    }
  }
  const auto result = solve({}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const Table out = parse_csv(result.out);
  ASSERT_EQ(out.rows.size(), truths.size());
  EXPECT_EQ(out.header.size(), 8u + 11u);
  for (std::size_t i = 0; i < truths.size(); ++i) {
    EXPECT_EQ(out.cell(i, "note"), "row, " + std::to_string(i));
    EXPECT_EQ(out.cell(i, "depth"), "12" + std::to_string(i));
    EXPECT_EQ(out.cell(i, "tail"), "x");
    EXPECT_NEAR(out.number(i, "inc_deg"), truths[i].inclination_deg, 1e-4);
    EXPECT_NEAR(
        core::angle_difference_deg(out.number(i, "azi_mag_deg"), truths[i].azimuth_magnetic_deg),
        0.0, 2e-3);
    EXPECT_EQ(out.cell(i, "qc"), "ok");
  }
}

TEST_F(MwdSolveTest, reports_a_malformed_row_and_keeps_going) {
  const std::string input =
      "ax_deg,ay_deg,hx,hy,hz\n"
      "10,5,20000,1000,40000\n"
      "10,5,abc,1000,40000\n"
      "10,5,20000\n"
      "nan,5,20000,1000,40000\n"
      "\"unterminated,5,20000,1000,40000\n";
  const auto result = solve({}, input);
  EXPECT_EQ(result.exit_code, 0);
  const Table out = parse_csv(result.out);
  ASSERT_EQ(out.rows.size(), 5u);
  EXPECT_EQ(out.cell(0, "qc"), "ok");
  EXPECT_NE(out.cell(1, "qc").find("malformed_row"), std::string::npos);
  EXPECT_NE(out.cell(1, "qc").find("hx"), std::string::npos);
  EXPECT_EQ(out.cell(1, "inc_deg"), "");
  EXPECT_EQ(out.cell(1, "hx"), "abc");  // input passes through unchanged
  EXPECT_NE(out.cell(2, "qc").find("malformed_row"), std::string::npos);
  EXPECT_EQ(out.cell(3, "qc"), "non_finite");  // a NaN is a reading, flagged, not a parse error
  EXPECT_EQ(out.cell(3, "inc_deg"), "");
  EXPECT_NE(out.cell(4, "qc").find("malformed_row"), std::string::npos);
  EXPECT_NE(result.err.find("line 3:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line 4:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line 6:"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("line 5:"), std::string::npos) << result.err;
}

TEST_F(MwdSolveTest, solves_each_row_on_its_own) {
  // 1.9 then 2.1 deg: a stream would hold magnetic toolface at 2.1 (hysteresis); rows do not.
  std::string input = "gx,gy,gz,hx,hy,hz\n";
  for (double inc : {1.9, 2.1, 1.9}) {
    const auto v = core::forward_model({inc, 10.0, 20.0}, {});
    input += fixed(v.gravity_g.x()) + "," + fixed(v.gravity_g.y()) + "," + fixed(v.gravity_g.z()) +
             "," + fixed(v.field_nT.x()) + "," + fixed(v.field_nT.y()) + "," +
             fixed(v.field_nT.z()) + "\n";
  }
  const auto result = solve({}, input);
  const Table out = parse_csv(result.out);
  ASSERT_EQ(out.rows.size(), 3u);
  EXPECT_EQ(out.cell(0, "tf_kind"), "magnetic");
  EXPECT_EQ(out.cell(1, "tf_kind"), "gravity");
  EXPECT_NEAR(out.number(1, "tf_deg"), 20.0, 1e-3);
  EXPECT_EQ(out.rows[0], out.rows[2]);
}

TEST_F(MwdSolveTest, applies_model_reference_and_azimuth_corrections) {
  const std::string input = "ax_deg,ay_deg,hx,hy,hz\n30,30,20000,1000,40000\n";
  auto result = solve({"--model", "paper"}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NEAR(parse_csv(result.out).number(0, "inc_deg"), 42.4264, 1e-4);  // eq. 4
  result = solve({}, input);
  const Table exact = parse_csv(result.out);
  EXPECT_NEAR(exact.number(0, "inc_deg"), 45.0, 1e-4);
  result = solve({"--declination-deg", "-4", "--convergence-deg", "1.5", "--ref-field-nt", "50000",
                  "--ref-dip-deg", "60"},
                 input);
  const Table corrected = parse_csv(result.out);
  const double mag = corrected.number(0, "azi_mag_deg");
  EXPECT_NEAR(core::angle_difference_deg(corrected.number(0, "azi_true_deg"), mag - 4.0), 0, 1e-3);
  EXPECT_NEAR(core::angle_difference_deg(corrected.number(0, "azi_grid_deg"), mag - 5.5), 0, 1e-3);
  EXPECT_NE(corrected.cell(0, "qc").find("total_field_out_of_tolerance"), std::string::npos);
}

TEST_F(MwdSolveTest, takes_the_reference_from_wmm_at_the_site_and_date) {
  // GIVEN NOAA's first WMM2025 test point (2025.0, surface, 80 N 0 E) and a tool in its field
  std::ifstream table(std::string(MWD_REFS_DIR) + "/wmm/wmm2025_report_table.csv");
  ASSERT_TRUE(table);
  std::string header, first;
  std::getline(table, header);
  std::getline(table, first);
  const Table noaa = parse_csv(header + "\n" + first + "\n");
  ASSERT_EQ(noaa.cell(0, "lat_deg"), "80.0");
  ASSERT_EQ(noaa.cell(0, "decimal_year"), "2025.0");
  const auto v = core::forward_model({30.0, 70.0, 10.0},
                                     {noaa.number(0, "F_nT"), noaa.number(0, "I_deg"), 1.0});
  const std::string input = "gx,gy,gz,hx,hy,hz\n" + fixed(v.gravity_g.x()) + "," +
                            fixed(v.gravity_g.y()) + "," + fixed(v.gravity_g.z()) + "," +
                            fixed(v.field_nT.x()) + "," + fixed(v.field_nT.y()) + "," +
                            fixed(v.field_nT.z()) + "\n";
  const std::vector<std::string> site{
      "--ref-model",         "wmm2025", "--ref-latitude-deg", "80",
      "--ref-longitude-deg", "0",       "--ref-date",         "2025-01-01"};
  // WHEN solved with the model's reference there
  auto result = solve(site, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN true = magnetic + NOAA's declination, field and dip pass QC, and the row says wmm2025
  EXPECT_NEAR(out.number(0, "azi_mag_deg"), 70.0, 1e-3);
  EXPECT_NEAR(core::angle_difference_deg(out.number(0, "azi_true_deg"), 70.0),
              noaa.number(0, "D_deg"), 0.01);
  EXPECT_EQ(out.cell(0, "qc"), "ok");
  EXPECT_EQ(out.header.back(), "ref_source");
  EXPECT_EQ(out.cell(0, "ref_source"), "wmm2025");
  // AND a typed declination overrides the model's
  std::vector<std::string> typed = site;
  typed.insert(typed.end(), {"--declination-deg", "2"});
  result = solve(typed, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NEAR(core::angle_difference_deg(parse_csv(result.out).number(0, "azi_true_deg"), 72.0), 0,
              1e-3);
  // AND a date outside the model's window, or a site without longitude, is refused
  std::vector<std::string> late = site;
  late.back() = "2031-01-01";
  result = solve(late, input);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("2025.00 to 2030.00"), std::string::npos) << result.err;
  result = solve({"--ref-model", "wmm2025", "--ref-latitude-deg", "80"}, input);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("longitude_deg"), std::string::npos) << result.err;
}

TEST_F(MwdSolveTest, maps_raw_counts_with_a_calibration_file) {
  // GIVEN a calibration for an HMC5843 at 1300 counts/gauss with a hard-iron offset
  core::MagCalibration calibration = core::MagCalibration::from_gain(1300.0);
  calibration.offset_counts = {40.0, -25.0, 10.0};
  const std::string path = ::testing::TempDir() + "mwd_solve_calibration.json";
  ASSERT_TRUE(common::save_calibration_file(path, calibration).ok());
  const auto v = core::forward_model({30.0, 70.0, 10.0}, {});
  const Eigen::Vector3d counts = v.field_nT * 1300.0 / 1e5 + calibration.offset_counts;
  const std::string input = "gx,gy,gz,hx,hy,hz\n" + fixed(v.gravity_g.x()) + "," +
                            fixed(v.gravity_g.y()) + "," + fixed(v.gravity_g.z()) + "," +
                            fixed(counts.x()) + "," + fixed(counts.y()) + "," + fixed(counts.z()) +
                            "\n";
  // WHEN solved with it THEN the field and azimuth are those of the true field
  const auto result = solve({"--calibration", path}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  EXPECT_NEAR(out.number(0, "azi_mag_deg"), 70.0, 1e-3);
  EXPECT_NEAR(out.number(0, "btotal"), 50000.0, 0.1);
  // AND a missing calibration file is an error, not a silent identity
  const auto missing = solve({"--calibration", path + ".missing"}, input);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find(".missing"), std::string::npos) << missing.err;
  std::remove(path.c_str());
}

TEST_F(MwdSolveTest, refuses_unusable_input_with_a_clear_message) {
  auto result = solve({}, "");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("no input"), std::string::npos) << result.err;
  result = solve({}, "ax_deg,ay_deg,hx,hy\n1,2,3,4\n");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("hz"), std::string::npos) << result.err;
  result = solve({}, "a,b,c\n");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("ax_deg"), std::string::npos) << result.err;
  result = solve({"--model", "best"}, "ax_deg,ay_deg,hx,hy,hz\n");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("best"), std::string::npos) << result.err;
  result = solve({"--incl-mounting", "+x,+x,+z"}, "ax_deg,ay_deg,hx,hy,hz\n");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(solve({"--help"}, "").exit_code, 0);
}

}  // namespace
}  // namespace mwd
