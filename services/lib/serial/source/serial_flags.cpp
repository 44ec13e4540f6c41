#include "mwd/serial/serial_flags.hpp"

#include <CLI/CLI.hpp>

namespace mwd::serial {
namespace {

// Parses an optional flag value into target with parse; a failure names the flag.
template <typename T, typename Parse>
core::Status apply(const std::optional<std::string>& text, const char* flag, T& target,
                   Parse parse) {
  if (!text) return {};
  auto parsed = parse(*text);
  if (!parsed.ok()) {
    return {core::StatusCode::kInvalidArgument,
            std::string(flag) + ": " + parsed.status().message()};
  }
  target = *parsed;
  return {};
}

}  // namespace

CLI::Option* add_serial_line_flags(CLI::App& app, SerialLineFlags& flags) {
  CLI::Option* device = app.add_option("--device", flags.device, "serial device (serial.device)");
  app.add_option("--baud", flags.baud, "line rate (serial.baud; default 9600)");
  app.add_option("--data-bits", flags.data_bits, "5..8 (serial.data_bits; default 8)");
  app.add_option("--parity", flags.parity, "none | even | odd (serial.parity; default none)");
  app.add_option("--stop-bits", flags.stop_bits, "1 | 2 (serial.stop_bits; default 1)");
  return device;
}

core::Status apply_serial_line_flags(const SerialLineFlags& flags, SerialPortConfig& line) {
  if (flags.device) line.device = *flags.device;
  for (core::Status status :
       {apply(flags.baud, "--baud", line.baud, parse_baud),
        apply(flags.data_bits, "--data-bits", line.data_bits, parse_data_bits),
        apply(flags.parity, "--parity", line.parity, parse_parity),
        apply(flags.stop_bits, "--stop-bits", line.stop_bits, parse_stop_bits)}) {
    if (!status.ok()) return status;
  }
  return {};
}

}  // namespace mwd::serial
