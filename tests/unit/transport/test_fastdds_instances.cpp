// Fast DDS 2.9's instance resources between real participants (UDP on 127.0.0.1, the test
// loopback profile): what a writer and a reader do at the profiles' max_instances when tools
// come and go, and a key filter against a writer that floods keys.
//
// What Fast DDS 2.9 does (its DataWriterHistory, DataReaderHistory): a writer never frees an
// instance it wrote but when an unregistration of it is acknowledged by every reader (which
// the bus no longer uses: docs/RIG.md, "Tools come and go"); the bus's writer releases tools by
// renewal instead. A reader frees an instance whose writers are all gone once its samples are
// taken, and when full reuses one that is not alive; full of alive instances, it refuses new
// keys.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "bus_test_support.hpp"
#include "fastdds_test_bus.hpp"
#include "mwd/test/flood_writer_profile.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

using test::Inbox;

constexpr int kTestDomain = 61;
constexpr auto kAckTimeout = std::chrono::seconds(20);
constexpr std::uint64_t kSamplesPerTool = 10;

class FastDdsInstancesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
    ASSERT_EQ(factory->load_XML_profiles_string(mwd::test::kFloodWriterProfiles,
                                                std::strlen(mwd::test::kFloodWriterProfiles)),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    // The buses' file, loaded once per process by name: max_instances reads it before a bus.
    ASSERT_EQ(factory->load_XML_profiles_file(MWD_QOS_TEST_FILE),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  }

  static std::unique_ptr<MessageBus> make_bus(const std::string& name,
                                              FastDdsBusConfig config = {}) {
    return test::make_test_fastdds_bus(kTestDomain, name, std::move(config));
  }

  // The profile's instance limit, as Fast DDS read it from the file the buses load.
  static int max_instances(const std::string& writer_profile) {
    eprosima::fastrtps::PublisherAttributes attributes;
    EXPECT_EQ(eprosima::fastrtps::xmlparser::XMLProfileManager::fillPublisherAttributes(
                  writer_profile, attributes, false),
              eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK);
    return attributes.topic.resourceLimitsQos.max_instances;
  }
};

std::string key(const std::string& prefix, int n) {
  return prefix + std::to_string(n);
}

TEST_F(FastDdsInstancesTest, a_writer_that_never_unregisters_is_refused_past_max_instances) {
  auto from = make_bus("instances-from");
  ASSERT_TRUE(from);
  auto writer = std::move(from->writer<AttitudeMsg>()).value();
  const int limit = max_instances("mwd/attitude.writer");
  ASSERT_GT(limit, 10);  // the rig's, not Fast DDS's default
  for (int n = 0; n < limit; ++n) {
    ASSERT_TRUE(writer->write(test::make_attitude(key("kept/", n), 1)).ok()) << n;
  }
  // One more tool: refused at once (KEEP_LAST does not wait for room).
  EXPECT_FALSE(writer->write(test::make_attitude(key("kept/", limit), 1)).ok());
  // Its first tool still writes: the instance exists.
  EXPECT_TRUE(writer->write(test::make_attitude(key("kept/", 0), 2)).ok());
}

TEST_F(FastDdsInstancesTest, a_writer_with_no_reader_that_unregisters_writes_any_number_of_tools) {
  auto from = make_bus("instances-alone");
  ASSERT_TRUE(from);
  auto writer = std::move(from->writer<AttitudeMsg>()).value();
  const int tools = 3 * max_instances("mwd/attitude.writer");
  for (int n = 0; n < tools; ++n) {
    const AttitudeMsg message = test::make_attitude(key("alone/", n), 1);
    ASSERT_TRUE(writer->write(message).ok()) << n;
    ASSERT_TRUE(writer->unregister_instance(message).ok()) << n;
  }
  // An instance never written, or released already: nothing to release.
  EXPECT_TRUE(writer->unregister_instance(test::make_attitude("alone/never", 1)).ok());
  EXPECT_TRUE(writer->unregister_instance(test::make_attitude(key("alone/", 0), 1)).ok());
}

