#include "mwd/gateway/gateway_config.hpp"

#include <optional>
#include <utility>
#include <vector>

#include "mwd/runtime/peer_text.hpp"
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
  status = runtime::reject_unknown_keys(
      section, {"path", "batch_size", "flush_interval_ms", "max_backlog"}, where);
  if (!status.ok()) return status;
  status = runtime::read_optional(section, "path", config.log_store.path, where);
  if (!status.ok()) return status;
  long long batch = static_cast<long long>(config.log_writer.batch_size);
  status = runtime::read_optional(section, "batch_size", batch, where);
  if (!status.ok()) return status;
  if (batch < 1) return invalid(where + ".batch_size: must be at least 1");
  config.log_writer.batch_size = static_cast<std::size_t>(batch);
  long long backlog = static_cast<long long>(config.log_writer.max_backlog);
  status = runtime::read_optional(section, "max_backlog", backlog, where);
  if (!status.ok()) return status;
  if (backlog < 1) return invalid(where + ".max_backlog: must be at least 1");
  config.log_writer.max_backlog = static_cast<std::size_t>(backlog);
  return read_ms(section, "flush_interval_ms", config.log_writer.flush_interval, where);
}

// The item map's keys, each with its field.
const std::vector<std::pair<const char*, std::optional<wits::ItemId> wits::ItemMap::*>>&
item_fields() {
  static const std::vector<std::pair<const char*, std::optional<wits::ItemId> wits::ItemMap::*>>
      fields{{"survey_measured_depth", &wits::ItemMap::survey_measured_depth},
             {"survey_vertical_depth", &wits::ItemMap::survey_vertical_depth},
             {"survey_inclination", &wits::ItemMap::survey_inclination},
             {"survey_azimuth", &wits::ItemMap::survey_azimuth},
             {"survey_magnetic_toolface", &wits::ItemMap::survey_magnetic_toolface},
             {"survey_gravity_toolface", &wits::ItemMap::survey_gravity_toolface},
             {"survey_north", &wits::ItemMap::survey_north},
             {"survey_east", &wits::ItemMap::survey_east},
             {"survey_dogleg_severity", &wits::ItemMap::survey_dogleg_severity},
             {"live_gravity_toolface", &wits::ItemMap::live_gravity_toolface},
             {"live_magnetic_toolface", &wits::ItemMap::live_magnetic_toolface},
             {"heartbeat", &wits::ItemMap::heartbeat}};
  return fields;
}

core::Status read_wits_items(const YAML::Node& node, wits::ItemMap& items,
                             const std::string& where) {
  core::Status status = check_map(node, where);
  if (!status.ok() || !node) return status;
  std::vector<std::string> known;
  for (const auto& field : item_fields()) known.emplace_back(field.first);
  status = runtime::reject_unknown_keys(node, known, where);
  if (!status.ok()) return status;
  for (const auto& [key, member] : item_fields()) {
    if (!node[key]) continue;
    int number = -1;
    status = runtime::read_optional(node, key, number, where);
    if (!status.ok()) return status;
    if (number == 0) {
      (items.*member).reset();
      continue;
    }
    auto id = wits::item_id_from_number(number);
    if (!id.ok()) return invalid(where + "." + key + ": " + id.status().message());
    items.*member = id.value();
  }
  return {};
}

core::Status read_tie_on(const YAML::Node& node, core::survey::TieOn& tie_on,
                         const std::string& where) {
  core::Status status = check_map(node, where);
  if (!status.ok() || !node) return status;
  status = runtime::reject_unknown_keys(node, {"md", "inc", "azi", "tvd", "north", "east"}, where);
  if (!status.ok()) return status;
  for (core::Status st : {runtime::read_optional(node, "md", tie_on.md, where),
                          runtime::read_optional(node, "inc", tie_on.inc_deg, where),
                          runtime::read_optional(node, "azi", tie_on.azi_deg, where),
                          runtime::read_optional(node, "tvd", tie_on.tvd, where),
                          runtime::read_optional(node, "north", tie_on.north, where),
                          runtime::read_optional(node, "east", tie_on.east, where)}) {
    if (!st.ok()) return st;
  }
  core::survey::TrajectoryOptions options;
  options.tie_on = tie_on;
  if (auto valid = core::survey::validate_options(options); !valid.ok()) {
    return invalid(where + ": " + valid.message());
  }
  return {};
}

