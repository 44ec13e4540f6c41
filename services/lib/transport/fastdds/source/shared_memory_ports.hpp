#pragma once
// Shared-memory ports a restarted participant must not take (Fast DDS 2.9.1).
//
// A participant's shared-memory ports are numbered like its UDP ports, from its participant id.
// One killed without warning leaves its port files in the shared-memory directory, and its
// peers keep the port mapped for as long as they live. Fast DDS gives a restarted participant
// the lowest free id, so it takes the dead one's ports: it finds them "zombie", removes and
// makes them anew, while its peers go on writing into the segment they mapped, which nobody
// reads any more (eProsima/Fast-DDS issue 5053; the fix is not in Debian's 2.9). So a
// participant on shared memory is given the lowest id whose ports have never been made since
// the directory was last emptied (a reboot): no port is reused while a peer may have it mapped.

#include <cstdint>
#include <optional>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace mwd::transport::fastdds {

// Whether the participant's transports include Fast DDS's shared memory.
bool uses_shared_memory(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// The lowest participant id from 0 whose two unicast ports (metatraffic and user data) have no
// file in `directory`, or nothing when every such id's ports are past the last UDP port.
std::optional<std::int32_t> unused_shared_memory_participant_id(
    const eprosima::fastdds::dds::DomainParticipantQos& qos, std::uint32_t domain_id,
    const std::string& directory = "/dev/shm");

}  // namespace mwd::transport::fastdds
