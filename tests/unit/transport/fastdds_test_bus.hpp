#pragma once
// A Fast DDS bus of a test on its own domain, with the test loopback profile (MWD_QOS_TEST_FILE).

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::transport::test {

inline std::unique_ptr<MessageBus> make_test_fastdds_bus(int domain_id, const std::string& name,
                                                         FastDdsBusConfig config = {}) {
  config.domain_id = domain_id;
  config.qos_file = MWD_QOS_TEST_FILE;
  config.participant_name = name;
  auto bus = make_fastdds_bus(config);
  EXPECT_TRUE(bus.ok()) << bus.status().message();
  return bus.ok() ? std::move(bus).value() : nullptr;
}

}  // namespace mwd::transport::test
