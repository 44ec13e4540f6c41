// The bus settings a service takes from its YAML file and its command line.
#include "mwd/service/bus_options.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/fastdds_log.hpp"
#include "mwd/transport/fastdds_topics.hpp"

namespace mwd::service {

using transport::FastDdsBusConfig;
using transport::kMaxDomainId;
namespace {

core::Status read_profile_map(const YAML::Node& section, const std::string& key,
                              std::map<std::string, std::string>& profiles,
                              const std::string& where) {
  const YAML::Node node = section[key];
  if (!node) return {};
  if (!node.IsMap()) {
    return {core::StatusCode::kInvalidArgument,
            where + "." + key + ": must be a map of topic: profile name (line " +
                std::to_string(node.Mark().line + 1) + ")"};
  }
  std::map<std::string, std::string> parsed;
  if (auto status = runtime::read_optional(section, key, parsed, where); !status.ok()) {
    return status;
  }
  for (const auto& [topic, profile] : parsed) {
    if (transport::find_fastdds_topic(topic) == nullptr) {
      return {core::StatusCode::kInvalidArgument,
              where + "." + key + ": unknown topic '" + topic + "'"};
    }
    if (profile.empty()) {
      return {core::StatusCode::kInvalidArgument,
              where + "." + key + "." + topic + ": empty profile name"};
    }
  }
  profiles = std::move(parsed);
  return {};
}

// The `security:` map of the bus section: {dir: DIR, identity: NAME}.
core::Status read_security(const YAML::Node& section, transport::FastDdsBusConfig& config,
                           const std::string& where) {
  const YAML::Node node = section["security"];
  if (!node) return {};
  const std::string at = where + ".security";
  if (!node.IsMap()) {
    return {core::StatusCode::kInvalidArgument, at + ": must be a map (dir, identity) (line " +
                                                    std::to_string(node.Mark().line + 1) + ")"};
  }
  if (auto status = runtime::reject_unknown_keys(node, {"dir", "identity"}, at); !status.ok()) {
    return status;
  }
  std::string dir, identity;
  if (auto status = runtime::read_optional(node, "dir", dir, at); !status.ok()) return status;
  if (auto status = runtime::read_optional(node, "identity", identity, at); !status.ok()) {
    return status;
  }
  if (dir.empty()) return {core::StatusCode::kInvalidArgument, at + ".dir: empty"};
  if (node["identity"] && identity.empty()) {
    return {core::StatusCode::kInvalidArgument, at + ".identity: empty"};
  }
  config.security_dir = std::move(dir);
  if (!identity.empty()) config.security_identity = std::move(identity);
  return {};
}

bool is_host_name(const std::string& host) {
  if (host.empty() || host.size() > 63 || !std::isalnum(static_cast<unsigned char>(host[0]))) {
    return false;
  }
  return std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.';
  });
}

// `ownership: shared | exclusive`, the rig's, and `ownership_strength: N`, the participant's.
core::Status read_ownership(const YAML::Node& section, FastDdsBusConfig& config,
                            const std::string& where) {
  if (section["ownership"]) {
    std::string kind;
    if (auto status = runtime::read_optional(section, "ownership", kind, where); !status.ok()) {
      return status;
    }
    if (kind != "shared" && kind != "exclusive") {
      return {core::StatusCode::kInvalidArgument,
              where + ".ownership: '" + kind + "' is not shared or exclusive"};
    }
    config.exclusive_ownership = kind == "exclusive";
  }
  if (section["ownership_strength"]) {
    long long strength = 0;
    if (auto status = runtime::read_optional(section, "ownership_strength", strength, where);
        !status.ok()) {
      return status;
    }
    if (strength < 0 || strength > 1000000) {
      return {core::StatusCode::kInvalidArgument,
              where + ".ownership_strength: " + std::to_string(strength) + " is not in 0..1000000"};
    }
    config.ownership_strength = static_cast<std::uint32_t>(strength);
  }
  return {};
}

}  // namespace

core::Status check_security_identity(const std::string& service, const std::string& identity) {
  if (identity == service) return {};
  const std::string prefix = service + "@";
  if (identity.compare(0, prefix.size(), prefix) == 0 &&
      is_host_name(identity.substr(prefix.size()))) {
    return {};
  }
  return {core::StatusCode::kInvalidArgument,
          "security identity '" + runtime::escape_for_log(identity) + "' is not " + service +
              "'s: it must be '" + service + "' or '" + service +
              "@HOST' (HOST: letters, digits, '-' and '.', up to 63)"};
}

