#pragma once
// The server side of Foxglove's WebSocket protocol, foxglove.websocket.v1
// (github.com/foxglove/ws-protocol, docs/spec.md): the JSON operations it sends and reads, and
// its binary message frame. No sockets here.
//
// What can fail: parse_client_message returns kParseError for text that is not JSON or not an
// object, kInvalidArgument for an unknown or unsupported "op" or a field of the wrong type.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::dashboard::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "cdr" or "json"
  std::string schema_name;      // e.g. "mwd::idl::Attitude"
  std::string schema;           // the IDL text, or a JSON schema
  std::string schema_encoding;  // "omgidl" or "jsonschema"
};

struct Subscribe {
  std::uint32_t subscription_id = 0;
  std::uint32_t channel_id = 0;
};

struct ClientMessage {
  enum class Op { kSubscribe, kUnsubscribe };
  Op op = Op::kSubscribe;
  std::vector<Subscribe> subscriptions;        // kSubscribe
  std::vector<std::uint32_t> unsubscribe_ids;  // kUnsubscribe
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

std::string server_info(const std::string& name, const std::string& session_id);
std::string advertise(const std::vector<Channel>& channels);
std::string status(StatusLevel level, const std::string& message);

core::Result<ClientMessage> parse_client_message(std::string_view text);

// Binary "Message Data" (opcode 0x01): subscription id, receive time (ns), the payload.
std::string message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns,
                         std::string_view payload);

}  // namespace mwd::dashboard::foxglove
