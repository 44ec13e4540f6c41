#include "mwd/recorder/channel_qos.hpp"

#include <sstream>

#include <yaml-cpp/yaml.h>

namespace mwd::recorder {
namespace {

const char* yes_no(bool value) {
  return value ? "true" : "false";
}

}  // namespace

std::string qos_yaml(const ChannelQos& qos) {
  // Fixed key order and plain booleans: what DDS Record & Replay writes.
  std::ostringstream out;
  out << "durability: " << yes_no(qos.transient_local) << "\n"
      << "keyed: " << yes_no(qos.keyed) << "\n"
      << "ownership: " << yes_no(qos.exclusive_ownership) << "\n"
      << "reliability: " << yes_no(qos.reliable) << "\n";
  return out.str();
}

std::map<std::string, std::string> channel_metadata(const ChannelQos& qos) {
  return {{kQosMetadataKey, qos_yaml(qos)},
          {kPartitionsMetadataKey, qos.partitions},
          {kRos2TypesMetadataKey, "false"}};
}

core::Result<ChannelQos> parse_channel_qos(const std::map<std::string, std::string>& metadata) {
  ChannelQos qos;
  if (auto it = metadata.find(kPartitionsMetadataKey); it != metadata.end()) {
    qos.partitions = it->second;
  }
  const auto it = metadata.find(kQosMetadataKey);
  if (it == metadata.end()) return qos;
  YAML::Node root;
  try {
    root = YAML::Load(it->second);
  } catch (const YAML::Exception& e) {
    return core::Status{core::StatusCode::kParseError,
                        std::string("channel metadata qos: not YAML: ") + e.msg};
  }
  if (root.IsNull()) return qos;
  if (!root.IsMap()) {
    return core::Status{core::StatusCode::kParseError, "channel metadata qos: not a YAML map"};
  }
  const std::pair<const char*, bool*> fields[] = {{"reliability", &qos.reliable},
                                                  {"durability", &qos.transient_local},
                                                  {"ownership", &qos.exclusive_ownership},
                                                  {"keyed", &qos.keyed}};
  for (const auto& [key, target] : fields) {
    const YAML::Node value = root[key];
    if (!value) continue;
    try {
      *target = value.as<bool>();
    } catch (const YAML::Exception&) {
      return core::Status{core::StatusCode::kInvalidArgument,
                          std::string("channel metadata qos.") + key + ": not a boolean"};
    }
  }
  return qos;
}

}  // namespace mwd::recorder