// Three times the limit of tools, each written ten times and released, to a live reader, a
// durable KEEP_ALL one (the recorder's): the writer
// (renewed every 100 released tools) keeps writing new tools, the durable readers get every
// sample of every tool and the live one keeps receiving new tools.
TEST_F(FastDdsInstancesTest, tools_that_come_and_go_pass_max_instances_on_writer_and_readers) {
  const int limit = max_instances("mwd/attitude.writer");
  const int tools = 3 * limit;
  const std::string prefix = "coming/";
  std::vector<std::unique_ptr<MessageBus>> readers;
  std::vector<std::unique_ptr<Inbox<AttitudeMsg>>> inboxes;
  std::vector<std::unique_ptr<Subscription>> subscriptions;
  for (const std::string profile : {"mwd/attitude.reader", "mwd/attitude.recorder.reader"}) {
    FastDdsBusConfig config;
    config.reader_profiles = {{kAttitudeTopic, profile}};
    readers.push_back(make_bus("instances-" + profile, config));
    ASSERT_TRUE(readers.back());
    inboxes.push_back(std::make_unique<Inbox<AttitudeMsg>>(prefix));
    subscriptions.push_back(
        std::move(readers.back()->subscribe<AttitudeMsg>(inboxes.back()->handler())).value());
  }
  auto from = make_bus("instances-writer");
  ASSERT_TRUE(from);
  auto writer = std::move(from->writer<AttitudeMsg>()).value();
  for (auto& inbox : inboxes) {
    ASSERT_TRUE(
        test::write_until_matched(*writer, *inbox, test::make_attitude(prefix + "probe", 0)));
  }
  ASSERT_TRUE(writer->unregister_instance(test::make_attitude(prefix + "probe", 0)).ok());

  for (int n = 0; n < tools; ++n) {
    for (std::uint64_t sample = 1; sample <= kSamplesPerTool; ++sample) {
      ASSERT_TRUE(writer->write(test::make_attitude(key(prefix, n), sample)).ok()) << n;
    }
    ASSERT_TRUE(writer->unregister_instance(test::make_attitude(key(prefix, n), 0)).ok()) << n;
    // The writer frees a tool once every reader has acknowledged its unregistration: a tenth of
    // the limit in flight at most, however fast this loop runs (every reader has as many samples as
    // the tools up to a tenth of the limit back sent).
    const int behind = n - limit / 10;
    if (behind >= 0 && n % 10 == 0) {
      const auto delivered = static_cast<std::size_t>(behind + 1) * kSamplesPerTool;
      for (auto& inbox : inboxes) {
        ASSERT_TRUE(inbox->wait_until([&](const auto& all) { return all.size() >= delivered; }))
            << behind;
      }
    }
  }

  const auto expected = static_cast<std::size_t>(kSamplesPerTool) * static_cast<std::size_t>(tools);
  // The durable reader (the recorder's profile) gets every sample; the live
  // one may miss what a fresh writer writes before the reader has matched it, and is only
  // required to keep receiving new tools.
  ASSERT_TRUE(inboxes[0]->wait_for_key(key(prefix, tools - 1)));
  for (std::size_t r = 1; r < inboxes.size(); ++r) {
    SCOPED_TRACE(r);
    ASSERT_TRUE(inboxes[r]->wait_until([&](const auto& all) {
      std::size_t real = 0;
      for (const auto& received : all) real += received.message.tool_id != prefix + "probe";
      return real == expected;
    }));
    // Each tool's samples, once each.
    std::vector<int> seen(static_cast<std::size_t>(tools), 0);
    for (const auto& received : inboxes[r]->all()) {
      if (received.message.tool_id == prefix + "probe") continue;
      const int n = std::stoi(received.message.tool_id.substr(prefix.size()));
      ++seen[static_cast<std::size_t>(n)];
    }
    for (int n = 0; n < tools; ++n) {
      EXPECT_EQ(seen[static_cast<std::size_t>(n)], static_cast<int>(kSamplesPerTool)) << n;
    }
  }
}

