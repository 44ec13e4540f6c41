// HMC5843 driver against exact register operations on a fake I2C bus.
#include <gtest/gtest.h>

#include "fake_buses.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/drivers/hmc5843.hpp"

namespace mwd::drivers {
namespace {

using test::FakeI2cBus;
using Op = FakeI2cBus::Op;

class Hmc5843Test : public ::testing::Test {
 protected:
  void SetUp() override { bus.set_identity(); }
  FakeI2cBus bus;
  Hmc5843 driver{bus};
};

TEST_F(Hmc5843Test, init_checks_id_then_writes_config_a_config_b_and_continuous_mode) {
  // WHEN initialised at 10 Hz, gain 1 (the defaults)
  core::Status st = driver.init({10.0, 1});
  // THEN the id is read first, then A = rate code 4 << 2, B = gain 1 << 5, mode 0
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(bus.ops,
            (std::vector<Op>{FakeI2cBus::read_op(10, 3), FakeI2cBus::write_op(0, 0x10),
                             FakeI2cBus::write_op(1, 0x20), FakeI2cBus::write_op(2, 0x00)}));
  EXPECT_DOUBLE_EQ(driver.counts_per_gauss(), 1300.0);
}

TEST_F(Hmc5843Test, gain_code_sets_config_b_and_counts_per_gauss) {
  const double expected[8] = {1620, 1300, 970, 780, 530, 460, 390, 280};
  for (int gain = 0; gain < 8; ++gain) {
    FakeI2cBus b;
    b.set_identity();
    Hmc5843 d(b);
    ASSERT_TRUE(d.init({50.0, gain}).ok());
    EXPECT_EQ(b.registers[1], gain << 5) << "gain " << gain;
    EXPECT_EQ(b.registers[0], 6 << 2) << "50 Hz is rate code 6";
    EXPECT_DOUBLE_EQ(d.counts_per_gauss(), expected[gain]);
    auto counts = hmc5843::counts_per_gauss(gain);
    ASSERT_TRUE(counts.ok());
    EXPECT_DOUBLE_EQ(counts.value(), expected[gain]);
  }
  EXPECT_FALSE(hmc5843::counts_per_gauss(8).ok());
  EXPECT_FALSE(hmc5843::counts_per_gauss(-1).ok());
}

TEST_F(Hmc5843Test, rate_is_the_slowest_output_rate_at_or_above_the_sample_rate) {
  EXPECT_EQ(hmc5843::rate_code_for(0.5).value(), 0);
  EXPECT_EQ(hmc5843::rate_code_for(1.0).value(), 1);
  EXPECT_EQ(hmc5843::rate_code_for(4.0).value(), 3);   // 5 Hz
  EXPECT_EQ(hmc5843::rate_code_for(10.0).value(), 4);  // 10 Hz (default)
  EXPECT_EQ(hmc5843::rate_code_for(15.0).value(), 5);  // 20 Hz
  EXPECT_EQ(hmc5843::rate_code_for(50.0).value(), 6);
  EXPECT_FALSE(hmc5843::rate_code_for(50.5).ok());
  EXPECT_FALSE(hmc5843::rate_code_for(0.0).ok());
  EXPECT_FALSE(hmc5843::rate_code_for(-1.0).ok());
}

TEST_F(Hmc5843Test, rejects_wrong_identification_without_writing) {
  // GIVEN an HMC5883L-like or absent part
  bus.set_identity('H', '4', '4');
  core::Status st = driver.init({10.0, 1});
  // THEN a clear error naming what was read, and no register was written
  EXPECT_EQ(st.code(), core::StatusCode::kIoError);
  EXPECT_NE(st.message().find("'H' '4' '4'"), std::string::npos) << st.message();
  EXPECT_EQ(bus.ops, (std::vector<Op>{FakeI2cBus::read_op(10, 3)}));

  FakeI2cBus empty;  // registers read 0
  Hmc5843 other(empty);
  core::Status zero = other.init({10.0, 1});
  EXPECT_NE(zero.message().find("0x00 0x00 0x00"), std::string::npos) << zero.message();
}

TEST_F(Hmc5843Test, rejects_rate_above_fifty_hz_before_touching_the_bus) {
  EXPECT_EQ(driver.init({60.0, 1}).code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(driver.init({10.0, 9}).code(), core::StatusCode::kInvalidArgument);
  EXPECT_TRUE(bus.ops.empty());
}

TEST_F(Hmc5843Test, reads_status_then_six_bytes_in_x_y_z_order) {
  // GIVEN X = +2047 (max), Y = -2048 (min), Z = -1
  ASSERT_TRUE(driver.init({10.0, 1}).ok());
  bus.ops.clear();
  bus.set_counts(2047, -2048, -1);
  // WHEN read
  auto sample = driver.read_sample();
  // THEN status register 9, then 3..8 in one read; MSB first; X, Y, Z
  ASSERT_TRUE(sample.ok());
  EXPECT_EQ(bus.ops, (std::vector<Op>{FakeI2cBus::read_op(9, 1), FakeI2cBus::read_op(3, 6)}));
  EXPECT_EQ(bus.registers[3], 0x07);
  EXPECT_EQ(bus.registers[4], 0xFF);
  EXPECT_EQ(sample->counts, (std::array<int, 3>{2047, -2048, -1}));
  EXPECT_FALSE(sample->any_overflow());
  EXPECT_EQ(sample->sensor_status(), core::kSensorOk);
  EXPECT_TRUE(sample->ready);
  EXPECT_DOUBLE_EQ(sample->counts_per_gauss, 1300.0);

  bus.set_counts(0, 1, -2047);
  auto zero = driver.read_sample();
  ASSERT_TRUE(zero.ok());
  EXPECT_EQ(zero->counts, (std::array<int, 3>{0, 1, -2047}));
}

TEST_F(Hmc5843Test, decodes_big_endian_twos_complement) {
  EXPECT_EQ(hmc5843::decode_be16(0x07, 0xFF), 2047);
  EXPECT_EQ(hmc5843::decode_be16(0xF8, 0x00), -2048);
  EXPECT_EQ(hmc5843::decode_be16(0xFF, 0xFF), -1);
  EXPECT_EQ(hmc5843::decode_be16(0x00, 0x00), 0);
  EXPECT_EQ(hmc5843::decode_be16(0xF0, 0x00), -4096);
}

TEST_F(Hmc5843Test, overflow_code_flags_that_axis_and_keeps_the_raw_value) {
  // GIVEN Y overflowed (0xF000 = -4096)
  bus.set_counts(100, -4096, -100);
  auto sample = driver.read_sample();
  ASSERT_TRUE(sample.ok());
  EXPECT_EQ(sample->counts[1], -4096);
  EXPECT_EQ(sample->overflow, (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(sample->sensor_status(), core::kMagnetometerOverflow);
}

TEST_F(Hmc5843Test, value_outside_the_valid_range_is_flagged_too) {
  bus.set_counts(2048, 0, 0);  // not a value the part can output
  auto sample = driver.read_sample();
  ASSERT_TRUE(sample.ok());
  EXPECT_TRUE(sample->overflow[0]);
  EXPECT_EQ(sample->sensor_status(), core::kMagnetometerOverflow);
}

TEST(Hmc5843Limits, the_simulator_models_the_drivers_range_and_overflow_code) {
  // GIVEN the driver's datasheet limits  THEN the core's simulated magnetometer has the same
  EXPECT_EQ(hmc5843::kMinCount, -2048);
  EXPECT_EQ(hmc5843::kMaxCount, 2047);
  EXPECT_EQ(hmc5843::kOverflowCount, -4096);
  EXPECT_EQ(core::kHmc5843MinCount, hmc5843::kMinCount);
  EXPECT_EQ(core::kHmc5843MaxCount, hmc5843::kMaxCount);
  EXPECT_EQ(core::kHmc5843OverflowCount, hmc5843::kOverflowCount);
}

TEST_F(Hmc5843Test, ready_clear_is_reported) {
  bus.registers[9] = 0x02;  // LOCK, not RDY
  auto sample = driver.read_sample();
  ASSERT_TRUE(sample.ok());
  EXPECT_FALSE(sample->ready);
}

TEST_F(Hmc5843Test, bus_failure_is_returned) {
  bus.fail = true;
  EXPECT_EQ(driver.init({10.0, 1}).code(), core::StatusCode::kIoError);
  auto sample = driver.read_sample();
  EXPECT_FALSE(sample.ok());
}

}  // namespace
}  // namespace mwd::drivers
