#include "dashboard_config.hpp"

#include <cmath>

#include "mwd/runtime/yaml_config.hpp"

namespace mwd::dashboard {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

}  // namespace

core::Status parse_listen(const std::string& text, ServerOptions& server) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return invalid("listen: '" + text + "' is not ADDRESS:PORT (e.g. 0.0.0.0:8080)");
  }
  std::string address = text.substr(0, colon);
  if (address.size() > 2 && address.front() == '[' && address.back() == ']') {
    address = address.substr(1, address.size() - 2);
  }
  const std::string port_text = text.substr(colon + 1);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5) {
    return invalid("listen: port '" + port_text + "' is not a number 0..65535");
  }
  const long port = std::stol(port_text);
  if (port > 65535) return invalid("listen: port " + port_text + " is above 65535");
  server.address = address;
  server.port = static_cast<std::uint16_t>(port);
  return {};
}

core::Status read_dashboard_config(const YAML::Node& section, DashboardConfig& config,
                                   const std::string& where) {
  if (!section || section.IsNull()) return {};
  std::string listen, north;
  std::size_t max_clients = config.server.max_clients;
  std::size_t max_message_bytes = config.server.max_message_bytes;
  std::size_t queue_messages = config.server.queue_messages;
  std::size_t client_buffer_bytes = config.server.socket_buffer_bytes;
  for (core::Status st :
       {runtime::reject_unknown_keys(
            section,
            {"listen", "north", "vs_azimuth_deg", "browser_rate_hz", "max_clients",
             "max_message_bytes", "queue_messages", "client_buffer_bytes", "stall_timeout_s"},
            where),
        runtime::read_optional(section, "listen", listen, where),
        runtime::read_optional(section, "north", north, where),
        runtime::read_optional(section, "vs_azimuth_deg", config.model.vs_azimuth_deg, where),
        runtime::read_optional(section, "browser_rate_hz", config.server.browser_rate_hz, where),
        runtime::read_optional(section, "max_clients", max_clients, where),
        runtime::read_optional(section, "max_message_bytes", max_message_bytes, where),
        runtime::read_optional(section, "queue_messages", queue_messages, where),
        runtime::read_optional(section, "client_buffer_bytes", client_buffer_bytes, where),
        runtime::read_optional(section, "stall_timeout_s", config.server.stall_timeout_s, where)}) {
    if (!st.ok()) return st;
  }
  if (!listen.empty()) {
    if (auto st = parse_listen(listen, config.server); !st.ok()) {
      return invalid(where + ": " + st.message());
    }
  }
  if (!north.empty()) {
    auto kind = core::survey::parse_north_kind(north);
    if (!kind.ok()) return invalid(where + ": north: " + kind.status().message());
    config.model.north = *kind;
  }
  config.server.max_clients = max_clients;
  config.server.max_message_bytes = max_message_bytes;
  config.server.queue_messages = queue_messages;
  config.server.socket_buffer_bytes = client_buffer_bytes;
  return {};
}

core::Status validate_dashboard_config(const DashboardConfig& config) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(config.server.browser_rate_hz) || config.server.browser_rate_hz > 100.0) {
    return invalid("browser_rate_hz must be in (0, 100]");
  }
  if (!positive(config.server.stall_timeout_s)) return invalid("stall_timeout_s must be positive");
  if (!std::isfinite(config.model.vs_azimuth_deg) || config.model.vs_azimuth_deg < 0.0 ||
      config.model.vs_azimuth_deg > 360.0) {
    return invalid("vs_azimuth_deg must be in [0, 360]");
  }
  if (config.server.max_clients < 1) return invalid("max_clients must be at least 1");
  if (config.server.queue_messages < 1) return invalid("queue_messages must be at least 1");
  if (config.server.max_message_bytes < 1024) {
    return invalid("max_message_bytes must be at least 1024");
  }
  if (config.server.socket_buffer_bytes < 1024) {
    return invalid("client_buffer_bytes must be at least 1024");
  }
  return {};
}

}  // namespace mwd::dashboard
