// The calibration procedures through run_calibration, on CSV files made with the sensor
// simulator and on an in-process bus: real files, no DDS.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <Eigen/LU>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate_run.hpp"
#include "calibrate_test_support.hpp"
#include "mwd/common/calibration_file.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::calibrate {
namespace {

using test::kCountsPerNt;
using test::write_file;

class CalibrateRunTest : public ::testing::Test {
 protected:
  int run(const CalibrateConfig& config, SampleSource* live = nullptr,
          transport::MessageBus* bus = nullptr, const std::string& answers = {}) {
    out_.str({});
    err_.str({});
    std::istringstream answer_stream(answers);
    StreamLineInput lines(answer_stream);
    RunContext context(out_, err_, logger_);
    context.live_source = live;
    context.bus = bus;
    context.operator_input = &lines;
    context.now_ns = [] { return std::int64_t{1234567890}; };
    return run_calibration(config, context);
  }

  CalibrateConfig csv_config(const std::string& csv_text) {
    write_file(dir_.file("samples.csv"), csv_text);
    CalibrateConfig config;
    config.csv_path = dir_.file("samples.csv");
    return config;
  }

  test::TempDir dir_;
  std::ostringstream out_, err_;
  std::shared_ptr<spdlog::logger> logger_ =
      std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
};

// ---- Ellipsoid ----------------------------------------------------------------------------

TEST_F(CalibrateRunTest, ellipsoid_recovers_hard_iron_within_one_count_and_maps_to_the_field) {
  // GIVEN 300 orientations of a tool with known hard and soft iron, noise and quantisation
  const auto errors = test::iron_errors();
  const auto rows = test::ellipsoid_rows(300, errors);
  CalibrateConfig config = csv_config(rows.csv);
  config.ref_field_nT = 50000.0;
  config.output_path = dir_.file("cal.json");
  config.json = true;

  // WHEN it is calibrated by the ellipsoid fit
  ASSERT_EQ(run(config), kExitOk) << err_.str();

  // THEN the offsets are the hard iron in counts, within one count
  auto saved = common::load_calibration_file(config.output_path);
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  const Eigen::Vector3d expected_offset = errors.hard_iron_nT * kCountsPerNt;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(saved->offset_counts(axis), expected_offset(axis), 1.0) << "axis " << axis;
  }
  // AND every corrected sample is within 50 nT RMS of the true field, in magnitude and as a
  // vector (a symmetric soft iron leaves no rotation to the fit)
  double magnitude_sq = 0.0, vector_sq = 0.0;
  for (std::size_t i = 0; i < rows.counts.size(); ++i) {
    const Eigen::Vector3d corrected = saved->apply(rows.counts[i]);
    magnitude_sq += std::pow(corrected.norm() - 50000.0, 2);
    vector_sq += (corrected - rows.true_field_nT[i]).squaredNorm();
  }
  const auto n = static_cast<double>(rows.counts.size());
  EXPECT_LT(std::sqrt(magnitude_sq / n), 50.0);
  EXPECT_LT(std::sqrt(vector_sq / n), 80.0);  // three axes of ~25 nT quantisation + noise
  // AND the JSON report says so with the same figures
  const auto report = nlohmann::json::parse(out_.str());
  EXPECT_EQ(report["result"], "ok");
  EXPECT_EQ(report["sample_count"], 300);
  EXPECT_LT(report["residual_rms_nT"].get<double>(), 50.0);
  EXPECT_GT(report["residual_rms_nT"].get<double>(), 5.0);  // quantisation is there
  EXPECT_DOUBLE_EQ(report["field_nT"].get<double>(), 50000.0);
  EXPECT_GT(report["coverage_pct"].get<double>(), 99.0);
  EXPECT_EQ(report["output"], config.output_path);
  EXPECT_EQ(report["calibration"]["method"], "ellipsoid");
}

TEST_F(CalibrateRunTest, ellipsoid_reports_the_field_the_sensor_gain_gives_beside_the_reference) {
  // GIVEN samples of a tool whose soft iron enlarges the field by about 1 % on average, and a
  // reference 2000 nT above the simulated field
  const auto rows = test::ellipsoid_rows(200, test::iron_errors());
  CalibrateConfig config = csv_config(rows.csv);
  config.ref_field_nT = 52000.0;
  config.json = true;

  // WHEN it is calibrated
  ASSERT_EQ(run(config), kExitOk) << err_.str();

  // THEN the calibration maps to the reference, and the gain's field is the sensed one
  const auto report = nlohmann::json::parse(out_.str());
  EXPECT_DOUBLE_EQ(report["field_nT"].get<double>(), 52000.0);
  const double from_gain = report["field_from_gain_nT"].get<double>();
  const double soft_iron_mean = std::cbrt(test::iron_errors().soft_iron.determinant());
  EXPECT_NEAR(from_gain, 50000.0 * soft_iron_mean, 150.0);
  EXPECT_EQ(report["warnings"].size(), 0u);  // 3 % off the reference: under the warning limit
}

