// The QoS of docs/RIG.md ("Topics and QoS"), as the profiles under test give it to Fast DDS.
// Compiled twice: with MWD_PROFILES_BUILTIN (the profiles built into the library) and without (the
// test loopback file); each in its own process, because Fast DDS keeps one set of profile names per
// process.
#include <cstdint>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "mwd/transport/fastdds_bus.hpp"
#include "mwd/transport/fastdds_security.hpp"
#include "mwd/transport/fastdds_topics.hpp"

namespace mwd::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

struct Expected {
  const char* profile;
  bool writer;
  dds::ReliabilityQosPolicyKind reliability;
  dds::DurabilityQosPolicyKind durability;
  int depth;  // KEEP_LAST depth, per instance; kKeepAll: KEEP_ALL with room for 1000 per instance
};

constexpr auto kReliable = dds::RELIABLE_RELIABILITY_QOS;
constexpr auto kVolatile = dds::VOLATILE_DURABILITY_QOS;
constexpr auto kTransientLocal = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
// The readers that must lose nothing: a KEEP_LAST reader drops repaired samples when behind.
constexpr int kKeepAll = 0;

// Every UDPv4 transport's datagram cap (the profiles say why) and Fast DDS's default.
constexpr std::uint32_t kDatagramCap = 1200;
constexpr std::uint32_t kFastDdsDefaultDatagram = 65500;

constexpr Expected kExpected[] = {
    {"mwd/raw_sample.writer", true, kReliable, kVolatile, 100},
    {"mwd/raw_sample.reader", false, kReliable, kVolatile, kKeepAll},
    {"mwd/attitude.writer", true, kReliable, kTransientLocal, 100},
    {"mwd/attitude.reader", false, kReliable, kVolatile, kKeepAll},
    {"mwd/attitude.latest.reader", false, kReliable, kTransientLocal, 1},
    {"mwd/attitude_history.writer", true, kReliable, kTransientLocal, 500},
    {"mwd/attitude_history.reader", false, kReliable, kTransientLocal, kKeepAll},
    {"mwd/mag_calibration.writer", true, kReliable, kTransientLocal, 1},
    {"mwd/mag_calibration.reader", false, kReliable, kTransientLocal, 1},
    {"mwd/survey_station.writer", true, kReliable, kTransientLocal, 100},
    {"mwd/survey_station.reader", false, kReliable, kTransientLocal, kKeepAll},
    {"mwd/service_health.writer", true, kReliable, kVolatile, 5},
    {"mwd/service_health.reader", false, kReliable, kVolatile, 5},
    {"mwd/rig_depth.writer", true, kReliable, kTransientLocal, 1},
    {"mwd/rig_depth.reader", false, kReliable, kTransientLocal, 1},
};

// The recorder's readers keep everything (KEEP_ALL) with the topic's durability.
struct RecorderExpected {
  const char* profile;
  dds::DurabilityQosPolicyKind durability;
};
constexpr RecorderExpected kRecorderExpected[] = {
    {"mwd/raw_sample.recorder.reader", kVolatile},
    {"mwd/attitude.recorder.reader", kTransientLocal},
    {"mwd/mag_calibration.recorder.reader", kTransientLocal},
    {"mwd/survey_station.recorder.reader", kTransientLocal},
    {"mwd/service_health.recorder.reader", kVolatile},
    {"mwd/rig_depth.recorder.reader", kTransientLocal},
};

class FastDdsProfilesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto* factory = dds::DomainParticipantFactory::get_instance();
#ifdef MWD_PROFILES_BUILTIN
    const std::string xml = embedded_qos_profiles();
    ASSERT_EQ(factory->load_XML_profiles_string(xml.c_str(), xml.size()),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
#else
    ASSERT_EQ(factory->load_XML_profiles_file(MWD_QOS_TEST_FILE),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
#endif
  }
};

TEST_F(FastDdsProfilesTest, endpoint_profiles_carry_the_designed_qos) {
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(e.profile);
    if (e.writer) {
      eprosima::fastrtps::PublisherAttributes attributes;
      ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(e.profile, attributes, false),
                XMLP_ret::XML_OK);
      EXPECT_EQ(attributes.qos.m_reliability.kind, e.reliability);
      EXPECT_EQ(attributes.qos.m_durability.kind, e.durability);
      EXPECT_EQ(attributes.topic.historyQos.kind, dds::KEEP_LAST_HISTORY_QOS);
      EXPECT_EQ(attributes.topic.historyQos.depth, e.depth);
      // Every topic is keyed by tool: Fast DDS's default of 10 instances would refuse tools.
      EXPECT_EQ(attributes.topic.resourceLimitsQos.max_instances, 1000);
      EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples_per_instance, e.depth);
    } else {
      eprosima::fastrtps::SubscriberAttributes attributes;
      ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(e.profile, attributes, false),
                XMLP_ret::XML_OK);
      EXPECT_EQ(attributes.qos.m_reliability.kind, e.reliability);
      EXPECT_EQ(attributes.qos.m_durability.kind, e.durability);
      // Every topic is keyed by tool: Fast DDS's default of 10 instances would refuse tools.
      EXPECT_EQ(attributes.topic.resourceLimitsQos.max_instances, 1000);
      if (e.depth == kKeepAll) {
        EXPECT_EQ(attributes.topic.historyQos.kind, dds::KEEP_ALL_HISTORY_QOS);
        EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples_per_instance, 1000);
        EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples, 1000000);
      } else {
        EXPECT_EQ(attributes.topic.historyQos.kind, dds::KEEP_LAST_HISTORY_QOS);
        EXPECT_EQ(attributes.topic.historyQos.depth, e.depth);
        EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples_per_instance, e.depth);
      }
    }
  }
}

