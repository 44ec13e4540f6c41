// mwd-acquisition as a real process: --help, --version, bad configs and scenarios, a missing
// SPI device, and a short simulator run whose truth CSV matches the library's truth.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mwd/scenario/scenario.hpp"
#include "mwd/test/process.hpp"

namespace mwd::acquisition {
namespace {

using mwd::test::run_process;

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path =
      ::testing::TempDir() + "mwd_acq_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

class MwdAcquisitionTest : public ::testing::Test {};

TEST_F(MwdAcquisitionTest, help_and_version_exit_zero) {
  auto help = run_process({MWD_ACQUISITION_BIN, "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--config", "--scenario", "--rate-hz", "--count", "--truth-csv",
                           "--log-level", "--domain-id", "--qos-file"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  }
  auto version = run_process({MWD_ACQUISITION_BIN, "--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("mwd-acquisition"), std::string::npos);
}

TEST_F(MwdAcquisitionTest, bad_config_exits_non_zero_with_the_key_named) {
  const std::string config = temp_file("bad.yaml", "source: simulator\nrate: 10\n");
  auto r = run_process({MWD_ACQUISITION_BIN, "--config", config});
  EXPECT_EQ(r.exit_code, 2);  // bad usage: the config file
  EXPECT_NE(r.err.find("unknown key(s): rate"), std::string::npos) << r.err;
  std::remove(config.c_str());
}

TEST_F(MwdAcquisitionTest, bad_scenario_exits_non_zero_with_a_message) {
  const std::string scenario = temp_file("bad_scenario.yaml", "rate_hz: -2\ntools: []\n");
  auto r = run_process({MWD_ACQUISITION_BIN, "--scenario", scenario});
  EXPECT_EQ(r.exit_code, 2);  // bad usage: an input file
  EXPECT_NE(r.err.find("rate_hz"), std::string::npos) << r.err;
  std::remove(scenario.c_str());
}

TEST_F(MwdAcquisitionTest, hardware_without_spi_device_exits_non_zero) {
  const std::string config =
      temp_file("hw.yaml", "source: hardware\nhardware: {spi_device: /dev/spidev-missing.0}\n");
  auto r = run_process({MWD_ACQUISITION_BIN, "--config", config});
  EXPECT_EQ(r.exit_code, 3);  // the sensors could not be opened
  EXPECT_NE(r.err.find("/dev/spidev-missing.0 does not exist"), std::string::npos) << r.err;
  std::remove(config.c_str());
}

TEST_F(MwdAcquisitionTest, hardware_rate_above_fifty_hz_is_refused) {
  auto r = run_process({MWD_ACQUISITION_BIN, "--source", "hardware", "--rate-hz", "100"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("50 Hz"), std::string::npos) << r.err;
}

TEST_F(MwdAcquisitionTest, counted_simulator_run_writes_the_true_attitude_of_every_sample) {
  // GIVEN the embedded demo scenario at 200 Hz on a private domain
  const std::string csv =
      ::testing::TempDir() + "mwd_acq_truth_" + std::to_string(::getpid()) + ".csv";
  const std::string domain = std::to_string(100 + ::getpid() % 100);
  auto r = run_process({MWD_ACQUISITION_BIN, "--count", "30", "--rate-hz", "200", "--truth-csv",
                        csv, "--domain-id", domain, "--log-level", "warn"});
  // THEN it exits 0 after 30 samples, and each row is the library's true attitude
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "tool,sequence,t_sample_ns,inclination_deg,azimuth_magnetic_deg,toolface_deg");
  auto scenario = scenario::load_embedded_demo_scenario();
  ASSERT_TRUE(scenario.ok());
  scenario.value().rate_hz = 200.0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string tool, seq, t, inc, az, tf;
    std::getline(cells, tool, ',');
    std::getline(cells, seq, ',');
    std::getline(cells, t, ',');
    std::getline(cells, inc, ',');
    std::getline(cells, az, ',');
    std::getline(cells, tf, ',');
    EXPECT_EQ(tool, "tool-1");
    EXPECT_EQ(std::stoull(seq), static_cast<unsigned long long>(rows));
    const auto truth = scenario::true_attitude_at(scenario.value(), "tool-1", std::stoull(seq));
    ASSERT_TRUE(truth.has_value());
    EXPECT_NEAR(std::stod(inc), truth->inclination_deg, 1e-6);
    EXPECT_NEAR(std::stod(az), truth->azimuth_magnetic_deg, 1e-6);
    EXPECT_NEAR(std::stod(tf), truth->toolface_deg, 1e-6);
    ++rows;
  }
  EXPECT_EQ(rows, 30);
  std::remove(csv.c_str());
}

TEST_F(MwdAcquisitionTest, sigterm_stops_a_running_service_cleanly) {
  // GIVEN a service running without a sample limit
  const std::string csv =
      ::testing::TempDir() + "mwd_acq_sigterm_" + std::to_string(::getpid()) + ".csv";
  const std::string domain = std::to_string(100 + (::getpid() + 1) % 100);
  mwd::test::ChildProcess service(
      {MWD_ACQUISITION_BIN, "--rate-hz", "100", "--truth-csv", csv, "--domain-id", domain},
      "/dev/null", "/dev/null");
  ASSERT_TRUE(service.started());
  // WHEN it is publishing (its truth CSV has data: the signals are blocked long before) and
  // gets SIGTERM
  for (int i = 0; i < 300; ++i) {
    std::ifstream probe(csv, std::ios::ate);
    if (probe && probe.tellg() > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // THEN it exits 0 (not killed by the signal) and its truth CSV is complete (flushed, every
  // line whole)
  EXPECT_EQ(service.stop(std::chrono::seconds(60)), std::optional<int>(0));
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty());
  EXPECT_EQ(text.str().back(), '\n');
  std::remove(csv.c_str());
}

}  // namespace
}  // namespace mwd::acquisition
