#pragma once
// The command-line flags of a serial line, shared by every tool that opens one: --device,
// --baud, --data-bits, --parity, --stop-bits. They override a config file's `serial:` section.
//
// apply_serial_line_flags fails (kInvalidArgument) naming the flag whose value does not parse.

#include <optional>
#include <string>

#include "mwd/core/status.hpp"
#include "mwd/serial/serial_config.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace mwd::serial {

struct SerialLineFlags {
  std::optional<std::string> device, baud, data_bits, parity, stop_bits;
};

// Returns the --device option, for tools that offer an alternative to it.
CLI::Option* add_serial_line_flags(CLI::App& app, SerialLineFlags& flags);

core::Status apply_serial_line_flags(const SerialLineFlags& flags, SerialPortConfig& line);

}  // namespace mwd::serial
