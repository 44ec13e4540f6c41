// The service's YAML config: keys, types, overrides and the hardware limits.
#include <gtest/gtest.h>

#include "mwd/acquisition/service_config.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::acquisition {
namespace {

core::Status read(const std::string& text, ServiceConfig& config) {
  auto root = runtime::parse_yaml_text(text, "test.yaml");
  if (!root.ok()) return root.status();
  core::Status st = read_service_config(root.value(), config, "test.yaml");
  if (!st.ok()) return st;
  return validate_service_config(config, "test.yaml");
}

class ServiceConfigTest : public ::testing::Test {};

TEST_F(ServiceConfigTest, reads_every_key) {
  ServiceConfig config;
  core::Status st = read(R"(
log_level: debug
bus: {domain_id: 7}
source: hardware
scenario: ""
rate_hz: 20
max_samples: 100
health_interval_s: 2.5
hardware:
  spi_device: /dev/spidev1.0
  spi_speed_hz: 500000
  i2c_device: /dev/i2c-2
  i2c_address: 0x1E
  tool_id: rig-7
  rate_hz: 5
  gain: 3
)",
                         config);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(config.log_level, "debug");
  EXPECT_EQ(config.source, SourceKind::kHardware);
  ASSERT_TRUE(config.rate_hz.has_value());
  EXPECT_DOUBLE_EQ(*config.rate_hz, 20.0);
  EXPECT_EQ(config.max_samples, 100u);
  EXPECT_DOUBLE_EQ(config.health_interval_s, 2.5);
  EXPECT_EQ(config.hardware.spi_device, "/dev/spidev1.0");
  EXPECT_EQ(config.hardware.spi_speed_hz, 500000u);
  EXPECT_EQ(config.hardware.i2c_device, "/dev/i2c-2");
  EXPECT_EQ(config.hardware.i2c_address, 0x1E);
  EXPECT_EQ(config.hardware.tool_id, "rig-7");
  EXPECT_DOUBLE_EQ(config.hardware.rate_hz, 5.0);
  EXPECT_EQ(config.hardware.gain, 3);
}

TEST_F(ServiceConfigTest, defaults_are_the_simulator_with_the_embedded_scenario) {
  ServiceConfig config;
  ASSERT_TRUE(read("", config).ok());
  EXPECT_EQ(config.source, SourceKind::kSimulator);
  EXPECT_TRUE(config.scenario.empty());
  EXPECT_FALSE(config.rate_hz.has_value());
  EXPECT_EQ(config.max_samples, 0u);
}

TEST_F(ServiceConfigTest, rejects_unknown_keys_bad_types_and_values) {
  struct Case {
    std::string text;
    std::string fragment;
  };
  const std::vector<Case> cases{
      {"sorce: simulator\n", "sorce"},
      {"hardware: {spi_dev: /dev/x}\n", "spi_dev"},
      {"source: fpga\n", "fpga"},
      {"rate_hz: quick\n", "rate_hz"},
      {"rate_hz: -1\n", "rate_hz"},
      {"max_samples: -3\n", "max_samples"},
      {"tools: tool-1\n", "tools"},
      {"source: hardware\nhardware: {rate_hz: 60}\n", "50 Hz"},
      {"source: hardware\nrate_hz: 51\n", "rate_hz"},
      {"source: hardware\nhardware: {spi_speed_hz: 2000000}\n", "spi_speed_hz"},
      {"source: hardware\nhardware: {i2c_address: 0x80}\n", "i2c_address"},
      {"source: hardware\nhardware: {gain: 8}\n", "gain"},
      {"health_interval_s: 0\n", "health_interval_s"},
  };
  for (const auto& c : cases) {
    ServiceConfig config;
    core::Status st = read(c.text, config);
    EXPECT_FALSE(st.ok()) << "accepted: " << c.text;
    EXPECT_NE(st.message().find(c.fragment), std::string::npos)
        << "'" << st.message() << "' lacks '" << c.fragment << "'";
  }
}

TEST_F(ServiceConfigTest, simulator_may_run_faster_than_the_magnetometer) {
  ServiceConfig config;
  EXPECT_TRUE(read("source: simulator\nrate_hz: 400\n", config).ok());
}

}  // namespace
}  // namespace mwd::acquisition
