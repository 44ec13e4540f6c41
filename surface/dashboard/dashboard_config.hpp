#pragma once
// The dashboard's settings: the `dashboard:` section of its YAML config and the --listen form.
//
// What can fail: parse_listen (kInvalidArgument: not ADDR:PORT with a port 0..65535),
// read_dashboard_config (kInvalidArgument naming the file and key: an unknown key, a value of
// the wrong type or out of range, an unknown north reference).

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "dashboard_model.hpp"
#include "dashboard_server.hpp"
#include "mwd/core/status.hpp"

namespace mwd::dashboard {

struct DashboardConfig {
  ServerOptions server;
  ModelOptions model;
  double health_interval_s = 1.0;
};

// "127.0.0.1:8080", "0.0.0.0:80", "[::1]:8080" -> address and port.
core::Status parse_listen(const std::string& text, ServerOptions& server);

// Keys: listen, north (magnetic|true|grid), vs_azimuth_deg, browser_rate_hz, max_clients,
// max_message_bytes, queue_messages, client_buffer_bytes, stall_timeout_s.
core::Status read_dashboard_config(const YAML::Node& section, DashboardConfig& config,
                                   const std::string& where);

// Ranges: rates and timeouts positive and finite, max_clients >= 1, sizes >= 1024 bytes.
core::Status validate_dashboard_config(const DashboardConfig& config);

}  // namespace mwd::dashboard
