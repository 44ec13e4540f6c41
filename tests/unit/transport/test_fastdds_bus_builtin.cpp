// A bus with no profiles file at all: the built-in single-host profiles (shared memory and
// UDPv4). A process of its own, since Fast DDS keeps one set of profile names per process.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

constexpr int kTestDomain = 213;  // apart from the loopback tests (57) and the rig tests

// Fast DDS's shared-memory port files of this test's domain (ports 7400 + 250 * domain + offset,
// so attributable to this test even when other processes use shared memory meanwhile).
std::set<std::string> domain_port_files() {
  constexpr int kFirstPort = 7400 + 250 * kTestDomain;
  const std::string prefix = "fastrtps_port";
  std::set<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", error)) {
    const std::string name = entry.path().filename().string();
    const auto at = name.find(prefix);  // also sem.fastrtps_port<port>_mutex
    if (at == std::string::npos) continue;
    const int port = std::atoi(name.c_str() + at + prefix.size());
    if (port >= kFirstPort && port < kFirstPort + 250) names.insert(name);
  }
  return names;
}

// The Fast DDS shared-memory files this process has mapped; with `linked_only`, only those
// still in /dev/shm (Fast DDS may keep an unlinked segment mapped until the process exits,
// which leaves nothing behind).
std::vector<std::string> mapped_fastdds_files(bool linked_only) {
  std::vector<std::string> mapped;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find("/dev/shm/fastrtps") == std::string::npos) continue;
    if (linked_only && line.find("(deleted)") != std::string::npos) continue;
    mapped.push_back(line);
  }
  return mapped;
}

class FastDdsBuiltinBusTest : public ::testing::Test {};

TEST_F(FastDdsBuiltinBusTest, runs_without_profiles_file_and_leaves_no_shared_memory_behind) {
  ASSERT_TRUE(domain_port_files().empty()) << "another process uses domain " << kTestDomain;
  {
    // GIVEN two buses with no qos_file
    FastDdsBusConfig config;
    config.domain_id = kTestDomain;
    auto a = make_fastdds_bus(config);
    auto b = make_fastdds_bus(config);
    ASSERT_TRUE(a.ok()) << a.status().message();
    ASSERT_TRUE(b.ok()) << b.status().message();
    // WHEN one writes raw samples  THEN the other receives them
    auto writer = (*a)->writer<transport::RawSampleMsg>();
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    test::Inbox<RawSampleMsg> inbox("builtin/");
    auto subscription = (*b)->subscribe<transport::RawSampleMsg>(inbox.handler());
    ASSERT_TRUE(subscription.ok()) << subscription.status().message();
    const RawSampleMsg sent = test::make_raw_sample("builtin/T1", 9);
    ASSERT_TRUE(test::write_until_matched(**writer, inbox, sent));
    test::expect_same(sent, inbox.all().front().message);
    // AND the shared-memory transport is in use
    EXPECT_FALSE(domain_port_files().empty());
    EXPECT_FALSE(mapped_fastdds_files(false).empty());
  }
  // AND once everything is destroyed, none of its shared-memory files remain
  const std::set<std::string> after = domain_port_files();
  EXPECT_TRUE(after.empty()) << "left behind: /dev/shm/" << *after.begin();
  const std::vector<std::string> mapped = mapped_fastdds_files(true);
  EXPECT_TRUE(mapped.empty()) << "mapped and still in /dev/shm: " << mapped.front();
}

}  // namespace
}  // namespace mwd::transport
