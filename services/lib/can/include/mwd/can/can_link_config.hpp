#pragma once
// The `can:` section shared by mwd-acquisition (CAN output) and mwd-can-bridge, so both sides
// of the bus read the interface and the node map the same way:
//
//   can:
//     interface: vcan0            # the SocketCAN interface
//     nodes: {tool-1: 1}          # tool id -> node id 1..127; default: tool-<n> is node n
//     send_timeout_ms: 100        # sender: how long a full transmit queue is waited for
//     reorder_window: 2           # bridge: sequences per node open at once (1..16)
//     reconnect_interval_ms: 500  # bridge: how often a failed port is reopened
//     kernel_filters: true        # bridge: CAN_RAW_FILTER on the configured nodes' ids
//
// What can fail: read_can_link_config() refuses (kInvalidArgument, naming where.key) an unknown
// key, a wrong type, a node id outside 1..127, a timeout or interval that is not positive, a
// reorder window outside 1..16.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/can/node_map.hpp"
#include "mwd/core/status.hpp"

namespace mwd::can {

struct CanLinkConfig {
  std::string interface = "vcan0";
  std::vector<std::pair<std::string, std::uint8_t>> nodes;  // empty: default naming
  int send_timeout_ms = 100;
  std::uint32_t reorder_window = 2;
  int reconnect_interval_ms = 500;
  bool kernel_filters = true;
};

core::Status read_can_link_config(const YAML::Node& node, CanLinkConfig& config,
                                  const std::string& where);

// Parses "tool-1=1" (a --node flag).
core::Result<std::pair<std::string, std::uint8_t>> parse_node_assignment(const std::string& text);

// The node map: the explicit pairs when given, else default naming of `tools`.
core::Result<NodeMap> make_node_map(const CanLinkConfig& config,
                                    const std::vector<std::string>& tools);

}  // namespace mwd::can
