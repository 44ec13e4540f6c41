#pragma once
// The line keys of a service's `serial:` YAML section, shared by every program on the line.

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"
#include "mwd/serial/serial_config.hpp"

namespace mwd::serial {

// device, baud, data_bits, parity, stop_bits: the keys read_serial_port_config knows.
const std::vector<std::string>& serial_port_keys();

// Reads the line keys present in `section` into config (absent keys keep their values) and
// validates the result. Unknown keys are the caller's to reject (sections carry more keys).
// Fails with kInvalidArgument naming `where.key` on a wrong type or an unsupported value.
core::Status read_serial_port_config(const YAML::Node& section, SerialPortConfig& config,
                                     const std::string& where);

}  // namespace mwd::serial
