#pragma once
// The Fast DDS backend of MessageBus: one DomainParticipant per bus, topics keyed by tool id,
// QoS from Fast DDS XML profiles (deploy/fastdds/), never from code.
//
// Failures: make_fastdds_bus fails (kIoError / kInvalidArgument) when the profiles file cannot
// be read or parsed, a named profile does not exist, or the participant cannot start.

#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"
#include "mwd/transport/message_bus.hpp"

namespace CLI {
class App;
}

namespace mwd::transport {

struct FastDdsBusConfig {
  int domain_id = 0;
  // A Fast DDS XML profiles file. Empty: the profiles built into the binary (the single-host
  // profile of deploy/fastdds/mwd_single_host.xml).
  std::string qos_file;
  // The participant profile to use from that file.
  std::string participant_profile = "mwd_participant";
  // Shown in discovery tools; services pass their own name.
  std::string participant_name = "mwd";
};

core::Result<std::unique_ptr<MessageBus>> make_fastdds_bus(const FastDdsBusConfig& config);

// The `bus:` section of a service's YAML config (keys domain_id, qos_file,
// participant_profile); unknown keys are rejected. `where` names the file in errors.
core::Status read_bus_config(const YAML::Node& bus_section, FastDdsBusConfig& config,
                             const std::string& where);

// Adds --domain-id and --qos-file, which override the config file.
void add_bus_options(CLI::App& app, FastDdsBusConfig& config);

}  // namespace mwd::transport