TEST_F(CalibrateRunTest, ellipsoid_refuses_too_few_samples_with_exit_3_and_the_reason) {
  // GIVEN 20 samples where at least 30 are needed
  CalibrateConfig config = csv_config(test::ellipsoid_rows(20, test::iron_errors()).csv);
  config.output_path = dir_.file("cal.json");

  // WHEN it is calibrated
  const int code = run(config);

  // THEN the fit is refused with the core's reason and no file is written
  EXPECT_EQ(code, kExitRefused);
  EXPECT_NE(err_.str().find("refused: ellipsoid fit: 20 samples, at least 30 needed"),
            std::string::npos)
      << err_.str();
  EXPECT_NE(out_.str().find("REFUSED"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(config.output_path));
}

TEST_F(CalibrateRunTest, ellipsoid_refuses_samples_from_one_cap_of_the_sphere_naming_coverage) {
  // GIVEN 300 samples with the tool never more than 40 deg from vertical and barely turned
  CalibrateConfig config =
      csv_config(test::ellipsoid_rows(300, test::iron_errors(), /*upper_cap_only=*/true).csv);
  config.json = true;

  // WHEN it is calibrated
  const int code = run(config);

  // THEN the fit is refused for poor coverage, and the report names sectors not seen
  EXPECT_EQ(code, kExitRefused) << err_.str();
  const auto report = nlohmann::json::parse(out_.str());
  EXPECT_EQ(report["result"], "refused");
  EXPECT_NE(report["reason"].get<std::string>().find("orientation sectors"), std::string::npos)
      << report["reason"];
  EXPECT_LT(report["coverage_pct"].get<double>(), 50.0);
  EXPECT_GT(report["sectors_missing"].size(), 13u);
  EXPECT_TRUE(report["calibration"].is_null());
}

TEST_F(CalibrateRunTest, ellipsoid_collects_only_the_requested_tool_from_the_bus) {
  // GIVEN an in-process bus carrying samples of two tools, one with iron, one without
  transport::InProcessBus bus;
  auto source = BusSampleSource::subscribe(bus, "T1", logger_);
  ASSERT_TRUE(source.ok());
  auto writer = bus.writer<transport::RawSampleMsg>();
  ASSERT_TRUE(writer.ok());
  const auto rows = test::ellipsoid_rows(150, test::iron_errors());
  for (std::size_t i = 0; i < rows.counts.size(); ++i) {
    for (const char* tool : {"T1", "OTHER"}) {
      transport::RawSampleMsg msg;
      msg.tool_id = tool;
      msg.sequence = i;
      const Eigen::Vector3d counts =
          std::string(tool) == "T1" ? rows.counts[i] : Eigen::Vector3d(900.0, 900.0, 900.0);
      msg.mag_counts = {counts.x(), counts.y(), counts.z()};
      ASSERT_TRUE((*writer)->write(msg).ok());
    }
  }
  // AND one saturated sample of the tool, which must not be used
  transport::RawSampleMsg saturated;
  saturated.tool_id = "T1";
  saturated.mag_counts = {-4096.0, 10.0, 10.0};
  saturated.magnetometer_status = core::kMagnetometerOverflow;
  ASSERT_TRUE((*writer)->write(saturated).ok());

  // WHEN 150 samples of T1 are collected and fitted
  CalibrateConfig config;
  config.tool_id = "T1";
  config.samples = 150;
  config.json = true;
  ASSERT_EQ(run(config, source->get()), kExitOk) << err_.str();

  // THEN the fit used T1's samples only and counted the rejected one
  const auto report = nlohmann::json::parse(out_.str());
  EXPECT_EQ(report["sample_count"], 150);
  EXPECT_EQ(report["samples_rejected"], 1);
  EXPECT_EQ(report["source"], "the bus");
  const auto offset = report["calibration"]["offset_counts"];
  EXPECT_NEAR(offset[0].get<double>(), 800.0 * kCountsPerNt, 1.0);
  EXPECT_NEAR(offset[2].get<double>(), 1200.0 * kCountsPerNt, 1.0);
  EXPECT_EQ((*source)->counters().other_tools, 150u);
  EXPECT_EQ((*source)->counters().other_tool_ids, std::vector<std::string>{"OTHER"});
}

TEST_F(CalibrateRunTest, publish_sends_the_calibration_for_the_tool_on_the_bus) {
  // GIVEN a bus with a calibration subscriber, and good samples in a CSV
  transport::InProcessBus bus;
  std::vector<transport::MagCalibrationMsg> received;
  auto subscription = bus.subscribe<transport::MagCalibrationMsg>(
      [&](const transport::MagCalibrationMsg& m, const transport::ReceiveInfo&) {
        received.push_back(m);
      });
  ASSERT_TRUE(subscription.ok());
  CalibrateConfig config = csv_config(test::ellipsoid_rows(200, test::iron_errors()).csv);
  config.tool_id = "T7";
  config.publish = true;
  config.output_path = dir_.file("cal.json");

  // WHEN it is calibrated with --publish
  ASSERT_EQ(run(config, nullptr, &bus), kExitOk) << err_.str();

  // THEN the subscriber got the same calibration as the file, for T7
  ASSERT_EQ(received.size(), 1u);
  auto saved = common::load_calibration_file(config.output_path);
  ASSERT_TRUE(saved.ok());
  EXPECT_EQ(received[0].tool_id, "T7");
  EXPECT_EQ(received[0].method, "ellipsoid");
  EXPECT_EQ(received[0].t_created_ns, 1234567890);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(received[0].offset_counts[i], saved->offset_counts(i));
  EXPECT_DOUBLE_EQ(received[0].matrix[1], saved->matrix(0, 1));
  EXPECT_NE(out_.str().find("published"), std::string::npos);
}

// ---- Turntable ----------------------------------------------------------------------------

TEST_F(CalibrateRunTest, turntable_from_step_column_gives_the_hard_iron_and_axis_scales) {
  // GIVEN the six turntable steps of a tool with hard iron and per-axis soft iron, 20 rows each
  const auto errors = test::iron_errors(/*off_diagonal_soft_iron=*/false);
  CalibrateConfig config = csv_config(test::turntable_csv(errors, 20, /*with_step_column=*/true));
  config.method = Method::kTurntable;
  config.ref_field_nT = 50000.0;
  config.ref_dip_deg = 60.0;
  config.output_path = dir_.file("cal.json");
  config.json = true;

  // WHEN it is calibrated
  ASSERT_EQ(run(config), kExitOk) << err_.str();

  // THEN the offsets are the hard iron and the scales undo gain and soft iron
  auto saved = common::load_calibration_file(config.output_path);
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  EXPECT_EQ(saved->method, "turntable");
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(saved->offset_counts(axis), errors.hard_iron_nT(axis) * kCountsPerNt, 0.5)
        << "axis " << axis;
    const double expected_scale = 1.0 / (errors.soft_iron(axis, axis) * kCountsPerNt);
    EXPECT_NEAR(saved->matrix(axis, axis), expected_scale, expected_scale * 0.005)
        << "axis " << axis;
  }
  EXPECT_DOUBLE_EQ(saved->matrix(0, 1), 0.0);
  const auto report = nlohmann::json::parse(out_.str());
  EXPECT_NEAR(report["horizontal_field_nT"].get<double>(), 25000.0, 1e-6);
  EXPECT_EQ(report["steps"]["y_south"]["samples"], 20);
}

