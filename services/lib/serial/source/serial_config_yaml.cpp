#include "mwd/serial/serial_config_yaml.hpp"

#include "mwd/runtime/yaml_config.hpp"

namespace mwd::serial {

const std::vector<std::string>& serial_port_keys() {
  static const std::vector<std::string> kKeys{"device", "baud", "data_bits", "parity", "stop_bits"};
  return kKeys;
}

core::Status read_serial_port_config(const YAML::Node& section, SerialPortConfig& config,
                                     const std::string& where) {
  if (!section) return validate(config);
  if (!section.IsMap()) {
    return core::Status{core::StatusCode::kInvalidArgument, where + " must be a map"};
  }
  core::Status status = runtime::read_optional(section, "device", config.device, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(section, "baud", config.baud, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(section, "data_bits", config.data_bits, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(section, "stop_bits", config.stop_bits, where);
  if (!status.ok()) return status;
  std::string parity = parity_name(config.parity);
  status = runtime::read_optional(section, "parity", parity, where);
  if (!status.ok()) return status;
  const core::Result<Parity> parsed = parse_parity(parity);
  if (!parsed.ok()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        where + ".parity: " + parsed.status().message()};
  }
  config.parity = *parsed;
  status = validate(config);
  if (!status.ok()) {
    return core::Status{core::StatusCode::kInvalidArgument, where + ": " + status.message()};
  }
  return {};
}

}  // namespace mwd::serial
