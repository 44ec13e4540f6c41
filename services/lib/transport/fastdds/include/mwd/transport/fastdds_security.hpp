#pragma once
// DDS Security for a participant (docs/SECURITY.md): the Fast DDS builtin plugins' properties
// (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC) for one identity of a directory laid
// out by deploy/security/mwd-pki:
//   DIR/identity_ca.pem  DIR/permissions_ca.pem  DIR/governance.p7s
//   DIR/<identity>/cert.pem  DIR/<identity>/key.pem  DIR/<identity>/permissions.p7s
//
// The files are checked before Fast DDS sees them, so a service that cannot be secured says
// why and does not start: kIoError when a file is missing or unreadable, or when the private
// key is readable by its group or by others (a key others can read is no identity).
// Fast DDS itself checks the signatures, the chains and the validity when the participant
// starts (its log says why it refuses).

#include <string>
#include <utility>
#include <vector>

#include "mwd/core/status.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace mwd::transport {

struct FastDdsBusConfig;

using PropertyList = std::vector<std::pair<std::string, std::string>>;

core::Result<PropertyList> fastdds_security_properties(const std::string& dir,
                                                       const std::string& identity);

// Adds the security properties of config's security_dir / security_identity to qos (nothing
// when security_dir is empty); fails as fastdds_security_properties. A secured participant's
// UDPv4 transports get Fast DDS's default datagram size back (allow_handshake_datagrams).
core::Status add_security(const FastDdsBusConfig& config,
                          eprosima::fastdds::dds::DomainParticipantQos& qos);

// Raises every UDPv4 transport of qos that sends smaller datagrams to Fast DDS's default (64 KB):
// Fast DDS 2.9 sends each authentication handshake message (an identity certificate and signed
// permissions, about 4 KB) in one datagram and cannot split it ("Cannot serialize
// ParticipantGenericMessage" under the profiles' 1200 bytes). Returns how many it raised.
int allow_handshake_datagrams(eprosima::fastdds::dds::DomainParticipantQos& qos);

// For the error of a participant that did not start: names the identity when it is secured
// ("" when not).
std::string security_note(const FastDdsBusConfig& config);

// The line a secured participant logs once at start, so an operator (and the installed-rig
// check) sees the rig runs secured, and as whom ("" when not secured).
std::string security_on_line(const FastDdsBusConfig& config);

}  // namespace mwd::transport
