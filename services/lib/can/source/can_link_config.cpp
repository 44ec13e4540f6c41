#include "mwd/can/can_link_config.hpp"

#include <cctype>

#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::can {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

}  // namespace

core::Status read_can_link_config(const YAML::Node& node, CanLinkConfig& config,
                                  const std::string& where) {
  if (!node) return {};
  if (!node.IsMap()) return invalid(where + ": expected a map of keys");
  if (core::Status st =
          runtime::reject_unknown_keys(node,
                                       {"interface", "nodes", "send_timeout_ms", "reorder_window",
                                        "reconnect_interval_ms", "kernel_filters"},
                                       where);
      !st.ok()) {
    return st;
  }
  for (core::Status st :
       {runtime::read_optional(node, "interface", config.interface, where),
        runtime::read_optional(node, "send_timeout_ms", config.send_timeout_ms, where),
        runtime::read_optional(node, "reorder_window", config.reorder_window, where),
        runtime::read_optional(node, "reconnect_interval_ms", config.reconnect_interval_ms, where),
        runtime::read_optional(node, "kernel_filters", config.kernel_filters, where)}) {
    if (!st.ok()) return st;
  }
  if (config.interface.empty()) return invalid(where + ".interface: empty");
  if (config.send_timeout_ms <= 0) return invalid(where + ".send_timeout_ms: must be > 0");
  if (config.reconnect_interval_ms <= 0) {
    return invalid(where + ".reconnect_interval_ms: must be > 0");
  }
  if (config.reorder_window < 1 || config.reorder_window > 16) {
    return invalid(where + ".reorder_window: must be 1..16");
  }
  if (const YAML::Node nodes = node["nodes"]) {
    if (!nodes.IsMap()) return invalid(where + ".nodes: expected a map of tool id: node id");
    config.nodes.clear();
    for (const auto& entry : nodes) {
      const std::string tool = entry.first.as<std::string>();
      int id = 0;
      try {
        id = entry.second.as<int>();
      } catch (const YAML::Exception&) {
        return invalid(where + ".nodes." + tool + ": not a whole number");
      }
      if (id < 1 || id > 127) {
        return invalid(where + ".nodes." + tool + ": node id " + std::to_string(id) +
                       " outside 1..127");
      }
      config.nodes.emplace_back(tool, static_cast<std::uint8_t>(id));
    }
  }
  return {};
}

core::Result<std::pair<std::string, std::uint8_t>> parse_node_assignment(const std::string& text) {
  const auto eq = text.find('=');
  const std::string tool = eq == std::string::npos ? "" : text.substr(0, eq);
  const std::string digits = eq == std::string::npos ? "" : text.substr(eq + 1);
  bool numeric = !digits.empty() && digits.size() <= 3;
  for (char c : digits) numeric = numeric && std::isdigit(static_cast<unsigned char>(c));
  const int id = numeric ? std::stoi(digits) : 0;
  if (tool.empty() || id < 1 || id > 127) {
    return invalid("--node '" + text + "': expected TOOL=NODE with NODE in 1..127");
  }
  return std::make_pair(tool, static_cast<std::uint8_t>(id));
}

core::Result<NodeMap> make_node_map(const CanLinkConfig& config,
                                    const std::vector<std::string>& tools) {
  // Tool ids enter here, from the config and the flags: the samples on the bus carry them.
  for (const auto& [tool, node] : config.nodes) {
    if (core::Status st = runtime::check_tool_id(tool); !st.ok()) {
      return invalid("can.nodes (node " + std::to_string(node) + "): " + st.message());
    }
  }
  for (const std::string& tool : tools) {
    if (core::Status st = runtime::check_tool_id(tool); !st.ok())
      return invalid("tool: " + st.message());
  }
  if (!config.nodes.empty()) return NodeMap::from_pairs(config.nodes);
  return NodeMap::by_default_naming(tools);
}

}  // namespace mwd::can
