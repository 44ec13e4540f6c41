// The Foxglove WebSocket protocol's server side without sockets: what the server sends is the
// spec's layout, what it reads is checked field by field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "foxglove_protocol.hpp"

namespace mwd::dashboard::foxglove {
namespace {

TEST(FoxgloveProtocol, message_data_is_opcode_subscription_time_payload_little_endian) {
  // GIVEN a payload for subscription 0x01020304 received at 0x1122334455667788 ns
  // WHEN it is framed
  const std::string frame = message_data(0x01020304u, 0x1122334455667788ull, "abc");
  // THEN the bytes are 0x01, the id and the time little-endian, then the payload
  const std::string expected(
      "\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11"
      "abc",
      16);
  EXPECT_EQ(frame, expected);
}

TEST(FoxgloveProtocol, advertise_lists_every_channel_with_its_schema) {
  // GIVEN two channels
  std::vector<Channel> channels{
      {1, "mwd/attitude", "cdr", "mwd::idl::Attitude", "struct A {};", "omgidl"},
      {2, "mwd/attitude", "json", "mwd::idl::Attitude", "{}", "jsonschema"}};
  // WHEN advertised
  const auto json = nlohmann::json::parse(advertise(channels));
  // THEN both are there as the spec names the fields
  EXPECT_EQ(json["op"], "advertise");
  ASSERT_EQ(json["channels"].size(), 2u);
  EXPECT_EQ(json["channels"][0]["id"], 1);
  EXPECT_EQ(json["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(json["channels"][0]["schema"], "struct A {};");
  EXPECT_EQ(json["channels"][1]["encoding"], "json");
}

TEST(FoxgloveProtocol, subscribe_and_unsubscribe_are_read) {
  // GIVEN a subscribe and an unsubscribe as Foxglove's client sends them
  auto sub = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":4}]})");
  auto unsub = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[1]})");
  // THEN their ids are read
  ASSERT_TRUE(sub.ok()) << sub.status().message();
  ASSERT_EQ(sub->subscriptions.size(), 2u);
  EXPECT_EQ(sub->subscriptions[1].subscription_id, 1u);
  EXPECT_EQ(sub->subscriptions[1].channel_id, 4u);
  ASSERT_TRUE(unsub.ok());
  EXPECT_EQ(unsub->op, ClientMessage::Op::kUnsubscribe);
  EXPECT_EQ(unsub->unsubscribe_ids, std::vector<std::uint32_t>{1});
}

TEST(FoxgloveProtocol, malformed_messages_are_refused_with_the_reason) {
  // GIVEN messages that are not JSON, not an object, of an unknown op, or with bad ids
  const std::vector<std::pair<std::string, std::string>> cases{
      {"{not json", "not JSON"},
      {"[1,2]", "not a JSON object"},
      {R"({"op":"advertise","channels":[]})", "unsupported op \"advertise\""},
      {R"({"op":"subscribe"})", "\"subscriptions\" must be an array"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
       "\"id\" must be an unsigned 32-bit integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})",
       "\"channelId\" must be an unsigned 32-bit integer"},
      {R"({"op":"unsubscribe","subscriptionIds":["a"]})",
       "a subscription id must be an unsigned 32-bit integer"}};
  for (const auto& [text, reason] : cases) {
    // WHEN parsed THEN refused, saying why
    auto parsed = parse_client_message(text);
    ASSERT_FALSE(parsed.ok()) << text;
    EXPECT_EQ(parsed.status().message(), reason) << text;
  }
}

}  // namespace
}  // namespace mwd::dashboard::foxglove
