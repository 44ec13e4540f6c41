#pragma once
// The DDS bus part of the service skeleton: the `bus:` section of the config file (keys
// domain_id, qos_file, participant_profile, writer_profiles, reader_profiles, security: {dir,
// identity}, ownership: shared|exclusive, ownership_strength: N; unknown keys and unknown topics
// are rejected), the flags --domain-id, --qos-file, --security-dir, --security-identity,
// --ownership and --ownership-strength over it, the participant named after the executable (and,
// secured, holding the executable's own identity of the security directory, or its per-host
// identity NAME@HOST: docs/SECURITY.md), and Fast DDS's own log routed into the executable's
// logger.

#include <string>

#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include "mwd/core/status.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::service {

// Reads a `bus:` section into config (a bad section leaves config as it was). `where` names
// the section in errors. Relative qos_file paths are taken as they are (from the working
// directory).
core::Status read_bus_config(const YAML::Node& bus_section, transport::FastDdsBusConfig& config,
                             const std::string& where);

// A service authenticates as itself: `identity` is `service` or `service@HOST` (HOST: letters,
// digits, '-' and '.', up to 63). Anything else fails (kInvalidArgument), so a service cannot
// be given another's identity, nor a name that leaves the security directory.
core::Status check_security_identity(const std::string& service, const std::string& identity);

// Adds --domain-id, --qos-file, --security-dir, --security-identity, --ownership and
// --ownership-strength, writing into flags.
void add_bus_options(CLI::App& app, transport::FastDdsBusConfig& flags);

class BusOptions {
 public:
  // Adds the bus flags to app and plugs the `bus:` section into app.load_config. Set defaults
  // in config() before load_config (a file and the flags may replace them).
  explicit BusOptions(ServiceApp& app);
  ~BusOptions();  // Fast DDS's last log entries reach the logger
  BusOptions(const BusOptions&) = delete;
  BusOptions& operator=(const BusOptions&) = delete;

  transport::FastDdsBusConfig& config() { return config_; }
  const transport::FastDdsBusConfig& config() const { return config_; }

 private:
  const CLI::App& cli_;
  bool routed_ = false;  // Fast DDS's log goes to the logger
  transport::FastDdsBusConfig config_;
  transport::FastDdsBusConfig flags_;
};

}  // namespace mwd::service
