// HardwareSource on fake buses: both drivers' readings become one RawSampleMsg; a missing
// device node is a clear error.
#include <gtest/gtest.h>

#include "fake_buses.hpp"
#include "mwd/acquisition/hardware_source.hpp"
#include "mwd/drivers/linux_bus.hpp"

namespace mwd::acquisition {
namespace {

using drivers::test::FakeAdisBus;
using drivers::test::FakeI2cBus;

class HardwareSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    spi = std::make_unique<FakeAdisBus>();
    i2c = std::make_unique<FakeI2cBus>();
    spi->registers[drivers::adis16209::kSupplyOut] = 0x8000 | 10813;
    i2c->set_identity();
  }
  std::unique_ptr<FakeAdisBus> spi;
  std::unique_ptr<FakeI2cBus> i2c;
};

TEST_F(HardwareSourceTest, combines_both_sensors_into_one_raw_sample) {
  // GIVEN 10 deg / -2.5 deg, 72 degC and counts (500, -300, 1200)
  FakeAdisBus& adis = *spi;
  FakeI2cBus& hmc = *i2c;
  adis.registers[drivers::adis16209::kXInclOut] = 0x8000 | 400;
  adis.registers[drivers::adis16209::kYInclOut] = 0x8000 | (0x4000 - 100);
  adis.registers[drivers::adis16209::kTempOut] = 0x8000 | 1178;
  hmc.set_counts(500, -300, 1200);
  HardwareConfig config;
  config.tool_id = "rig-tool";
  config.gain = 2;
  auto source = HardwareSource::create(std::move(spi), std::move(i2c), config,
                                       [] { return std::int64_t{777}; });
  ASSERT_TRUE(source.ok()) << source.status().message();
  // WHEN one sample is read
  auto sample = source.value()->read(5, 0);
  // THEN the message carries every value, the gain's counts per gauss and the read time
  ASSERT_TRUE(sample.ok());
  ASSERT_TRUE(sample.value().has_value());
  const transport::RawSampleMsg& msg = *sample.value();
  EXPECT_EQ(msg.tool_id, "rig-tool");
  EXPECT_EQ(msg.sequence, 5u);
  EXPECT_EQ(msg.t_sample_ns, 777);
  EXPECT_DOUBLE_EQ(msg.alpha_x_deg, 10.0);
  EXPECT_DOUBLE_EQ(msg.alpha_y_deg, -2.5);
  EXPECT_DOUBLE_EQ(msg.temperature_c, 72.0);
  EXPECT_EQ(msg.mag_counts, (std::array<double, 3>{500, -300, 1200}));
  EXPECT_DOUBLE_EQ(msg.mag_counts_per_gauss, 970.0);
  EXPECT_EQ(msg.inclinometer_status, 0u);
  EXPECT_EQ(msg.magnetometer_status, 0u);
  EXPECT_EQ(hmc.registers[1], 2 << 5);
}

TEST_F(HardwareSourceTest, alarm_and_overflow_reach_the_status_fields_and_the_detail) {
  FakeAdisBus& adis = *spi;
  FakeI2cBus& hmc = *i2c;
  adis.registers[drivers::adis16209::kXInclOut] = 0x8000 | 0x4000;  // EA
  adis.registers[drivers::adis16209::kYInclOut] = 0x0000;           // stale
  adis.registers[drivers::adis16209::kStatus] = drivers::adis16209::kStatusSpiFailure;
  hmc.set_counts(-4096, 0, 0);
  auto source = HardwareSource::create(std::move(spi), std::move(i2c), HardwareConfig{});
  ASSERT_TRUE(source.ok());
  auto sample = source.value()->read(0, 0);
  ASSERT_TRUE(sample.ok());
  EXPECT_EQ(sample.value()->inclinometer_status, core::kInclinometerAlarm);
  EXPECT_EQ(sample.value()->magnetometer_status, core::kMagnetometerOverflow);
  EXPECT_EQ(sample.value()->mag_counts[0], -4096.0);
  EXPECT_EQ(source.value()->detail(),
            "adis16209 stale=1 alarms=1 last_status=0x0008; hmc5843 stale=0 overflows=1");
}

TEST_F(HardwareSourceTest, wrong_magnetometer_id_fails_creation) {
  i2c->set_identity('X', 'Y', 'Z');
  auto source = HardwareSource::create(std::move(spi), std::move(i2c), HardwareConfig{});
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.status().message().find("HMC5843"), std::string::npos);
}

TEST_F(HardwareSourceTest, missing_spi_device_is_a_clear_error) {
  HardwareConfig config;
  config.spi_device = "/dev/spidev-does-not-exist.0";
  auto source = HardwareSource::open(config);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(source.status().message().find("/dev/spidev-does-not-exist.0 does not exist"),
            std::string::npos)
      << source.status().message();
}

TEST_F(HardwareSourceTest, rate_above_fifty_hz_fails_before_opening_devices) {
  HardwareConfig config;
  config.rate_hz = 100.0;
  auto source = HardwareSource::open(config);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(source.status().message().find("50 Hz"), std::string::npos);
}

TEST_F(HardwareSourceTest, linux_buses_check_their_arguments) {
  drivers::SpiOptions fast;
  fast.speed_hz = 2'000'000;
  EXPECT_EQ(drivers::open_spi_bus(fast).status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(drivers::open_i2c_bus("/dev/i2c-1", 0x80).status().code(),
            core::StatusCode::kInvalidArgument);
  auto missing = drivers::open_i2c_bus("/dev/i2c-does-not-exist", 0x1E);
  EXPECT_EQ(missing.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(missing.status().message().find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace mwd::acquisition
