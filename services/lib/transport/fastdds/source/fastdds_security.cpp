#include "mwd/transport/fastdds_security.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "mwd/transport/fastdds_bus.hpp"
#include "security_check.hpp"

namespace mwd::transport {
namespace {

namespace fs = std::filesystem;

core::Status check_readable(const fs::path& file, const std::string& what) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) {
    return {core::StatusCode::kIoError, "security: no " + what + " '" + file.string() + "'"};
  }
  if (!std::ifstream(file).good()) {
    return {core::StatusCode::kIoError,
            "security: cannot read " + what + " '" + file.string() + "'"};
  }
  return {};
}

core::Status check_private(const fs::path& key) {
  struct stat info {};
  if (::stat(key.c_str(), &info) != 0) {
    return {core::StatusCode::kIoError,
            "security: cannot stat private key '" + key.string() + "': " + std::strerror(errno)};
  }
  if ((info.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(info.st_mode & 07777));
    return {core::StatusCode::kIoError, "security: private key '" + key.string() +
                                            "' is accessible by its group or others (mode " + mode +
                                            "): refusing to use it; chmod 600 it"};
  }
  return {};
}

std::string file_uri(const fs::path& file) {
  return "file://" + fs::absolute(file).string();
}

}  // namespace

core::Result<PropertyList> fastdds_security_properties(const std::string& dir,
                                                       const std::string& identity) {
  if (identity.empty() || identity.find('/') != std::string::npos || identity == "..") {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "security: '" + identity + "' is not an identity name"};
  }
  const fs::path root(dir);
  const fs::path own = root / identity;
  const fs::path identity_ca = root / "identity_ca.pem";
  const fs::path permissions_ca = root / "permissions_ca.pem";
  const fs::path governance = root / "governance.p7s";
  const fs::path cert = own / "cert.pem";
  const fs::path key = own / "key.pem";
  const fs::path permissions = own / "permissions.p7s";
  const std::vector<std::pair<fs::path, std::string>> files{
      {identity_ca, "identity CA certificate"},
      {permissions_ca, "permissions CA certificate"},
      {governance, "signed governance document"},
      {cert, "identity certificate of " + identity},
      {key, "private key of " + identity},
      {permissions, "signed permissions document of " + identity}};
  for (const auto& [file, what] : files) {
    if (auto status = check_readable(file, what); !status.ok()) return status;
  }
  if (auto status = check_private(key); !status.ok()) return status;
  // Fast DDS checks these again; here a refusal names the file and the reason.
  for (auto status :
       {security_check::verify_certificate(cert, identity_ca, "identity certificate"),
        security_check::verify_smime(governance, permissions_ca, "governance document"),
        security_check::verify_smime(permissions, permissions_ca, "permissions document")}) {
    if (!status.ok()) return status;
  }

  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return PropertyList{
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", file_uri(identity_ca)},
      {auth + "identity_certificate", file_uri(cert)},
      {auth + "private_key", file_uri(key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", file_uri(permissions_ca)},
      {access + "governance", file_uri(governance)},
      {access + "permissions", file_uri(permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

core::Status add_security(const FastDdsBusConfig& config,
                          eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (config.security_dir.empty()) return {};
  auto properties = fastdds_security_properties(config.security_dir, config.security_identity);
  if (!properties.ok()) return properties.status();
  for (auto& [name, value] : properties.value()) {
    qos.properties().properties().emplace_back(name, value);
  }
  (void)allow_handshake_datagrams(qos);
  return {};
}

int allow_handshake_datagrams(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const std::uint32_t fastdds_default =
      eprosima::fastdds::rtps::UDPv4TransportDescriptor{}.maxMessageSize;
  int raised = 0;
  for (auto& descriptor : qos.transport().user_transports) {
    const auto udp =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(descriptor);
    if (!udp || udp->maxMessageSize >= fastdds_default) continue;
    // A copy: the profile's descriptor may be shared with plain participants of this process.
    auto raised_copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
    raised_copy->maxMessageSize = fastdds_default;
    descriptor = raised_copy;
    ++raised;
  }
  return raised;
}

std::string security_note(const FastDdsBusConfig& config) {
  if (config.security_dir.empty()) return "";
  return " (secured as '" + config.security_identity + "' from '" + config.security_dir +
         "': Fast DDS's log says what it refused)";
}

std::string security_on_line(const FastDdsBusConfig& config) {
  if (config.security_dir.empty()) return "";
  return "DDS Security on: secured as '" + config.security_identity + "' from '" +
         config.security_dir + "'";
}

}  // namespace mwd::transport