core::Status read_bus_config(const YAML::Node& bus_section, FastDdsBusConfig& config,
                             const std::string& where) {
  if (!bus_section.IsMap()) {
    return {core::StatusCode::kInvalidArgument,
            where +
                ": must be a map (domain_id, qos_file, participant_profile, "
                "writer_profiles, reader_profiles, security, ownership, ownership_strength)"};
  }
  if (auto status = runtime::reject_unknown_keys(
          bus_section,
          {"domain_id", "qos_file", "participant_profile", "writer_profiles", "reader_profiles",
           "security", "ownership", "ownership_strength"},
          where);
      !status.ok()) {
    return status;
  }
  // Into a copy: a bad section leaves the caller's config as it was.
  FastDdsBusConfig parsed = config;
  for (auto status :
       {runtime::read_optional(bus_section, "domain_id", parsed.domain_id, where),
        runtime::read_optional(bus_section, "qos_file", parsed.qos_file, where),
        runtime::read_optional(bus_section, "participant_profile", parsed.participant_profile,
                               where),
        read_profile_map(bus_section, "writer_profiles", parsed.writer_profiles, where),
        read_profile_map(bus_section, "reader_profiles", parsed.reader_profiles, where),
        read_security(bus_section, parsed, where), read_ownership(bus_section, parsed, where)}) {
    if (!status.ok()) return status;
  }
  if (parsed.domain_id < 0 || parsed.domain_id > kMaxDomainId) {
    return {core::StatusCode::kInvalidArgument,
            where + ".domain_id: " + std::to_string(parsed.domain_id) + " is not in 0.." +
                std::to_string(kMaxDomainId)};
  }
  if (parsed.ownership_strength > 0 && !parsed.exclusive_ownership) {
    return {core::StatusCode::kInvalidArgument,
            where +
                ".ownership_strength: needs ownership: exclusive (on every participant of the "
                "rig: a shared reader does not match an exclusive writer)"};
  }
  if (parsed.participant_profile.empty()) {
    return {core::StatusCode::kInvalidArgument, where + ".participant_profile: empty"};
  }
  config = std::move(parsed);
  return {};
}

void add_bus_options(CLI::App& app, FastDdsBusConfig& config) {
  app.add_option("--domain-id", config.domain_id, "DDS domain id")
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option("--qos-file", config.qos_file,
                 "Fast DDS XML profiles file (default: the built-in single-host profiles)")
      ->check(CLI::ExistingFile);
  app.add_option("--security-dir", config.security_dir,
                 "DDS Security: the directory made by mwd-pki (docs/SECURITY.md); the service "
                 "authenticates as its own name in it")
      ->check(CLI::ExistingDirectory);
  app.add_option("--security-identity", config.security_identity,
                 "DDS Security: the identity to authenticate as, NAME@HOST of mwd-pki issue "
                 "(default: this executable's name)")
      ->check(CLI::Validator(
          [service = app.get_name()](std::string& identity) {
            const core::Status status = check_security_identity(service, identity);
            return status.ok() ? std::string() : status.message();
          },
          "NAME[@HOST]"));
  app.add_option_function<std::string>(
         "--ownership",
         [&config](const std::string& kind) { config.exclusive_ownership = kind == "exclusive"; },
         "shared | exclusive: the rig's ownership of attitude and survey stations; exclusive on "
         "every participant of a rig with a hot-standby solver (docs/RIG.md)")
      ->check(CLI::IsMember({"shared", "exclusive"}));
  app.add_option("--ownership-strength", config.ownership_strength,
                 "this solver's ownership strength (exclusive ownership; the primary's is the "
                 "highest)")
      ->check(CLI::Range(0, 1000000));
}

BusOptions::BusOptions(ServiceApp& app) : cli_(app.cli()) {
  add_bus_options(app.cli(), flags_);
  config_.participant_name = app.name();
  config_.security_identity = app.name();
  app.add_config_section(
      [this, name = app.name()](const YAML::Node& root, const std::string& path) -> core::Status {
        if (!root.IsMap() || !root["bus"]) return {};
        if (auto status = read_bus_config(root["bus"], config_, path + ".bus"); !status.ok()) {
          return status;
        }
        return check_security_identity(name, config_.security_identity);
      },
      [this] {
        if (cli_.count("--domain-id") > 0) config_.domain_id = flags_.domain_id;
        if (cli_.count("--qos-file") > 0) config_.qos_file = flags_.qos_file;
        if (cli_.count("--security-dir") > 0) config_.security_dir = flags_.security_dir;
        if (cli_.count("--security-identity") > 0) {
          config_.security_identity = flags_.security_identity;
        }
        if (cli_.count("--ownership") > 0) config_.exclusive_ownership = flags_.exclusive_ownership;
        if (cli_.count("--ownership-strength") > 0) {
          config_.ownership_strength = flags_.ownership_strength;
        }
      });
  app.on_logger([this](const std::shared_ptr<spdlog::logger>& logger) {
    config_.logger = logger;
    route_fastdds_log(logger);
    routed_ = true;
  });
}

BusOptions::~BusOptions() {
  if (routed_) flush_fastdds_log();
}

}  // namespace mwd::service
