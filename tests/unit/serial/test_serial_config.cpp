// Serial line settings: their text forms, validation and the time a frame takes on the line.

#include "mwd/serial/serial_config.hpp"

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "mwd/serial/serial_config_yaml.hpp"

namespace mwd::serial {
namespace {

class SerialConfigTest : public ::testing::Test {};

TEST_F(SerialConfigTest, frame_time_at_9600_8n1_is_7_29_ms) {
  // GIVEN the default line, 9600 baud 8N1
  const SerialPortConfig config;
  // WHEN the time of one 7-byte frame is computed
  // THEN it is 7 x 10 bits / 9600 = 7.2917 ms
  EXPECT_EQ(bits_per_character(config), 10);
  EXPECT_NEAR(legacy_frame_seconds(config), 0.0072917, 1e-7);
  EXPECT_EQ(transmission_time(config, 7).count(), 7291667);
}

TEST_F(SerialConfigTest, frame_time_counts_parity_and_stop_bits) {
  // GIVEN 7 data bits, even parity, 2 stop bits at 1200 baud: 11 bits a character
  SerialPortConfig config;
  config.baud = 1200;
  config.data_bits = 7;
  config.parity = Parity::kEven;
  config.stop_bits = 2;
  // THEN a frame is 77 bits, 64.17 ms
  EXPECT_EQ(bits_per_character(config), 11);
  EXPECT_NEAR(legacy_frame_seconds(config), 77.0 / 1200.0, 1e-12);
  EXPECT_EQ(framing_name(config), "7E2");
}

TEST_F(SerialConfigTest, rejects_unsupported_baud_listing_the_supported_ones) {
  // WHEN a rate that no standard speed matches is checked
  const core::Status status = check_baud(9601);
  // THEN it fails and the message names the supported rates
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("9601"), std::string::npos);
  EXPECT_NE(status.message().find("9600"), std::string::npos);
  EXPECT_NE(status.message().find("115200"), std::string::npos);
}

TEST_F(SerialConfigTest, parses_baud_parity_data_and_stop_bits) {
  EXPECT_EQ(*parse_baud("19200"), 19200);
  EXPECT_FALSE(parse_baud("fast").ok());
  EXPECT_FALSE(parse_baud("9600x").ok());
  EXPECT_EQ(*parse_parity("none"), Parity::kNone);
  EXPECT_EQ(*parse_parity("Even"), Parity::kEven);
  EXPECT_EQ(*parse_parity("O"), Parity::kOdd);
  EXPECT_FALSE(parse_parity("mark").ok());
  EXPECT_EQ(*parse_data_bits("7"), 7);
  EXPECT_FALSE(parse_data_bits("9").ok());
  EXPECT_EQ(*parse_stop_bits("2"), 2);
  EXPECT_FALSE(parse_stop_bits("1.5").ok());
}

TEST_F(SerialConfigTest, parses_header_byte_in_hex_decimal_or_octal) {
  EXPECT_EQ(*parse_header_byte("0xFF"), 0xFF);
  EXPECT_EQ(*parse_header_byte("0xf7"), 0xF7);
  EXPECT_EQ(*parse_header_byte("250"), 250);
  EXPECT_EQ(*parse_header_byte("0377"), 0xFF);
  EXPECT_FALSE(parse_header_byte("0x100").ok());
  EXPECT_FALSE(parse_header_byte("FT").ok());
  EXPECT_EQ(header_byte_text(0xAB), "0xAB");
}

TEST_F(SerialConfigTest, reads_the_serial_yaml_section) {
  // GIVEN a section with every line key
  const YAML::Node node =
      YAML::Load("{device: /dev/ttyS1, baud: 4800, data_bits: 7, parity: odd, stop_bits: 2}");
  SerialPortConfig config;
  // WHEN it is read
  ASSERT_TRUE(read_serial_port_config(node, config, "serial").ok());
  // THEN every field is taken
  EXPECT_EQ(config.device, "/dev/ttyS1");
  EXPECT_EQ(config.baud, 4800);
  EXPECT_EQ(config.data_bits, 7);
  EXPECT_EQ(config.parity, Parity::kOdd);
  EXPECT_EQ(config.stop_bits, 2);
}

TEST_F(SerialConfigTest, yaml_section_with_bad_values_names_the_key) {
  SerialPortConfig config;
  const core::Status baud = read_serial_port_config(YAML::Load("{baud: 12345}"), config, "serial");
  EXPECT_FALSE(baud.ok());
  EXPECT_NE(baud.message().find("12345"), std::string::npos);
  const core::Status parity =
      read_serial_port_config(YAML::Load("{parity: mark}"), config, "serial");
  EXPECT_NE(parity.message().find("serial.parity"), std::string::npos);
  const core::Status type =
      read_serial_port_config(YAML::Load("{data_bits: eight}"), config, "serial");
  EXPECT_NE(type.message().find("serial.data_bits"), std::string::npos);
}

}  // namespace
}  // namespace mwd::serial
