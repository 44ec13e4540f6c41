// mwd-calibrate as a real process on CSV input: exit codes, messages, files, prompts on stdin.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "calibrate_test_support.hpp"
#include "mwd/common/calibration_file.hpp"
#include "mwd/test/process.hpp"

namespace mwd::calibrate {
namespace {

class MwdCalibrateCliTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
};

TEST_F(MwdCalibrateCliTest, help_and_version_exit_0) {
  const auto help = mwd::test::run_process({MWD_CALIBRATE_BIN, "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--publish-wait-s"), std::string::npos);
  EXPECT_NE(help.out.find("only while this process is still"), std::string::npos);
  const auto version = mwd::test::run_process({MWD_CALIBRATE_BIN, "--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("mwd-calibrate ", 0), 0u) << version.out;
}

TEST_F(MwdCalibrateCliTest, turntable_prompts_answered_through_a_pipe_write_a_readable_file) {
  // GIVEN a recorded turntable run (no step column) and six answers on stdin
  const auto errors = test::iron_errors(/*off_diagonal_soft_iron=*/false);
  const std::string csv = dir_.file("turntable.csv");
  test::write_file(csv, test::turntable_csv(errors, 10, /*with_step_column=*/false));
  const std::string output = dir_.file("tool.cal.json");

  // WHEN mwd-calibrate runs the turntable procedure
  const auto result = mwd::test::run_process(
      {MWD_CALIBRATE_BIN, "--method", "turntable", "--csv", csv, "--per-step", "10",
       "--ref-field-nt", "50000", "--ref-dip-deg", "60", "--output", output},
      "\n\n\n\n\n\n");

  // THEN it prompted six times on stderr and wrote a file that loads back
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("Step 6/6: point +Z to magnetic south"), std::string::npos)
      << result.err;
  auto saved = common::load_calibration_file(output);
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  EXPECT_EQ(saved->method, "turntable");
  EXPECT_NEAR(saved->offset_counts.x(), 800.0 * test::kCountsPerNt, 0.5);
  EXPECT_NEAR(saved->offset_counts.z(), 1200.0 * test::kCountsPerNt, 0.5);
  EXPECT_NE(result.out.find("saved to           " + output), std::string::npos) << result.out;
}

TEST_F(MwdCalibrateCliTest, turntable_with_stdin_closed_early_exits_2_and_says_why) {
  const std::string csv = dir_.file("turntable.csv");
  test::write_file(csv, test::turntable_csv(test::iron_errors(false), 5, false));
  const auto result = mwd::test::run_process(
      {MWD_CALIBRATE_BIN, "--method", "turntable", "--csv", csv, "--per-step", "5"}, "\n");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("the input ended at step 2/6 (x_south)"), std::string::npos)
      << result.err;
}

TEST_F(MwdCalibrateCliTest, ellipsoid_with_too_few_samples_exits_4_incomplete_with_the_reason) {
  const std::string csv = dir_.file("few.csv");
  test::write_file(csv, test::ellipsoid_rows(12, test::iron_errors()).csv);
  const auto result = mwd::test::run_process(
      {MWD_CALIBRATE_BIN, "--csv", csv, "--json", "--output", dir_.file("never.json")});
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_NE(result.err.find("refused: ellipsoid fit: 12 samples, at least 30 needed"),
            std::string::npos)
      << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["result"], "refused");
  EXPECT_FALSE(std::filesystem::exists(dir_.file("never.json")));
}

TEST_F(MwdCalibrateCliTest, ellipsoid_from_csv_prints_the_fit_quality) {
  const std::string csv = dir_.file("good.csv");
  test::write_file(csv, test::ellipsoid_rows(300, test::iron_errors()).csv);
  const auto result = mwd::test::run_process(
      {MWD_CALIBRATE_BIN, "--csv", csv, "--ref-field-nt", "50000", "--tool", "T1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* line : {"ellipsoid calibration of tool T1", "samples            300",
                           "coverage           100% (26/26", "residual RMS",
                           "field              50000 nT (the reference); from the sensor gain"}) {
    EXPECT_NE(result.out.find(line), std::string::npos) << line << "\n" << result.out;
  }
}

TEST_F(MwdCalibrateCliTest, bad_usage_and_bad_config_exit_2) {
  const std::string csv = dir_.file("good.csv");
  test::write_file(csv, test::ellipsoid_rows(50, test::iron_errors()).csv);
  const auto method = mwd::test::run_process({MWD_CALIBRATE_BIN, "--csv", csv, "--method", "spin"});
  EXPECT_EQ(method.exit_code, 2);
  EXPECT_NE(method.err.find("unknown method 'spin'"), std::string::npos) << method.err;

  const auto negative =
      mwd::test::run_process({MWD_CALIBRATE_BIN, "--csv", csv, "--samples", "-3"});
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--samples must be at least 1, got -3"), std::string::npos)
      << negative.err;

  const auto missing = mwd::test::run_process({MWD_CALIBRATE_BIN, "--csv", dir_.file("none.csv")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("File does not exist"), std::string::npos) << missing.err;

  const auto unknown_flag = mwd::test::run_process({MWD_CALIBRATE_BIN, "--bogus"});
  EXPECT_EQ(unknown_flag.exit_code, 2);

  const auto no_tool = mwd::test::run_process({MWD_CALIBRATE_BIN});
  EXPECT_EQ(no_tool.exit_code, 2);
  EXPECT_NE(no_tool.err.find("--tool is required"), std::string::npos) << no_tool.err;

  const std::string config = dir_.file("calibrate.yaml");
  test::write_file(config, "calibrate:\n  tool: T1\n  sampels: 10\n");
  const auto bad_config =
      mwd::test::run_process({MWD_CALIBRATE_BIN, "--config", config, "--csv", csv});
  EXPECT_EQ(bad_config.exit_code, 2);
  EXPECT_NE(bad_config.err.find("sampels"), std::string::npos) << bad_config.err;
}

TEST_F(MwdCalibrateCliTest, config_values_apply_and_flags_override_them) {
  // GIVEN a config asking for 40 samples from a 300-row CSV, and a flag asking for 60
  const std::string csv = dir_.file("good.csv");
  test::write_file(csv, test::ellipsoid_rows(300, test::iron_errors()).csv);
  const std::string config = dir_.file("calibrate.yaml");
  test::write_file(config, "log_level: warn\ncalibrate:\n  samples: 40\n  min_coverage_pct: 0\n");
  // WHEN run with the config alone, and with the flag
  const auto from_config =
      mwd::test::run_process({MWD_CALIBRATE_BIN, "--config", config, "--csv", csv, "--json"});
  const auto from_flag = mwd::test::run_process(
      {MWD_CALIBRATE_BIN, "--config", config, "--csv", csv, "--json", "--samples", "60"});
  // THEN each used its number of samples
  ASSERT_EQ(from_config.exit_code, 0) << from_config.err;
  ASSERT_EQ(from_flag.exit_code, 0) << from_flag.err;
  EXPECT_EQ(nlohmann::json::parse(from_config.out)["sample_count"], 40);
  EXPECT_EQ(nlohmann::json::parse(from_flag.out)["sample_count"], 60);
}

}  // namespace
}  // namespace mwd::calibrate