TEST_F(FastDdsProfilesTest, recorder_readers_keep_every_sample_of_every_topic) {
  ASSERT_EQ(std::size(kRecorderExpected), fastdds_topics().size());
  for (const RecorderExpected& e : kRecorderExpected) {
    SCOPED_TRACE(e.profile);
    eprosima::fastrtps::SubscriberAttributes attributes;
    ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(e.profile, attributes, false),
              XMLP_ret::XML_OK);
    EXPECT_EQ(attributes.qos.m_reliability.kind, kReliable);
    EXPECT_EQ(attributes.qos.m_durability.kind, e.durability);
    EXPECT_EQ(attributes.topic.historyQos.kind, dds::KEEP_ALL_HISTORY_QOS);
    EXPECT_EQ(attributes.topic.resourceLimitsQos.max_instances, 1000);
    EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples_per_instance, 1000);
    EXPECT_EQ(attributes.topic.resourceLimitsQos.max_samples, 1000000);
  }
}

// A rig with a hot-standby solver: "T.exclusive.X" is "T.X" plus EXCLUSIVE ownership,
// MANUAL_BY_TOPIC liveliness (50 ms lease) and a 500 ms deadline (docs/RIG.md).
template <typename Attributes>
void expect_exclusive_twin(const Attributes& plain, const Attributes& exclusive) {
  EXPECT_EQ(plain.qos.m_ownership.kind, dds::SHARED_OWNERSHIP_QOS);
  EXPECT_EQ(exclusive.qos.m_ownership.kind, dds::EXCLUSIVE_OWNERSHIP_QOS);
  EXPECT_EQ(exclusive.qos.m_liveliness.kind, dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_EQ(exclusive.qos.m_liveliness.lease_duration.to_ns(), 50'000'000);
  EXPECT_EQ(exclusive.qos.m_deadline.period.to_ns(), 500'000'000);
  EXPECT_EQ(exclusive.qos.m_reliability.kind, plain.qos.m_reliability.kind);
  EXPECT_EQ(exclusive.qos.m_durability.kind, plain.qos.m_durability.kind);
  EXPECT_EQ(exclusive.topic.historyQos.kind, plain.topic.historyQos.kind);
  EXPECT_EQ(exclusive.topic.historyQos.depth, plain.topic.historyQos.depth);
  EXPECT_EQ(exclusive.topic.resourceLimitsQos.max_instances,
            plain.topic.resourceLimitsQos.max_instances);
  EXPECT_EQ(exclusive.topic.resourceLimitsQos.max_samples_per_instance,
            plain.topic.resourceLimitsQos.max_samples_per_instance);
}

TEST_F(FastDdsProfilesTest, exclusive_profiles_are_the_plain_ones_with_ownership_and_liveliness) {
  for (const char* profile :
       {"mwd/attitude.writer", "mwd/attitude_history.writer", "mwd/survey_station.writer"}) {
    SCOPED_TRACE(profile);
    FastDdsBusConfig config;
    config.exclusive_ownership = true;
    const std::string name(profile);
    const std::string topic = name.substr(0, name.find('.'));
    eprosima::fastrtps::PublisherAttributes plain, exclusive;
    ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(profile, plain, false), XMLP_ret::XML_OK);
    ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(
                  endpoint_profile(config, {{topic, name}}, topic, ""), exclusive, false),
              XMLP_ret::XML_OK);
    expect_exclusive_twin(plain, exclusive);
    // The writer asserts between writes more often than the lease.
    EXPECT_LT(exclusive.qos.m_liveliness.announcement_period.to_ns(), 50'000'000);
  }
  for (const char* profile : {"mwd/attitude.reader", "mwd/attitude.latest.reader",
                              "mwd/attitude_history.reader", "mwd/attitude.recorder.reader",
                              "mwd/survey_station.reader", "mwd/survey_station.recorder.reader"}) {
    SCOPED_TRACE(profile);
    FastDdsBusConfig config;
    config.exclusive_ownership = true;
    const std::string name(profile);
    const std::string topic = name.substr(0, name.find('.'));
    eprosima::fastrtps::SubscriberAttributes plain, exclusive;
    ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(profile, plain, false), XMLP_ret::XML_OK);
    ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes(
                  endpoint_profile(config, {{topic, name}}, topic, ""), exclusive, false),
              XMLP_ret::XML_OK);
    expect_exclusive_twin(plain, exclusive);
  }
}

