// ADIS16209 driver against exact words on a fake SPI bus that answers like the device.
#include <gtest/gtest.h>

#include "fake_buses.hpp"
#include "mwd/drivers/adis16209.hpp"

namespace mwd::drivers {
namespace {

using test::FakeAdisBus;
namespace reg = adis16209;

constexpr std::uint16_t kNd = 0x8000;
constexpr std::uint16_t kEa = 0x4000;

class Adis16209Test : public ::testing::Test {
 protected:
  FakeAdisBus bus;
  Adis16209 driver{bus};
};

TEST_F(Adis16209Test, read_sample_sends_pipelined_reads_with_address_in_high_byte) {
  // GIVEN inclination and temperature registers with new data
  bus.registers[reg::kXInclOut] = kNd | 0x0190;  // 400 LSB = 10 deg
  bus.registers[reg::kYInclOut] = kNd | 0x3E70;  // -400 LSB = -10 deg
  bus.registers[reg::kTempOut] = kNd | 1278;
  // WHEN a sample is read
  auto sample = driver.read_sample();
  // THEN XINCL, YINCL, TEMP are named in turn and one more word clocks the last one out
  ASSERT_TRUE(sample.ok()) << sample.status().message();
  EXPECT_EQ(bus.sent, (std::vector<std::uint16_t>{0x0C00, 0x0E00, 0x0A00, 0x0000}));
  EXPECT_DOUBLE_EQ(sample->x_inclination_deg, 10.0);
  EXPECT_DOUBLE_EQ(sample->y_inclination_deg, -10.0);
  EXPECT_DOUBLE_EQ(sample->temperature_c, 25.0);
  EXPECT_TRUE(sample->new_data);
  EXPECT_FALSE(sample->alarm);
  EXPECT_EQ(sample->sensor_status(), core::kSensorOk);
}

TEST_F(Adis16209Test, data_arrive_in_the_word_after_the_read_command) {
  // GIVEN distinct values in two registers
  bus.registers[reg::kSupplyOut] = 0x1111;
  bus.registers[reg::kStatus] = 0x0022;
  // WHEN both are read in one burst
  auto words = driver.read_registers({reg::kSupplyOut, reg::kStatus});
  // THEN word 1 carried SUPPLY_OUT and word 2 STATUS (word 0's reply is discarded)
  ASSERT_TRUE(words.ok());
  EXPECT_EQ(bus.sent, (std::vector<std::uint16_t>{0x0200, 0x3C00, 0x0000}));
  EXPECT_EQ(words.value(), (std::vector<std::uint16_t>{0x1111, 0x0022}));
}

TEST_F(Adis16209Test, decodes_fourteen_bit_twos_complement_edges) {
  // GIVEN the extreme codes, with ND and EA bits that must not leak into the value
  EXPECT_EQ(reg::decode_signed14(0x1FFF), 8191);            // +max
  EXPECT_EQ(reg::decode_signed14(0x2000), -8192);           // -max
  EXPECT_EQ(reg::decode_signed14(0x3FFF), -1);              // -1
  EXPECT_EQ(reg::decode_signed14(0x0000), 0);               // 0
  EXPECT_EQ(reg::decode_signed14(kNd | kEa | 0x3FFF), -1);  // flag bits ignored
  EXPECT_EQ(reg::decode_signed14(kNd | 0x1FFF), 8191);
  // THEN the +-90 deg full scale is +-3600 LSB at 0.025 deg/LSB
  EXPECT_DOUBLE_EQ(reg::inclination_deg(kNd | 3600), 90.0);
  EXPECT_DOUBLE_EQ(reg::inclination_deg(kNd | (0x4000 - 3600)), -90.0);
  EXPECT_DOUBLE_EQ(reg::inclination_deg(0x3FFF), -0.025);
  EXPECT_DOUBLE_EQ(reg::inclination_deg(0x1FFF), 8191 * 0.025);
}

TEST_F(Adis16209Test, decodes_supply_acceleration_temperature_and_rotation_scales) {
  EXPECT_NEAR(reg::supply_v(kNd | 10813), 3.29991, 1e-5);          // 0.30518 mV/LSB
  EXPECT_NEAR(reg::acceleration_g(kNd | 4096), 0.99999744, 1e-9);  // 0.24414 mg/LSB
  EXPECT_NEAR(reg::acceleration_g(0x3000), -0.99999744, 1e-9);     // -4096 LSB
  EXPECT_DOUBLE_EQ(reg::temperature_c(1278), 25.0);
  EXPECT_DOUBLE_EQ(reg::temperature_c(1178), 25.0 + 100 * 0.47);                 // negative slope
  EXPECT_DOUBLE_EQ(reg::temperature_c(kNd | 0x1000 | 1378), 25.0 - 100 * 0.47);  // 12 bits
  EXPECT_DOUBLE_EQ(reg::rotation_deg(kNd | 7200), 180.0);
  EXPECT_DOUBLE_EQ(reg::rotation_deg(14399), 359.975);
}

TEST_F(Adis16209Test, stale_word_is_kept_and_reported_not_flagged) {
  // GIVEN ND clear on the y inclination word
  bus.registers[reg::kXInclOut] = kNd | 0x0004;
  bus.registers[reg::kYInclOut] = 0x0008;
  bus.registers[reg::kTempOut] = kNd | 1278;
  // WHEN read
  auto sample = driver.read_sample();
  // THEN the value is kept, marked stale, and no alarm is raised (no STATUS read)
  ASSERT_TRUE(sample.ok());
  EXPECT_FALSE(sample->new_data);
  EXPECT_DOUBLE_EQ(sample->y_inclination_deg, 0.2);
  EXPECT_EQ(sample->sensor_status(), core::kSensorOk);
  EXPECT_EQ(bus.sent.size(), 4u);
}

TEST_F(Adis16209Test, error_alarm_bit_reads_status_and_flags_inclinometer_alarm) {
  // GIVEN EA set on the x word and a supply-high error in STATUS
  bus.registers[reg::kXInclOut] = kNd | kEa | 0x0028;
  bus.registers[reg::kYInclOut] = kNd | 0x0000;
  bus.registers[reg::kTempOut] = kNd | 1278;
  bus.registers[reg::kStatus] = reg::kStatusSupplyHigh;
  // WHEN read
  auto sample = driver.read_sample();
  // THEN STATUS is read right after the sample and the reading is flagged
  ASSERT_TRUE(sample.ok());
  EXPECT_EQ(bus.sent, (std::vector<std::uint16_t>{0x0C00, 0x0E00, 0x0A00, 0x0000, 0x3C00, 0x0000}));
  EXPECT_TRUE(sample->alarm);
  EXPECT_EQ(sample->status, reg::kStatusSupplyHigh);
  EXPECT_EQ(sample->sensor_status(), core::kInclinometerAlarm);
  EXPECT_DOUBLE_EQ(sample->x_inclination_deg, 1.0);
}

TEST_F(Adis16209Test, error_alarm_on_temperature_word_also_flags) {
  bus.registers[reg::kXInclOut] = kNd;
  bus.registers[reg::kYInclOut] = kNd;
  bus.registers[reg::kTempOut] = kNd | kEa | 1278;
  bus.registers[reg::kStatus] = reg::kStatusSelfTestFailed;
  auto sample = driver.read_sample();
  ASSERT_TRUE(sample.ok());
  EXPECT_EQ(sample->sensor_status(), core::kInclinometerAlarm);
  EXPECT_EQ(sample->status, 1u << 5);
}

TEST_F(Adis16209Test, init_accepts_a_plausible_supply) {
  bus.registers[reg::kSupplyOut] = kNd | 10813;  // 3.3 V
  core::Status st = driver.init();
  EXPECT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(bus.sent, (std::vector<std::uint16_t>{0x0200, 0x3C00, 0x0000}));
  EXPECT_NEAR(driver.supply_v(), 3.3, 0.001);
}

TEST_F(Adis16209Test, init_rejects_a_floating_or_silent_bus) {
  // GIVEN MISO pulled high (every bit 1): 0x3FFF supply = 5.0 V
  bus.registers[reg::kSupplyOut] = 0xFFFF;
  core::Status high = driver.init();
  EXPECT_EQ(high.code(), core::StatusCode::kIoError);
  EXPECT_NE(high.message().find("SUPPLY_OUT 0xFFFF"), std::string::npos) << high.message();
  // AND a silent bus (all zero)
  FakeAdisBus silent;
  Adis16209 other(silent);
  EXPECT_EQ(other.init().code(), core::StatusCode::kIoError);
}

TEST_F(Adis16209Test, bus_failure_is_returned_not_a_value) {
  bus.fail_at_word = 2;
  auto sample = driver.read_sample();
  ASSERT_FALSE(sample.ok());
  EXPECT_EQ(sample.status().code(), core::StatusCode::kIoError);
  EXPECT_EQ(bus.sent.size(), 3u);  // stopped at the failed word
}

TEST_F(Adis16209Test, clear_status_writes_glob_cmd_bit_four) {
  EXPECT_EQ(reg::write_command(reg::kGlobCmd, reg::kGlobCmdClearStatus), 0xBE10);
  ASSERT_TRUE(driver.clear_status().ok());
  EXPECT_EQ(bus.sent, (std::vector<std::uint16_t>{0xBE10}));
}

}  // namespace
}  // namespace mwd::drivers
