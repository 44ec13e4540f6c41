#pragma once
// The QoS of a recorded topic as MCAP channel metadata, in eProsima DDS Record & Replay's
// layout: metadata "qos" is a YAML map of booleans (reliability: reliable, durability:
// transient local, ownership: exclusive, keyed), "partitions" is `name:partition;` pairs
// (empty when none) and "ros2-types" is "false".
//
// What can fail: parse_channel_qos returns kParseError for text that is not a YAML map and
// kInvalidArgument for a key whose value is not a boolean. Missing keys keep their defaults
// (a file from another tool may carry fewer).

#include <map>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::recorder {

struct ChannelQos {
  bool reliable = true;
  bool transient_local = false;
  bool exclusive_ownership = false;
  bool keyed = true;
  std::string partitions;  // "name:partition;" pairs
};

inline constexpr const char* kQosMetadataKey = "qos";
inline constexpr const char* kPartitionsMetadataKey = "partitions";
inline constexpr const char* kRos2TypesMetadataKey = "ros2-types";

// The YAML text of the "qos" entry, e.g. "durability: false\nkeyed: true\n...".
std::string qos_yaml(const ChannelQos& qos);

// The whole channel metadata map (qos, partitions, ros2-types).
std::map<std::string, std::string> channel_metadata(const ChannelQos& qos);

core::Result<ChannelQos> parse_channel_qos(const std::map<std::string, std::string>& metadata);

}  // namespace mwd::recorder
