// make_fastdds_bus refuses bad settings with a Status that says what is wrong, before any
// participant starts.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::transport {
namespace {

class FastDdsBusErrorsTest : public ::testing::Test {
 protected:
  static FastDdsBusConfig loopback() {
    FastDdsBusConfig config;
    config.domain_id = 57;
    config.qos_file = MWD_QOS_TEST_FILE;
    return config;
  }
};

TEST_F(FastDdsBusErrorsTest, missing_qos_file_is_an_io_error_naming_the_file) {
  FastDdsBusConfig config = loopback();
  config.qos_file = "/nonexistent/mwd_profiles.xml";
  const auto bus = make_fastdds_bus(config);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(bus.status().message().find("/nonexistent/mwd_profiles.xml"), std::string::npos)
      << bus.status().message();
}

TEST_F(FastDdsBusErrorsTest, unparseable_qos_file_is_a_parse_error) {
  // GIVEN a file that is not XML
  const std::string path =
      ::testing::TempDir() + "mwd_bad_profiles_" + std::to_string(::getpid()) + ".xml";
  std::ofstream(path) << "<dds><profiles><participant profile_name=\"x\">\n";
  FastDdsBusConfig config = loopback();
  config.qos_file = path;
  // WHEN a bus is made from it
  const auto bus = make_fastdds_bus(config);
  std::remove(path.c_str());
  // THEN it is refused as unparseable
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kParseError);
  EXPECT_NE(bus.status().message().find(path), std::string::npos) << bus.status().message();
}

TEST_F(FastDdsBusErrorsTest, missing_participant_profile_is_named) {
  FastDdsBusConfig config = loopback();
  config.participant_profile = "no_such_participant";
  const auto bus = make_fastdds_bus(config);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(bus.status().message().find("no_such_participant"), std::string::npos)
      << bus.status().message();
}

TEST_F(FastDdsBusErrorsTest, domain_id_out_of_range_is_refused) {
  FastDdsBusConfig config = loopback();
  config.domain_id = 233;
  const auto bus = make_fastdds_bus(config);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kInvalidArgument);
}

TEST_F(FastDdsBusErrorsTest, profile_override_for_unknown_topic_is_refused) {
  FastDdsBusConfig config = loopback();
  config.reader_profiles["mwd/attitudes"] = "mwd/attitude.latest.reader";
  const auto bus = make_fastdds_bus(config);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(bus.status().message().find("mwd/attitudes"), std::string::npos);
}

}  // namespace
}  // namespace mwd::transport
