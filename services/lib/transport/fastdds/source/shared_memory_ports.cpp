#include "shared_memory_ports.hpp"

#include <filesystem>
#include <memory>

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace mwd::transport::fastdds {
namespace {

constexpr std::uint32_t kLastPort = 65535;

// Fast DDS names a port's segment "fastrtps_port<N>" and its locks and mutex after it.
bool port_was_made(const std::string& directory, std::uint32_t port) {
  const std::string name = "fastrtps_port" + std::to_string(port);
  std::error_code error;
  for (const std::string& file : {name, name + "_el", name + "_sl", "sem." + name + "_mutex"}) {
    if (std::filesystem::exists(std::filesystem::path(directory) / file, error)) return true;
  }
  return false;
}

}  // namespace

bool uses_shared_memory(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  // Fast DDS 2.9's built-in transports are UDPv4 and shared memory.
  if (qos.transport().use_builtin_transports) return true;
  for (const auto& descriptor : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
            descriptor) != nullptr) {
      return true;
    }
  }
  return false;
}

std::optional<std::int32_t> unused_shared_memory_participant_id(
    const eprosima::fastdds::dds::DomainParticipantQos& qos, std::uint32_t domain_id,
    const std::string& directory) {
  const auto& port = qos.wire_protocol().port;
  const std::uint64_t domain_base =
      static_cast<std::uint64_t>(port.portBase) + std::uint64_t{port.domainIDGain} * domain_id;
  for (std::int32_t id = 0;; ++id) {
    const std::uint64_t step =
        std::uint64_t{port.participantIDGain} * static_cast<std::uint64_t>(id);
    const std::uint64_t metatraffic = domain_base + port.offsetd1 + step;
    const std::uint64_t user = domain_base + port.offsetd3 + step;
    if (metatraffic > kLastPort || user > kLastPort) return std::nullopt;
    if (!port_was_made(directory, static_cast<std::uint32_t>(metatraffic)) &&
        !port_was_made(directory, static_cast<std::uint32_t>(user))) {
      return id;
    }
  }
}

}  // namespace mwd::transport::fastdds
