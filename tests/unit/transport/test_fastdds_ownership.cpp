// Exclusive ownership between real participants (three buses in one process over UDP on
// 127.0.0.1): a hot-standby solver's topics as the bus sets them up (docs/RIG.md).
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

using test::Inbox;

constexpr int kTestDomain = 58;

std::unique_ptr<MessageBus> make_exclusive_bus(const std::string& name, std::uint32_t strength) {
  FastDdsBusConfig config;
  config.domain_id = kTestDomain;
  config.qos_file = MWD_QOS_TEST_FILE;
  config.participant_name = name;
  config.exclusive_ownership = true;
  config.ownership_strength = strength;
  config.ownership_warmup = std::chrono::milliseconds(0);  // the strength from the first write
  auto bus = make_fastdds_bus(config);
  EXPECT_TRUE(bus.ok()) << bus.status().message();
  return bus.ok() ? std::move(bus).value() : nullptr;
}

// The distinct solutions (sequences) of tool `key` received from `writer`: write_until_matched
// writes its first one until the reader has it, so that one may arrive more than once.
std::size_t count_from(const std::vector<test::Received<AttitudeMsg>>& all, const std::string& key,
                       const WriterId& writer) {
  std::set<std::uint64_t> sequences;
  for (const auto& r : all) {
    if (r.message.tool_id == key && r.info.writer == writer) sequences.insert(r.message.sequence);
  }
  return sequences.size();
}

TEST(FastDdsOwnershipTest, readers_take_the_strongest_writer_then_the_next_when_it_goes) {
  // GIVEN a primary (strength 20) and a standby (10) writing attitude, and a reader, all of a
  // rig with exclusive ownership
  auto primary = make_exclusive_bus("test-primary", 20);
  auto standby = make_exclusive_bus("test-standby", 10);
  auto gateway = make_exclusive_bus("test-gateway", 0);
  ASSERT_TRUE(primary && standby && gateway);
  Inbox<AttitudeMsg> inbox("own/");
  auto subscription = gateway->subscribe<AttitudeMsg>(inbox.handler());
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();
  auto made_strong = primary->writer<AttitudeMsg>();
  auto made_weak = standby->writer<AttitudeMsg>();
  ASSERT_TRUE(made_strong.ok() && made_weak.ok());
  std::unique_ptr<Writer<AttitudeMsg>> strong = std::move(made_strong).value();
  std::unique_ptr<Writer<AttitudeMsg>> weak = std::move(made_weak).value();
  const WriterId strong_id = strong->id();
  const WriterId weak_id = weak->id();
  ASSERT_NE(strong_id, WriterId{});
  ASSERT_NE(strong_id, weak_id);
  ASSERT_TRUE(test::write_until_matched(*weak, inbox, test::make_attitude("own/weak", 0)));
  ASSERT_TRUE(test::write_until_matched(*strong, inbox, test::make_attitude("own/A", 0)));

  // WHEN both write the same solutions of tool own/A
  for (std::uint64_t n = 1; n <= 20; ++n) {
    ASSERT_TRUE(strong->write(test::make_attitude("own/A", n)).ok());
    ASSERT_TRUE(weak->write(test::make_attitude("own/A", n)).ok());
  }
  // THEN the reader gets every one of the primary's, each naming its writer, and none of the
  // standby's
  ASSERT_TRUE(inbox.wait_until([&](const auto& all) {
    return count_from(all, "own/A", strong_id) == 21;
  })) << count_from(inbox.all(), "own/A", strong_id);
  ASSERT_TRUE(test::write_until_matched(*strong, inbox, test::make_attitude("own/probe", 0)));
  EXPECT_EQ(count_from(inbox.all(), "own/A", weak_id), 0u);

  // WHEN the primary's writer goes  THEN the standby's solutions of own/A arrive
  strong.reset();
  std::uint64_t n = 21;
  ASSERT_TRUE([&] {
    for (int tries = 0; tries < 100; ++tries, ++n) {
      if (!weak->write(test::make_attitude("own/A", n)).ok()) return false;
      if (inbox.wait_until([&](const auto& all) { return count_from(all, "own/A", weak_id) > 0; },
                           std::chrono::milliseconds(100))) {
        return true;
      }
    }
    return false;
  }());
}

}  // namespace
}  // namespace mwd::transport
