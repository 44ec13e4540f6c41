#include "mwd/acquisition/service_config.hpp"

#include <cmath>

#include "mwd/drivers/linux_bus.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::acquisition {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

core::Status read_hardware(const YAML::Node& node, HardwareConfig& hw, const std::string& where) {
  if (!node) return {};
  if (!node.IsMap()) return invalid(where + ": expected a map of keys");
  if (core::Status st = runtime::reject_unknown_keys(
          node,
          {"spi_device", "spi_speed_hz", "i2c_device", "i2c_address", "tool_id", "rate_hz", "gain"},
          where);
      !st.ok()) {
    return st;
  }
  for (core::Status st : {runtime::read_optional(node, "spi_device", hw.spi_device, where),
                          runtime::read_optional(node, "spi_speed_hz", hw.spi_speed_hz, where),
                          runtime::read_optional(node, "i2c_device", hw.i2c_device, where),
                          runtime::read_optional(node, "i2c_address", hw.i2c_address, where),
                          runtime::read_optional(node, "tool_id", hw.tool_id, where),
                          runtime::read_optional(node, "rate_hz", hw.rate_hz, where),
                          runtime::read_optional(node, "gain", hw.gain, where)}) {
    if (!st.ok()) return st;
  }
  return {};
}

}  // namespace

OutputKind parse_output_kind(const std::string& text, bool& ok) {
  ok = text == "dds" || text == "can";
  return text == "can" ? OutputKind::kCan : OutputKind::kDds;
}

SourceKind parse_source_kind(const std::string& text, bool& ok) {
  ok = text == "simulator" || text == "hardware";
  return text == "hardware" ? SourceKind::kHardware : SourceKind::kSimulator;
}

core::Status read_service_config(const YAML::Node& root, ServiceConfig& config,
                                 const std::string& where) {
  if (!root || root.IsNull()) return {};  // an empty file: every default
  if (!root.IsMap()) return invalid(where + ": a config file is a map of keys");
  if (core::Status st = runtime::reject_unknown_keys(
          root,
          {"log_level", "bus", "source", "scenario", "rate_hz", "tools", "max_samples",
           "health_interval_s", "wait_for_readers_s", "min_readers", "hardware", "output", "can"},
          where);
      !st.ok()) {
    return st;
  }
  std::string source = "simulator";
  std::string output = "dds";
  double rate_hz = 0.0;
  for (core::Status st :
       {runtime::read_optional(root, "log_level", config.log_level, where),
        runtime::read_optional(root, "source", source, where),
        runtime::read_optional(root, "output", output, where),
        runtime::read_optional(root, "scenario", config.scenario, where),
        runtime::read_optional(root, "rate_hz", rate_hz, where),
        runtime::read_optional(root, "tools", config.tools, where),
        runtime::read_optional(root, "max_samples", config.max_samples, where),
        runtime::read_optional(root, "health_interval_s", config.health_interval_s, where),
        runtime::read_optional(root, "wait_for_readers_s", config.wait_for_readers_s, where),
        runtime::read_optional(root, "min_readers", config.min_readers, where)}) {
    if (!st.ok()) return st;
  }
  bool known = false;
  config.source = parse_source_kind(source, known);
  if (!known) return invalid(where + ".source: '" + source + "' is not simulator or hardware");
  config.output = parse_output_kind(output, known);
  if (!known) return invalid(where + ".output: '" + output + "' is not dds or can");
  if (core::Status st = can::read_can_link_config(root["can"], config.can, where + ".can");
      !st.ok()) {
    return st;
  }
  if (root["rate_hz"]) config.rate_hz = rate_hz;
  return read_hardware(root["hardware"], config.hardware, where + ".hardware");
}

core::Status validate_service_config(const ServiceConfig& config, const std::string& where) {
  if (config.rate_hz && !(*config.rate_hz > 0.0 && std::isfinite(*config.rate_hz))) {
    return invalid(where + ".rate_hz: must be a positive number of Hz");
  }
  if (!(config.wait_for_readers_s >= 0.0) || !std::isfinite(config.wait_for_readers_s)) {
    return invalid(where + ".wait_for_readers_s: must be zero or positive");
  }
  if (config.min_readers < 1) return invalid(where + ".min_readers: must be at least 1");
  if (!(config.health_interval_s > 0.0) || !std::isfinite(config.health_interval_s)) {
    return invalid(where + ".health_interval_s: must be positive");
  }
  for (const auto& tool : config.tools) {
    if (tool.empty()) return invalid(where + ".tools: a tool id must not be empty");
    if (core::Status st = runtime::check_tool_id(tool); !st.ok()) {
      return invalid(where + ".tools: " + st.message());
    }
  }
  if (config.source != SourceKind::kHardware) return {};
  const HardwareConfig& hw = config.hardware;
  const double rate = config.rate_hz.value_or(hw.rate_hz);
  if (auto code = drivers::hmc5843::rate_code_for(rate); !code.ok()) {
    return invalid(where + (config.rate_hz ? ".rate_hz: " : ".hardware.rate_hz: ") +
                   code.status().message());
  }
  if (hw.spi_speed_hz == 0 || hw.spi_speed_hz > drivers::kMaxSpiSpeedHz) {
    return invalid(where + ".hardware.spi_speed_hz: must be in 1.." +
                   std::to_string(drivers::kMaxSpiSpeedHz));
  }
  if (hw.i2c_address < 0x03 || hw.i2c_address > 0x77) {
    return invalid(where + ".hardware.i2c_address: must be a 7-bit address in 0x03..0x77");
  }
  if (auto gain = drivers::hmc5843::counts_per_gauss(hw.gain); !gain.ok()) {
    return invalid(where + ".hardware.gain: " + gain.status().message());
  }
  if (hw.tool_id.empty()) return invalid(where + ".hardware.tool_id: must not be empty");
  if (core::Status st = runtime::check_tool_id(hw.tool_id); !st.ok()) {
    return invalid(where + ".hardware.tool_id: " + st.message());
  }
  if (!config.tools.empty()) {
    return invalid(where +
                   ".tools: only for the simulator (hardware names its tool in "
                   "hardware.tool_id)");
  }
  return {};
}

}  // namespace mwd::acquisition
