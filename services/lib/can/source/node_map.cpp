#include "mwd/can/node_map.hpp"

#include <cctype>

#include "mwd/can/frame_codec.hpp"

namespace mwd::can {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

}  // namespace

core::Result<NodeMap> NodeMap::from_pairs(
    const std::vector<std::pair<std::string, std::uint8_t>>& tool_to_node) {
  NodeMap map;
  for (const auto& [tool, node] : tool_to_node) {
    if (tool.empty()) return invalid("CAN node map: empty tool id");
    if (node < can::kMinNodeId || node > can::kMaxNodeId) {
      return invalid("CAN node map: tool " + tool + " has node id " + std::to_string(node) +
                     ", outside 1..127");
    }
    if (!map.by_tool_.emplace(tool, node).second) {
      return invalid("CAN node map: tool " + tool + " listed twice");
    }
    if (!map.by_node_.emplace(node, tool).second) {
      return invalid("CAN node map: node " + std::to_string(node) + " given to " +
                     map.by_node_.at(node) + " and " + tool);
    }
  }
  return map;
}

core::Result<std::uint8_t> NodeMap::default_node_for(const std::string& tool_id) {
  const std::string prefix = "tool-";
  const std::string digits =
      tool_id.compare(0, prefix.size(), prefix) == 0 ? tool_id.substr(prefix.size()) : "";
  bool all_digits = !digits.empty() && digits.size() <= 3;
  for (char c : digits) all_digits = all_digits && std::isdigit(static_cast<unsigned char>(c));
  const int n = all_digits ? std::stoi(digits) : 0;
  if (n < can::kMinNodeId || n > can::kMaxNodeId) {
    return invalid("tool '" + tool_id +
                   "' has no CAN node id: name it tool-<1..127> or give can.nodes in the config");
  }
  return static_cast<std::uint8_t>(n);
}

core::Result<NodeMap> NodeMap::by_default_naming(const std::vector<std::string>& tool_ids) {
  std::vector<std::pair<std::string, std::uint8_t>> pairs;
  for (const std::string& tool : tool_ids) {
    auto node = default_node_for(tool);
    if (!node.ok()) return node.status();
    pairs.emplace_back(tool, node.value());
  }
  return from_pairs(pairs);
}

std::optional<std::uint8_t> NodeMap::node_of(const std::string& tool_id) const {
  const auto it = by_tool_.find(tool_id);
  if (it == by_tool_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> NodeMap::tool_of(std::uint8_t node_id) const {
  const auto it = by_node_.find(node_id);
  if (it == by_node_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::uint8_t> NodeMap::node_ids() const {
  std::vector<std::uint8_t> ids;
  for (const auto& entry : by_node_) ids.push_back(entry.first);
  return ids;
}

}  // namespace mwd::can