TEST_F(CalibrateRunTest, turntable_refuses_when_a_step_has_no_rows) {
  // GIVEN a step CSV without its z_south rows
  std::string csv = test::turntable_csv(test::iron_errors(false), 5, true);
  std::string kept;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("z_south", 0) != 0) kept += line + "\n";
  }
  CalibrateConfig config = csv_config(kept);
  config.method = Method::kTurntable;

  // WHEN it is calibrated THEN it is refused, naming the step
  EXPECT_EQ(run(config), kExitRefused);
  EXPECT_NE(err_.str().find("no samples for step z_south"), std::string::npos) << err_.str();
}

TEST_F(CalibrateRunTest, turntable_rejects_an_unknown_step_name_as_bad_input) {
  CalibrateConfig config = csv_config("step,hx,hy,hz\nx_north,700,0,0\nx_up,1,2,3\n");
  config.method = Method::kTurntable;
  EXPECT_EQ(run(config), kExitUsage);
  EXPECT_NE(err_.str().find("line 3: unknown step 'x_up'"), std::string::npos) << err_.str();
}

TEST_F(CalibrateRunTest, turntable_refuses_a_step_taken_off_north_with_the_core_reason) {
  // GIVEN steps where y "north" and "south" read the same: the axis was never turned
  CalibrateConfig config = csv_config(
      "step,hx,hy,hz\nx_north,330,0,0\nx_south,-310,0,0\ny_north,0,5,0\ny_south,0,5,0\n"
      "z_north,0,0,340\nz_south,0,0,-300\n");
  config.method = Method::kTurntable;
  EXPECT_EQ(run(config), kExitRefused);
  EXPECT_NE(err_.str().find("y_max (5) is not above y_min (5)"), std::string::npos) << err_.str();
}