TEST_F(FastDdsProfilesTest, every_topic_has_its_default_writer_and_reader_profile) {
  for (const FastDdsTopic& topic : fastdds_topics()) {
    eprosima::fastrtps::PublisherAttributes writer;
    eprosima::fastrtps::SubscriberAttributes reader;
    EXPECT_EQ(XMLProfileManager::fillPublisherAttributes(topic.writer_profile, writer, false),
              XMLP_ret::XML_OK)
        << topic.writer_profile;
    EXPECT_EQ(XMLProfileManager::fillSubscriberAttributes(topic.reader_profile, reader, false),
              XMLP_ret::XML_OK)
        << topic.reader_profile;
  }
}

// The live attitude path stays light at 100 tools x 100 Hz over UDP: the deep history is on a
// topic of its own (written synchronously: unread, a write makes no system call), the live
// solutions leave on Fast DDS's thread (many a datagram), and the UDP sockets hold more than the
// OS default's two ticks of 100 tools (docs/BENCHMARKS.md).
TEST_F(FastDdsProfilesTest, live_attitudes_are_light_and_the_deep_history_is_apart) {
  for (const char* suffix : {"writer", "exclusive.writer"}) {
    SCOPED_TRACE(suffix);
    eprosima::fastrtps::PublisherAttributes live, history;
    ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(std::string("mwd/attitude.") + suffix,
                                                         live, false),
              XMLP_ret::XML_OK);
    ASSERT_EQ(XMLProfileManager::fillPublisherAttributes(
                  std::string("mwd/attitude_history.") + suffix, history, false),
              XMLP_ret::XML_OK);
    EXPECT_EQ(live.topic.historyQos.depth, 100);
    EXPECT_EQ(history.topic.historyQos.depth, 500);
    EXPECT_EQ(history.topic.resourceLimitsQos.max_samples, 500000);
    EXPECT_EQ(live.qos.m_publishMode.kind, dds::ASYNCHRONOUS_PUBLISH_MODE);
    EXPECT_EQ(history.qos.m_publishMode.kind, dds::SYNCHRONOUS_PUBLISH_MODE);
  }
  eprosima::fastrtps::ParticipantAttributes participant;
  ASSERT_EQ(XMLProfileManager::fillParticipantAttributes("mwd_participant", participant, false),
            XMLP_ret::XML_OK);
  int udp = 0;
  for (const auto& descriptor : participant.rtps.userTransports) {
    const auto transport =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(descriptor);
    if (!transport) continue;  // shared memory
    ++udp;
    EXPECT_EQ(transport->sendBufferSize, 4194304U);
    EXPECT_EQ(transport->receiveBufferSize, 4194304U);
    // No datagram the IP layer must split (a lost piece loses the whole): see the profiles.
    EXPECT_EQ(transport->maxMessageSize, kDatagramCap);
  }
  EXPECT_EQ(udp, 1);
}

// The UDPv4 datagram sizes of a participant QoS.
std::vector<std::uint32_t> udp_datagram_sizes(const dds::DomainParticipantQos& qos) {
  std::vector<std::uint32_t> sizes;
  for (const auto& descriptor : qos.transport().user_transports) {
    const auto udp =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(descriptor);
    if (udp) sizes.push_back(udp->maxMessageSize);
  }
  return sizes;
}

TEST_F(FastDdsProfilesTest, a_secured_participant_gets_datagrams_that_hold_a_handshake) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("mwd_participant", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(udp_datagram_sizes(qos), std::vector<std::uint32_t>{kDatagramCap});
  EXPECT_EQ(allow_handshake_datagrams(qos), 1);
  EXPECT_EQ(udp_datagram_sizes(qos), std::vector<std::uint32_t>{kFastDdsDefaultDatagram});
  EXPECT_EQ(allow_handshake_datagrams(qos), 0);  // raised once
  // The profile itself is unchanged: a plain participant made from it keeps 1200.
  dds::DomainParticipantQos plain;
  ASSERT_EQ(factory->get_participant_qos_from_profile("mwd_participant", plain),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(udp_datagram_sizes(plain), std::vector<std::uint32_t>{kDatagramCap});
}

TEST_F(FastDdsProfilesTest, participant_uses_only_its_own_transports) {
  eprosima::fastrtps::ParticipantAttributes attributes;
  ASSERT_EQ(XMLProfileManager::fillParticipantAttributes("mwd_participant", attributes, false),
            XMLP_ret::XML_OK);
  EXPECT_FALSE(attributes.rtps.useBuiltinTransports);
#ifdef MWD_PROFILES_BUILTIN
  // Shared memory on the host, UDPv4 to other hosts.
  EXPECT_EQ(attributes.rtps.userTransports.size(), 2U);
#else
  // UDPv4 on 127.0.0.1 alone, found through unicast initial peers.
  EXPECT_EQ(attributes.rtps.userTransports.size(), 1U);
  EXPECT_FALSE(attributes.rtps.builtin.initialPeersList.empty());
#endif
}

}  // namespace
}  // namespace mwd::transport