// A writer floods five times a reader's instance limit of keys and never unregisters them,
// while another writes the allowed tools: with a key filter the reader refuses every flooded
// sample below its history (counted exactly, each acknowledged as irrelevant), keeps every
// sample of the allowed tool, and a second allowed tool that starts after the flood is
// delivered too (without the filter, the reader would be full of the flood's alive instances).
TEST_F(FastDdsInstancesTest, a_key_filter_keeps_a_flood_of_keys_out_of_the_reader) {
  const int limit = max_instances("mwd/raw_sample.writer");
  const int flooded = 5 * limit;
  const std::string prefix = "filtered/";
  auto reader_bus = make_bus("instances-filtered");
  ASSERT_TRUE(reader_bus);
  Inbox<RawSampleMsg> inbox(prefix);
  std::atomic<int> rejected{0};
  std::atomic<int> rejected_allowed_prefix{0};
  auto subscription = reader_bus->subscribe<RawSampleMsg>(
      inbox.handler(),
      KeyFilter{{prefix + "real-1", prefix + "real-2"}, [&](const std::string& tool) {
                  ++rejected;
                  if (tool.rfind(prefix + "real", 0) == 0) ++rejected_allowed_prefix;
                }});
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();

  auto real_bus = make_bus("instances-real");
  FastDdsBusConfig flood_config;
  flood_config.writer_profiles = {{kRawSampleTopic, mwd::test::kFloodWriterProfileName}};
  auto flood_bus = make_bus("instances-flood", flood_config);
  ASSERT_TRUE(real_bus && flood_bus);
  auto real = std::move(real_bus->writer<RawSampleMsg>()).value();
  auto flood = std::move(flood_bus->writer<RawSampleMsg>()).value();
  const RawSampleMsg probe = test::make_raw_sample(prefix + "real-1", 0);
  ASSERT_TRUE(test::write_until_matched(*real, inbox, probe));
  // The flooder matched too: its first key is refused, and counted, before the flood starts.
  const auto matched_by = std::chrono::steady_clock::now() + test::kTimeout;
  while (flood->matched_readers() == 0 && std::chrono::steady_clock::now() < matched_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(flood->write(test::make_raw_sample("flood/first", 0)).ok());
  ASSERT_TRUE(flood->wait_for_acknowledgments(kAckTimeout));
  ASSERT_EQ(rejected.load(), 1);

  std::uint64_t sequence = 1;
  for (int n = 0; n < flooded; ++n) {
    ASSERT_TRUE(flood->write(test::make_raw_sample(key("flood/", n), 1)).ok()) << n;
    if (n % 10 == 0) {
      ASSERT_TRUE(real->write(test::make_raw_sample(prefix + "real-1", sequence++)).ok());
    }
    // The real tool's writer keeps its last 100 (KEEP_LAST): it waits as a paced tool would,
    // so that the flood, not this loop's speed, is what the reader faces.
    if (n % 500 == 0) {
      ASSERT_TRUE(real->wait_for_acknowledgments(kAckTimeout)) << n;
    }
  }
  ASSERT_TRUE(flood->wait_for_acknowledgments(kAckTimeout));
  ASSERT_TRUE(real->write(test::make_raw_sample(prefix + "real-2", 1)).ok());
  ASSERT_TRUE(real->wait_for_acknowledgments(kAckTimeout));

  EXPECT_EQ(rejected.load(), 1 + flooded);
  EXPECT_EQ(rejected_allowed_prefix.load(), 0);
  ASSERT_TRUE(inbox.wait_for_key(prefix + "real-2"));
  const auto all = inbox.all();
  // Every real-1 sample once, in order (the probes apart).
  std::vector<std::uint64_t> real_1;
  for (const auto& received : all) {
    if (received.message.tool_id == prefix + "real-1" &&
        received.message.sequence != probe.sequence)
      real_1.push_back(received.message.sequence);
  }
  ASSERT_EQ(real_1.size(), sequence - 1);
  for (std::size_t i = 0; i < real_1.size(); ++i) {
    EXPECT_EQ(real_1[i], test::make_raw_sample("", i + 1).sequence);
  }
}

}  // namespace
}  // namespace mwd::transport
