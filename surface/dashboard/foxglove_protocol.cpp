#include "foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

namespace mwd::dashboard::foxglove {
namespace {

using nlohmann::json;

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

core::Result<std::uint32_t> read_id(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) return invalid(std::string("missing \"") + key + "\"");
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() > 0xffffffffu) {
    return invalid(std::string("\"") + key + "\" must be an unsigned 32-bit integer");
  }
  return it->get<std::uint32_t>();
}

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

}  // namespace

std::string server_info(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

core::Result<ClientMessage> parse_client_message(std::string_view text) {
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return core::Status{core::StatusCode::kParseError, "not JSON"};
  if (!root.is_object()) return core::Status{core::StatusCode::kParseError, "not a JSON object"};
  const auto op = root.find("op");
  if (op == root.end() || !op->is_string()) return invalid("missing \"op\"");
  ClientMessage message;
  if (*op == "subscribe") {
    message.op = ClientMessage::Op::kSubscribe;
    const auto list = root.find("subscriptions");
    if (list == root.end() || !list->is_array())
      return invalid("\"subscriptions\" must be an array");
    for (const json& entry : *list) {
      if (!entry.is_object()) return invalid("a subscription must be an object");
      auto id = read_id(entry, "id");
      if (!id.ok()) return id.status();
      auto channel = read_id(entry, "channelId");
      if (!channel.ok()) return channel.status();
      message.subscriptions.push_back({*id, *channel});
    }
    return message;
  }
  if (*op == "unsubscribe") {
    message.op = ClientMessage::Op::kUnsubscribe;
    const auto list = root.find("subscriptionIds");
    if (list == root.end() || !list->is_array()) {
      return invalid("\"subscriptionIds\" must be an array");
    }
    for (const json& id : *list) {
      if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xffffffffu) {
        return invalid("a subscription id must be an unsigned 32-bit integer");
      }
      message.unsubscribe_ids.push_back(id.get<std::uint32_t>());
    }
    return message;
  }
  return invalid("unsupported op \"" + op->get<std::string>() + "\"");
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns,
                         std::string_view payload) {
  std::string frame;
  frame.reserve(1 + 4 + 8 + payload.size());
  frame.push_back(static_cast<char>(0x01));
  put_le(frame, subscription_id, 4);
  put_le(frame, receive_time_ns, 8);
  frame.append(payload);
  return frame;
}

}  // namespace mwd::dashboard::foxglove
