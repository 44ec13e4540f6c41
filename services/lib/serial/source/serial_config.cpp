#include "mwd/serial/serial_config.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace mwd::serial {
namespace {

core::Status invalid(std::string message) {
  return core::Status{core::StatusCode::kInvalidArgument, std::move(message)};
}

// A whole decimal number (base 0 for the header: 0x.., 0..); nothing else on the line.
bool parse_integer(std::string_view text, int base, long& value) {
  const std::string copy(text);
  if (copy.empty() || copy.size() > 20) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtol(copy.c_str(), &end, base);
  return errno == 0 && end != copy.c_str() && *end == '\0';
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

}  // namespace

const std::vector<int>& supported_baud_rates() {
  static const std::vector<int> kRates{300,   600,   1200,   2400,   4800,   9600,  19200,
                                       38400, 57600, 115200, 230400, 460800, 921600};
  return kRates;
}

std::string supported_baud_rates_text() {
  std::string text;
  for (int rate : supported_baud_rates()) {
    text += (text.empty() ? "" : ", ") + std::to_string(rate);
  }
  return text;
}

core::Status check_baud(int baud) {
  for (int rate : supported_baud_rates()) {
    if (rate == baud) return {};
  }
  return invalid("unsupported baud rate " + std::to_string(baud) +
                 " (supported: " + supported_baud_rates_text() + ")");
}

core::Result<int> parse_baud(std::string_view text) {
  long value = 0;
  if (!parse_integer(text, 10, value) || value <= 0 || value > 10000000) {
    return invalid("baud rate '" + std::string(text) +
                   "' is not a number (supported: " + supported_baud_rates_text() + ")");
  }
  const core::Status status = check_baud(static_cast<int>(value));
  if (!status.ok()) return status;
  return static_cast<int>(value);
}

core::Result<Parity> parse_parity(std::string_view text) {
  const std::string name = lower(text);
  if (name == "none" || name == "n") return Parity::kNone;
  if (name == "even" || name == "e") return Parity::kEven;
  if (name == "odd" || name == "o") return Parity::kOdd;
  return invalid("parity '" + std::string(text) + "' is not one of none, even, odd");
}

core::Result<int> parse_data_bits(std::string_view text) {
  long value = 0;
  if (!parse_integer(text, 10, value) || value < 5 || value > 8) {
    return invalid("data bits '" + std::string(text) + "' is not one of 5, 6, 7, 8");
  }
  return static_cast<int>(value);
}

core::Result<int> parse_stop_bits(std::string_view text) {
  long value = 0;
  if (!parse_integer(text, 10, value) || (value != 1 && value != 2)) {
    return invalid("stop bits '" + std::string(text) + "' is not 1 or 2");
  }
  return static_cast<int>(value);
}

std::string parity_name(Parity parity) {
  switch (parity) {
    case Parity::kEven:
      return "even";
    case Parity::kOdd:
      return "odd";
    case Parity::kNone:
      break;
  }
  return "none";
}

std::string framing_name(const SerialPortConfig& config) {
  const char parity = config.parity == Parity::kEven  ? 'E'
                      : config.parity == Parity::kOdd ? 'O'
                                                      : 'N';
  return std::to_string(config.data_bits) + parity + std::to_string(config.stop_bits);
}

core::Status validate(const SerialPortConfig& config) {
  core::Status status = check_baud(config.baud);
  if (!status.ok()) return status;
  if (config.data_bits < 5 || config.data_bits > 8) {
    return invalid("data bits " + std::to_string(config.data_bits) + " is not one of 5, 6, 7, 8");
  }
  if (config.stop_bits != 1 && config.stop_bits != 2) {
    return invalid("stop bits " + std::to_string(config.stop_bits) + " is not 1 or 2");
  }
  return {};
}

int bits_per_character(const SerialPortConfig& config) {
  return 1 + config.data_bits + (config.parity == Parity::kNone ? 0 : 1) + config.stop_bits;
}

std::chrono::nanoseconds transmission_time(const SerialPortConfig& config, std::size_t bytes) {
  if (config.baud <= 0) return std::chrono::nanoseconds{0};
  const long long bits = static_cast<long long>(bytes) * bits_per_character(config);
  // Rounded up: pacing to a time shorter than the line needs would build a backlog.
  const long long ns = (bits * 1000000000LL + config.baud - 1) / config.baud;
  return std::chrono::nanoseconds{ns};
}

double legacy_frame_seconds(const SerialPortConfig& config) {
  if (config.baud <= 0) return 0.0;
  return 7.0 * bits_per_character(config) / config.baud;
}

core::Result<std::uint8_t> parse_header_byte(std::string_view text) {
  long value = 0;
  if (!parse_integer(text, 0, value) || value < 0 || value > 255) {
    return invalid("header '" + std::string(text) +
                   "' is not a byte (write it as 0xFF, 255 or 0377)");
  }
  return static_cast<std::uint8_t>(value);
}

std::string header_byte_text(std::uint8_t header) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", header);
  return text;
}

}  // namespace mwd::serial
