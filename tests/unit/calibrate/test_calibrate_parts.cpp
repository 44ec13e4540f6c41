// The parts of mwd-calibrate: CSV reading, coverage and its hints, operator input, config.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sstream>

#include "calibrate_config.hpp"
#include "calibrate_test_support.hpp"
#include "coverage.hpp"
#include "mwd/core/mag_calibration.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "procedures.hpp"
#include "sample_sources.hpp"

namespace mwd::calibrate {
namespace {

// ---- CSV ----------------------------------------------------------------------------------

TEST(SampleCsvTest, reads_counts_and_steps_from_columns_in_any_order) {
  std::istringstream in("hz,step,ay_deg,hx,hy\n3,x_north,0.5,1,2\n-6,x_south,0.1,-4,-5\n");
  auto csv = read_sample_csv(in, "in");
  ASSERT_TRUE(csv.ok()) << csv.status().message();
  ASSERT_EQ(csv->samples.size(), 2u);
  EXPECT_TRUE(csv->has_step_column);
  EXPECT_EQ(csv->samples[0].mag_counts, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(csv->samples[1].mag_counts, Eigen::Vector3d(-4, -5, -6));
  EXPECT_EQ(csv->samples[1].step, "x_south");
  EXPECT_EQ(csv->samples[1].line, 3u);
  EXPECT_EQ(csv->rows_rejected, 0u);
}

TEST(SampleCsvTest, rejects_and_counts_bad_rows_and_keeps_the_good_ones) {
  std::istringstream in("hx,hy,hz\n1,2,3\nabc,2,3\n1,nan,3\n-4096,0,0\n1,2\n\"unterminated,1,1\n");
  auto csv = read_sample_csv(in, "in");
  ASSERT_TRUE(csv.ok());
  ASSERT_EQ(csv->samples.size(), 1u);
  EXPECT_EQ(csv->rows_rejected, 5u);
  ASSERT_GE(csv->rejections.size(), 4u);
  EXPECT_NE(csv->rejections[0].find("line 3: hx"), std::string::npos) << csv->rejections[0];
  EXPECT_NE(csv->rejections[1].find("line 4: hy is not finite"), std::string::npos);
  EXPECT_NE(csv->rejections[2].find("overflow code"), std::string::npos);
  EXPECT_NE(csv->rejections[3].find("line 6: 2 fields"), std::string::npos);
}

TEST(SampleCsvTest, refuses_a_header_without_hx_hy_hz) {
  std::istringstream in("hx,hy,bz\n1,2,3\n");
  auto csv = read_sample_csv(in, "f.csv");
  ASSERT_FALSE(csv.ok());
  EXPECT_EQ(csv.status().code(), core::StatusCode::kParseError);
  EXPECT_NE(csv.status().message().find("f.csv: the header has no column 'hz'"), std::string::npos);
}

TEST(SampleCsvTest, a_missing_file_is_an_io_error) {
  auto csv = read_sample_csv_file("/nonexistent/samples.csv");
  ASSERT_FALSE(csv.ok());
  EXPECT_EQ(csv.status().code(), core::StatusCode::kIoError);
}

// ---- Coverage -----------------------------------------------------------------------------

TEST(CoverageTest, agrees_with_the_core_and_names_the_sectors_not_seen) {
  // GIVEN samples along +X, -Y and the +X+Y+Z diagonal around a centre
  const Eigen::Vector3d centre(10, -5, 15);
  const std::vector<Eigen::Vector3d> samples = {centre + Eigen::Vector3d(600, 0, 0),
                                                centre + Eigen::Vector3d(0, -600, 0),
                                                centre + Eigen::Vector3d(350, 340, 360)};
  // WHEN the coverage is measured from that centre
  const CoverageView view = coverage_view(samples, centre);
  // THEN it equals the core's, and the three sectors are not among the missing
  EXPECT_DOUBLE_EQ(view.coverage, core::orientation_coverage(samples, centre));
  EXPECT_EQ(view.sectors_covered, 3u);
  ASSERT_EQ(view.missing.size(), 23u);
  for (const char* seen : {"+X", "-Y", "+X+Y+Z"}) {
    EXPECT_EQ(std::count(view.missing.begin(), view.missing.end(), seen), 0) << seen;
  }
  // AND the faces come first in the hints: the easiest directions to reach
  EXPECT_EQ(view.missing[0], "-X");
  EXPECT_EQ(view.missing[3], "+Y");
  EXPECT_EQ(view.missing.back(), "+X+Y-Z");
}

TEST(CoverageTest, sector_labels_follow_the_core_order) {
  const auto& labels = sector_labels();
  ASSERT_EQ(labels.size(), kSectorCount);
  EXPECT_EQ(labels.front(), "-X-Y-Z");
  EXPECT_EQ(labels[4], "-X");
  EXPECT_EQ(labels.back(), "+X+Y+Z");
}

TEST(CoverageTest, centre_estimate_finds_the_hard_iron_once_samples_spread) {
  const auto rows = test::ellipsoid_rows(100, test::iron_errors());
  const Eigen::Vector3d centre = estimate_centre(rows.counts);
  const Eigen::Vector3d expected = test::iron_errors().hard_iron_nT * test::kCountsPerNt;
  EXPECT_LT((centre - expected).norm(), 1.0);
}

TEST(CoverageTest, ellipsoid_fit_of_too_few_samples_keeps_a_coverage_view) {
  const auto rows = test::ellipsoid_rows(10, test::iron_errors());
  CalibrateConfig config;
  const EllipsoidOutcome outcome = fit_ellipsoid_samples(rows.counts, config, 1300.0);
  ASSERT_FALSE(outcome.fit.ok());
  EXPECT_EQ(outcome.fit.status().code(), core::StatusCode::kInsufficientData);
  EXPECT_GT(outcome.coverage.sectors_covered, 0u);
  EXPECT_FALSE(outcome.field_from_gain_nT.has_value());
}

// ---- Turntable pieces ---------------------------------------------------------------------

TEST(TurntableStepsTest, extremes_take_each_axis_own_component_at_its_steps) {
  TurntableReadings readings;
  for (std::size_t i = 0; i < kTurntableStepCount; ++i) {
    readings[i].mean_counts = Eigen::Vector3d(100.0 + i, 200.0 + i, 300.0 + i);
  }
  const auto e = extremes_from(readings);
  EXPECT_EQ(e.x_max, 100.0);
  EXPECT_EQ(e.x_min, 101.0);
  EXPECT_EQ(e.y_max, 202.0);
  EXPECT_EQ(e.y_min, 203.0);
  EXPECT_EQ(e.z_max, 304.0);
  EXPECT_EQ(e.z_min, 305.0);
}

TEST(TurntableStepsTest, average_gives_mean_and_sample_standard_deviation) {
  const StepReading r = average({{1, 0, 10}, {3, 0, 10}, {5, 0, 10}});
  EXPECT_EQ(r.count, 3u);
  EXPECT_DOUBLE_EQ(r.mean_counts.x(), 3.0);
  EXPECT_DOUBLE_EQ(r.sd_counts.x(), 2.0);
  EXPECT_DOUBLE_EQ(r.sd_counts.z(), 0.0);
}

TEST(TurntableStepsTest, simulated_turntable_attitudes_point_each_axis_along_the_horizontal_field) {
  // The test data's attitudes: an axis pointed to north reads +Bh, to south -Bh.
  const double bh = 50000.0 * std::cos(60.0 * M_PI / 180.0);
  for (std::size_t step = 0; step < 6; ++step) {
    const Eigen::Vector3d b =
        core::forward_model(test::turntable_attitude(step), test::test_earth()).field_nT;
    EXPECT_NEAR(b(static_cast<Eigen::Index>(step / 2)), step % 2 == 0 ? bh : -bh, 1e-6)
        << test::kStepNames[step];
  }
}

// ---- Operator input -----------------------------------------------------------------------

TEST(FdLineInputTest, reads_lines_from_a_pipe_then_the_last_unterminated_one_then_end) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const std::string text = "first\r\n\nlast";
  ASSERT_EQ(write(fds[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  FdLineInput input(fds[0]);
  std::string line;
  // Nothing closed yet: the unterminated "last" waits for more and the read times out.
  EXPECT_EQ(input.read_line(line, std::chrono::milliseconds(0)), LineInput::Status::kLine);
  EXPECT_EQ(line, "first");
  EXPECT_EQ(input.read_line(line, std::chrono::milliseconds(0)), LineInput::Status::kLine);
  EXPECT_EQ(line, "");
  EXPECT_EQ(input.read_line(line, std::chrono::milliseconds(0)), LineInput::Status::kTimeout);
  close(fds[1]);
  EXPECT_EQ(input.read_line(line, std::chrono::milliseconds(1000)), LineInput::Status::kLine);
  EXPECT_EQ(line, "last");
  EXPECT_EQ(input.read_line(line, std::chrono::milliseconds(1000)), LineInput::Status::kEnd);
  close(fds[0]);
}

// ---- Config -------------------------------------------------------------------------------

TEST(CalibrateConfigTest, reads_the_calibrate_section) {
  auto yaml = runtime::parse_yaml_text(
      "tool: T3\nmethod: turntable\nper_step: 12\nref_field_nt: 48000\nref_dip_deg: 55.5\n"
      "min_coverage_pct: 70\noutput: cal.json\npublish_wait_s: 0\n",
      "test");
  ASSERT_TRUE(yaml.ok());
  CalibrateConfig config;
  ASSERT_TRUE(read_calibrate_config(*yaml, config, "c").ok());
  EXPECT_EQ(config.tool_id, "T3");
  EXPECT_EQ(config.method, Method::kTurntable);
  EXPECT_EQ(config.per_step, 12u);
  EXPECT_EQ(config.ref_field_nT, 48000.0);
  EXPECT_EQ(config.ref_dip_deg, 55.5);
  EXPECT_EQ(config.min_coverage_pct, 70.0);
  EXPECT_EQ(config.output_path, "cal.json");
  EXPECT_EQ(config.publish_wait_s, 0.0);
  EXPECT_TRUE(validate_calibrate_config(config).ok());
  EXPECT_NEAR(*horizontal_field_nT(config), 48000.0 * std::cos(55.5 * M_PI / 180.0), 1e-9);
}

TEST(CalibrateConfigTest, rejects_unknown_keys_negative_counts_and_unknown_methods) {
  CalibrateConfig config;
  for (const char* text : {"sampels: 10\n", "samples: -3\n", "method: spin\n", "seconds: x\n"}) {
    auto yaml = runtime::parse_yaml_text(text, "test");
    ASSERT_TRUE(yaml.ok());
    const auto status = read_calibrate_config(*yaml, config, "c");
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << text;
  }
}

TEST(CalibrateConfigTest, validation_names_the_contradiction) {
  CalibrateConfig config;
  config.csv_path = "x.csv";
  config.method = Method::kTurntable;
  config.ref_field_nT = 50000.0;
  EXPECT_NE(validate_calibrate_config(config).message().find("needs both --ref-field-nt"),
            std::string::npos);
  config = {};
  EXPECT_NE(validate_calibrate_config(config).message().find("--tool is required"),
            std::string::npos);
  config.tool_id = "T";
  config.seconds = 10.0;
  EXPECT_TRUE(validate_calibrate_config(config).ok());
  config.csv_path = "x.csv";
  EXPECT_NE(validate_calibrate_config(config).message().find("--seconds applies to samples from"),
            std::string::npos);
  config = {};
  config.csv_path = "x.csv";
  config.publish = true;
  EXPECT_NE(validate_calibrate_config(config).message().find("--publish needs --tool"),
            std::string::npos);
}

}  // namespace
}  // namespace mwd::calibrate