core::Status read_wits_section(const YAML::Node& section, WitsConfig& config,
                               const std::string& where) {
  core::Status status = check_map(section, where);
  if (!status.ok() || !section) return status;
  std::vector<std::string> known = serial::serial_port_keys();
  known.insert(known.end(), {"enabled", "tcp_port", "tcp_bind", "decimals", "live_interval_ms",
                             "heartbeat_interval_ms", "well_id", "items", "tie_on"});
  status = runtime::reject_unknown_keys(section, known, where);
  if (!status.ok()) return status;
  for (core::Status st :
       {serial::read_serial_port_config(section, config.line, where),
        runtime::read_optional(section, "enabled", config.enabled, where),
        runtime::read_optional(section, "tcp_port", config.tcp_port, where),
        runtime::read_optional(section, "tcp_bind", config.tcp_bind, where),
        runtime::read_optional(section, "decimals", config.decimals, where),
        runtime::read_optional(section, "well_id", config.well_id, where),
        read_ms(section, "live_interval_ms", config.live_interval, where),
        read_ms(section, "heartbeat_interval_ms", config.heartbeat_interval, where),
        read_wits_items(section["items"], config.items, where + ".items"),
        read_tie_on(section["tie_on"], config.tie_on, where + ".tie_on")}) {
    if (!st.ok()) return st;
  }
  return check_wits_config(config);
}

}  // namespace

core::Status read_gateway_config(const YAML::Node& root, GatewayAppConfig& config,
                                 const std::string& where) {
  if (!root || root.IsNull()) return {};
  if (!root.IsMap()) return invalid(where + ": the config must be a map of sections");
  core::Status status = runtime::reject_unknown_keys(
      root, {"log_level", "bus", "health_interval_ms", "serial", "log_store", "wits"}, where);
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
  status = read_log_store_section(root["log_store"], config, where + ".log_store");
  if (!status.ok()) return status;
  return read_wits_section(root["wits"], config.wits, where + ".wits");
}

core::Status check_gateway_config(const GatewayAppConfig& config) {
  if (config.gateway.line.device.empty()) {
    return invalid("no serial device: set serial.device or --device");
  }
  if (config.gateway.tool_id.empty()) {
    return invalid("empty tool id: set serial.tool_id or --tool-id (the line carries one tool)");
  }
  if (const core::Status valid = runtime::check_tool_id(config.gateway.tool_id); !valid.ok()) {
    return invalid("serial.tool_id / --tool-id: " + valid.message());
  }
  if (config.log_store.path.empty()) {
    return invalid("no log store: set log_store.path or --log-store");
  }
  // The batch being retried is never shed, so the backlog must hold at least one.
  if (config.log_writer.max_backlog < config.log_writer.batch_size) {
    return invalid("log_store.max_backlog / --log-max-backlog (" +
                   std::to_string(config.log_writer.max_backlog) +
                   ") is below log_store.batch_size (" +
                   std::to_string(config.log_writer.batch_size) + ")");
  }
  const core::Status line = serial::validate(config.gateway.line);
  if (!line.ok()) return line;
  if (config.wits.enabled) {
    if (const core::Status wits = check_wits_config(config.wits); !wits.ok()) return wits;
    if (!config.wits.line.device.empty()) {
      if (config.wits.line.device == config.gateway.line.device) {
        return invalid("wits.device is the legacy line's device: WITS needs a second device");
      }
      const core::Status wits_line = serial::validate(config.wits.line);
      if (!wits_line.ok()) return wits_line;
    }
  }
  return {};
}

}  // namespace mwd::gateway