TEST_F(CalibrateRunTest, turntable_prompts_take_the_next_rows_after_each_answer) {
  // GIVEN a CSV without a step column (a recording standing in for the live stream) and six
  // answered prompts
  const auto errors = test::iron_errors(false);
  CalibrateConfig config = csv_config(test::turntable_csv(errors, 10, /*with_step_column=*/false));
  config.method = Method::kTurntable;
  config.per_step = 10;
  config.output_path = dir_.file("cal.json");

  // WHEN the procedure runs
  ASSERT_EQ(run(config, nullptr, nullptr, "\n\n\n\n\n\n"), kExitOk) << err_.str();

  // THEN every step was prompted in order and the offsets are the hard iron
  std::size_t at = 0;
  for (const char* prompt :
       {"Step 1/6: point +X to magnetic north", "Step 2/6: point +X to magnetic south",
        "Step 3/6: point +Y to magnetic north", "Step 6/6: point +Z to magnetic south"}) {
    at = err_.str().find(prompt, at);
    EXPECT_NE(at, std::string::npos) << prompt << "\n" << err_.str();
  }
  auto saved = common::load_calibration_file(config.output_path);
  ASSERT_TRUE(saved.ok());
  EXPECT_NEAR(saved->offset_counts.x(), 800.0 * kCountsPerNt, 0.5);
  EXPECT_NEAR(saved->offset_counts.y(), -400.0 * kCountsPerNt, 0.5);
  EXPECT_NEAR(saved->offset_counts.z(), 1200.0 * kCountsPerNt, 0.5);
  // AND without a reference field the axes are normalised to x at the nominal gain
  EXPECT_NEAR(saved->matrix(0, 0), 1.0e5 / 1300.0, 1e-9);
}

TEST_F(CalibrateRunTest, turntable_input_that_ends_before_the_last_prompt_is_bad_input) {
  CalibrateConfig config = csv_config(test::turntable_csv(test::iron_errors(false), 5, false));
  config.method = Method::kTurntable;
  config.per_step = 5;
  EXPECT_EQ(run(config, nullptr, nullptr, "\n\n\n"), kExitUsage);
  EXPECT_NE(err_.str().find("the input ended at step 4/6 (y_south)"), std::string::npos)
      << err_.str();
}

TEST_F(CalibrateRunTest, turntable_answer_q_aborts_without_a_file) {
  CalibrateConfig config = csv_config(test::turntable_csv(test::iron_errors(false), 5, false));
  config.method = Method::kTurntable;
  config.per_step = 5;
  config.output_path = dir_.file("cal.json");
  EXPECT_EQ(run(config, nullptr, nullptr, "\nq\n"), kExitInterrupted);
  EXPECT_FALSE(std::filesystem::exists(config.output_path));
}

TEST_F(CalibrateRunTest, turntable_with_yes_does_not_wait_for_answers) {
  CalibrateConfig config = csv_config(test::turntable_csv(test::iron_errors(false), 5, false));
  config.method = Method::kTurntable;
  config.per_step = 5;
  config.yes = true;
  EXPECT_EQ(run(config), kExitOk) << err_.str();
}

TEST_F(CalibrateRunTest, turntable_recording_that_ends_inside_a_step_is_refused) {
  CalibrateConfig config = csv_config(test::turntable_csv(test::iron_errors(false), 5, false));
  config.method = Method::kTurntable;
  config.per_step = 8;  // 30 rows, 6 steps of 8
  config.yes = true;
  EXPECT_EQ(run(config), kExitRefused);
  EXPECT_NE(err_.str().find("the samples ended in step 4/6 (y_south) after 6 of 8"),
            std::string::npos)
      << err_.str();
}

TEST_F(CalibrateRunTest, a_csv_without_magnetometer_columns_is_bad_input) {
  CalibrateConfig config = csv_config("ax_deg,ay_deg\n1,2\n");
  EXPECT_EQ(run(config), kExitUsage);
  EXPECT_NE(err_.str().find("no column 'hx'"), std::string::npos) << err_.str();
}

}  // namespace
}  // namespace mwd::calibrate
