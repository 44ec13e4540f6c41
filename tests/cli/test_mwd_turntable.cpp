// mwd-turntable as a real process: the report shows the paper's findings.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "mwd/test/process.hpp"

namespace mwd {
namespace {

// The value in the named column of the summary row of a model, in the first table after
// `section_marker`.
double summary_value(const std::string& text, const std::string& section_marker,
                     const std::string& model, int column) {
  const std::size_t section = text.find(section_marker);
  EXPECT_NE(section, std::string::npos) << section_marker;
  const std::size_t summary = text.find("| model | azimuth span", section);
  const std::size_t row = text.find("\n| " + model + " |", summary);
  EXPECT_NE(row, std::string::npos) << model;
  std::string line = text.substr(row + 1, text.find('\n', row + 1) - row - 1);
  std::vector<std::string> cells;
  std::size_t start = 1;
  for (std::size_t bar; (bar = line.find('|', start)) != std::string::npos; start = bar + 1) {
    cells.push_back(line.substr(start, bar - start));
  }
  return std::stod(cells.at(column));
}

TEST(MwdTurntableTest, spin_test_shows_eq3_sweeping_the_circle_and_exact_holding_still) {
  const auto result = test::run_process({MWD_TURNTABLE_BIN, "--section", "spin"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string noise_free = "noise-free sensors.";
  // Azimuth span over the spin (column 1): eq3 covers nearly the whole circle.
  EXPECT_GT(summary_value(result.out, noise_free, "eq3", 1), 340.0);
  EXPECT_LT(summary_value(result.out, noise_free, "exact", 1), 1e-3);
  EXPECT_LT(summary_value(result.out, noise_free, "paper-corrected", 1), 1e-3);
  // The paper's eq. 14 at 30 deg inclination and dip 60: several degrees off (column 2).
  const double paper_error = summary_value(result.out, noise_free, "paper", 2);
  EXPECT_GT(paper_error, 2.0);
  EXPECT_LT(paper_error, 10.0);
  // With the sensors' errors the exact model stays within about a degree and a half.
  EXPECT_LT(summary_value(result.out, "HMC5843 errors.", "exact", 2), 2.0);
}

TEST(MwdTurntableTest, grid_covers_every_model_and_band) {
  const auto result =
      test::run_process({MWD_TURNTABLE_BIN, "--section", "grid", "--grid-step-deg", "15"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* model : {"exact", "paper", "paper-corrected", "eq3"}) {
    EXPECT_NE(result.out.find(std::string("| ") + model + " | 0–180 |"), std::string::npos)
        << model;
  }
  EXPECT_NE(result.out.find("| exact | 0–180 | 0.000 | 0.000 | 0.000 | 0.000 | 0.000 | 0.000 |"),
            std::string::npos);
  // Hemisphere from dip: never wrong without saying so, noise-free or noisy.
  std::size_t unflagged_lines = 0;
  for (std::size_t at = 0;
       (at = result.out.find(" 0 wrong and not flagged", at)) != std::string::npos; ++at) {
    ++unflagged_lines;
  }
  EXPECT_EQ(unflagged_lines, 2u);
}

// The cells of the station table's row for an inclination band ("30–60", "≥ 5 (all)").
std::vector<double> station_row(const std::string& text, const std::string& band) {
  const std::size_t row = text.find("\n| " + band + " |");
  EXPECT_NE(row, std::string::npos) << band;
  const std::string line = text.substr(row + 1, text.find('\n', row + 1) - row - 1);
  std::vector<double> cells;
  std::size_t start = line.find('|', 1) + 1;
  for (std::size_t bar; (bar = line.find('|', start)) != std::string::npos; start = bar + 1) {
    cells.push_back(std::stod(line.substr(start, bar - start)));
  }
  return cells;  // stations, inc RMS, P99.7, max, azi RMS, P99.7, max, interfered P99.7, max,
                 // after MSA P99.7, max
}

TEST(MwdTurntableTest, station_grid_shows_msa_taking_the_interference_out) {
  // GIVEN the station grid with 500 nT / 0.5 % axial interference
  const auto result = test::run_process({MWD_TURNTABLE_BIN, "--section", "station"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // THEN away from vertical and horizontal MSA brings the azimuth error (P99.7) back within
  // 10 % of the calibrated tool's own, where interference had made it 1.5 times worse or more
  for (const std::string band : {"10–30", "30–60", "60–90", "120–150"}) {
    const auto cells = station_row(result.out, band);
    ASSERT_EQ(cells.size(), 11u) << band;
    EXPECT_LT(cells[9], 1.1 * cells[5]) << band;
  }
  for (const std::string band : {"30–60", "60–90", "120–150"}) {
    const auto cells = station_row(result.out, band);
    EXPECT_GT(cells[7], 1.5 * cells[5]) << band;
  }
  EXPECT_NE(result.out.find("MSA from a run of 40 stations"), std::string::npos);
}

TEST(MwdTurntableTest, rejects_bad_options) {
  EXPECT_NE(test::run_process({MWD_TURNTABLE_BIN, "--spin-inc-deg", "200"}).exit_code, 0);
  EXPECT_NE(test::run_process({MWD_TURNTABLE_BIN, "--section", "nope"}).exit_code, 0);
}

}  // namespace
}  // namespace mwd
