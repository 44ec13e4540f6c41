#include "mwd/gateway/gateway_config.hpp"

#include <vector>

#include "mwd/runtime/yaml_config.hpp"
#include "mwd/serial/serial_config_yaml.hpp"

namespace mwd::gateway {
namespace {

core::Status invalid(std::string message) {
  return core::Status{core::StatusCode::kInvalidArgument, std::move(message)};
}

core::Status read_ms(const YAML::Node& node, const std::string& key,
                     std::chrono::milliseconds& value, const std::string& where) {
  long long ms = value.count();
  core::Status status = runtime::read_optional(node, key, ms, where);
  if (!status.ok()) return status;
  if (ms < 0) return invalid(where + "." + key + ": " + std::to_string(ms) + " is negative");
  value = std::chrono::milliseconds{ms};
  return {};
}

core::Status check_map(const YAML::Node& node, const std::string& where) {
  if (node && !node.IsMap()) return invalid(where + " must be a map");
  return {};
}

core::Status read_serial_section(const YAML::Node& section, GatewayConfig& config,
                                 const std::string& where) {
  core::Status status = check_map(section, where);
  if (!status.ok() || !section) return status;
  std::vector<std::string> known = serial::serial_port_keys();
  known.insert(known.end(), {"header", "tool_id", "min_interval_ms", "reject_suspect",
                             "write_timeout_ms", "max_age_ms"});
  status = runtime::reject_unknown_keys(section, known, where);
  if (!status.ok()) return status;
  status = serial::read_serial_port_config(section, config.line, where);
  if (!status.ok()) return status;
  std::string header = serial::header_byte_text(config.header);
  status = runtime::read_optional(section, "header", header, where);
  if (!status.ok()) return status;
  const core::Result<std::uint8_t> parsed = serial::parse_header_byte(header);
  if (!parsed.ok()) return invalid(where + ".header: " + parsed.status().message());
  if (!core::is_valid_legacy_header(*parsed)) {
    return invalid(where + ".header: " + serial::header_byte_text(*parsed) +
                   " is a valid BCD byte; a legacy header needs a nibble above 9");
  }
  config.header = *parsed;
  status = runtime::read_optional(section, "tool_id", config.tool_id, where);
  if (!status.ok()) return status;
  status = read_ms(section, "min_interval_ms", config.min_interval, where);
  if (!status.ok()) return status;
  status = read_ms(section, "write_timeout_ms", config.write_timeout, where);
  if (!status.ok()) return status;
  status = read_ms(section, "max_age_ms", config.max_age, where);
  if (!status.ok()) return status;
  return runtime::read_optional(section, "reject_suspect", config.reject_suspect, where);
}

core::Status read_log_store_section(const YAML::Node& section, GatewayAppConfig& config,
                                    const std::string& where) {
  core::Status status = check_map(section, where);
  if (!status.ok() || !section) return status;
  status =
      runtime::reject_unknown_keys(section, {"path", "batch_size", "flush_interval_ms"}, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(section, "path", config.log_store.path, where);
  if (!status.ok()) return status;
  long long batch = static_cast<long long>(config.log_writer.batch_size);
  status = runtime::read_optional(section, "batch_size", batch, where);
  if (!status.ok()) return status;
  if (batch < 1) return invalid(where + ".batch_size: must be at least 1");
  config.log_writer.batch_size = static_cast<std::size_t>(batch);
  return read_ms(section, "flush_interval_ms", config.log_writer.flush_interval, where);
}

}  // namespace

core::Status read_gateway_config(const YAML::Node& root, GatewayAppConfig& config,
                                 const std::string& where) {
  if (!root || root.IsNull()) return {};
  if (!root.IsMap()) return invalid(where + ": the config must be a map of sections");
  core::Status status = runtime::reject_unknown_keys(
      root, {"log_level", "bus", "health_interval_ms", "serial", "log_store"}, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(root, "log_level", config.log_level, where);
  if (!status.ok()) return status;
  status = read_ms(root, "health_interval_ms", config.health_interval, where);
  if (!status.ok()) return status;
  if (config.health_interval.count() == 0) {
    return invalid(where + ".health_interval_ms: must be above 0");
  }
  status = read_serial_section(root["serial"], config.gateway, where + ".serial");
  if (!status.ok()) return status;
  return read_log_store_section(root["log_store"], config, where + ".log_store");
}

core::Status check_gateway_config(const GatewayAppConfig& config) {
  if (config.gateway.line.device.empty()) {
    return invalid("no serial device: set serial.device or --device");
  }
  if (config.gateway.tool_id.empty()) {
    return invalid("empty tool id: set serial.tool_id or --tool-id (the line carries one tool)");
  }
  if (config.log_store.path.empty()) {
    return invalid("no log store: set log_store.path or --log-store");
  }
  const core::Status line = serial::validate(config.gateway.line);
  if (!line.ok()) return line;
  return {};
}

}  // namespace mwd::gateway
