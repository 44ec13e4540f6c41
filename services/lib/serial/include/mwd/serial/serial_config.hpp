#pragma once
// What a serial line is configured with, its text forms, and the time a legacy frame takes on
// it. Pure values: nothing here touches a device.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::serial {

enum class Parity { kNone, kEven, kOdd };

struct SerialPortConfig {
  std::string device;  // e.g. /dev/ttyS0, /dev/ttyUSB0, a pty slave
  int baud = 9600;     // one of supported_baud_rates()
  int data_bits = 8;   // 5..8
  Parity parity = Parity::kNone;
  int stop_bits = 1;  // 1 or 2
};

// The rates the port accepts (the POSIX/Linux standard speeds from 300 to 921600), ascending.
const std::vector<int>& supported_baud_rates();
// "300, 600, ..., 921600", for error messages.
std::string supported_baud_rates_text();

// Each fails with kInvalidArgument naming the value and the accepted ones.
core::Result<int> parse_baud(std::string_view text);  // a number in supported_baud_rates()
core::Status check_baud(int baud);
core::Result<Parity> parse_parity(std::string_view text);  // none|even|odd (or N|E|O)
core::Result<int> parse_data_bits(std::string_view text);  // 5..8
core::Result<int> parse_stop_bits(std::string_view text);  // 1|2
std::string parity_name(Parity parity);                    // "none", "even", "odd"
// "8N1", "7E2", ...
std::string framing_name(const SerialPortConfig& config);

// Checks every field but the device (baud supported, data bits 5..8, stop bits 1 or 2).
core::Status validate(const SerialPortConfig& config);

// Bits one character occupies on the line: start + data + parity + stop.
int bits_per_character(const SerialPortConfig& config);
// Time `bytes` characters take at the config's baud and framing; 7 bytes at 9600 8N1 are
// 70 bits, 7.2917 ms. The config must be valid (a baud of 0 gives 0).
std::chrono::nanoseconds transmission_time(const SerialPortConfig& config, std::size_t bytes);
// Seconds per 7-byte legacy frame.
double legacy_frame_seconds(const SerialPortConfig& config);

// A legacy frame header written as "0xFF", "255" or "0377". Fails on anything that is not an
// integer in [0, 255]; whether the byte can serve as a header is the codec's check.
core::Result<std::uint8_t> parse_header_byte(std::string_view text);
std::string header_byte_text(std::uint8_t header);  // "0xFF"

}  // namespace mwd::serial
