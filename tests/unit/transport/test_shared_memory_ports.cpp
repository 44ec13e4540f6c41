// Which participant id a participant on shared memory takes: never one whose ports a killed
// participant may have left mapped (services/lib/transport/fastdds/source/shared_memory_ports.hpp).
#include <fstream>
#include <memory>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "mwd/test/temp_dir.hpp"
#include "shared_memory_ports.hpp"

namespace mwd::transport::fastdds {
namespace {

using eprosima::fastdds::dds::DomainParticipantQos;

class SharedMemoryPortsTest : public ::testing::Test {
 protected:
  void make(const std::string& name) { std::ofstream(dir_.file(name)) << ""; }
  std::optional<std::int32_t> id_on(std::uint32_t domain) {
    return unused_shared_memory_participant_id(qos_, domain, dir_.path());
  }

  mwd::test::TempDir dir_{"shm-ports"};
  DomainParticipantQos qos_;  // Fast DDS's default ports: 7400 + 250 domain + 10|11 + 2 id
};

TEST_F(SharedMemoryPortsTest, an_empty_directory_gives_the_first_id) {
  EXPECT_EQ(id_on(0), 0);
  EXPECT_EQ(id_on(5), 0);
}

TEST_F(SharedMemoryPortsTest, an_id_whose_metatraffic_or_user_port_was_made_is_skipped) {
  make("fastrtps_port7410");  // id 0, metatraffic
  EXPECT_EQ(id_on(0), 1);
  make("fastrtps_port7413");  // id 1, user data
  EXPECT_EQ(id_on(0), 2);
  // A port's lock or mutex alone is enough: its segment was made.
  make("fastrtps_port7414_el");
  make("sem.fastrtps_port7417_mutex");
  EXPECT_EQ(id_on(0), 4);
  // Another domain's ports are another domain's.
  EXPECT_EQ(id_on(1), 0);
}

TEST_F(SharedMemoryPortsTest, no_id_when_every_port_up_to_the_last_was_made) {
  // Domain 232: ports 65410 + 2 id and 65411 + 2 id, the last id 62 (65535).
  for (int port = 65410; port <= 65535; port += 2) make("fastrtps_port" + std::to_string(port));
  EXPECT_EQ(id_on(232), std::nullopt);
}

TEST_F(SharedMemoryPortsTest, shared_memory_is_in_the_builtin_or_a_user_transport) {
  DomainParticipantQos qos;
  EXPECT_TRUE(uses_shared_memory(qos));  // the built-in transports: UDPv4 and shared memory
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  EXPECT_FALSE(uses_shared_memory(qos));
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  EXPECT_TRUE(uses_shared_memory(qos));
}

}  // namespace
}  // namespace mwd::transport::fastdds
