#pragma once
// Which CAN node id carries which tool: the acquisition (tool id -> node) and the bridge
// (node -> tool id) must agree, so both read the same `can.nodes` map. Without a map, a tool
// named "tool-<n>" (n in 1..127) is node n, the rig's naming.
//
// What can fail: from_pairs() refuses (kInvalidArgument) a node id outside 1..127, an empty tool
// id, a tool or a node listed twice; default_node_for() refuses a tool id not of the form
// "tool-<n>".

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::can {

class NodeMap {
 public:
  static core::Result<NodeMap> from_pairs(
      const std::vector<std::pair<std::string, std::uint8_t>>& tool_to_node);
  // The map for tools named "tool-<n>".
  static core::Result<NodeMap> by_default_naming(const std::vector<std::string>& tool_ids);
  static core::Result<std::uint8_t> default_node_for(const std::string& tool_id);

  std::optional<std::uint8_t> node_of(const std::string& tool_id) const;
  std::optional<std::string> tool_of(std::uint8_t node_id) const;
  std::vector<std::uint8_t> node_ids() const;
  bool empty() const { return by_tool_.empty(); }

 private:
  std::map<std::string, std::uint8_t> by_tool_;
  std::map<std::uint8_t, std::string> by_node_;
};

}  // namespace mwd::can
