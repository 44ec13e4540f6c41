// make_fastdds_bus refuses bad settings with a Status that says what is wrong, before any
// participant starts.
#include <cstdio>
#include <fstream>
#include <map>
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

TEST_F(FastDdsBusErrorsTest, ownership_strength_on_a_shared_rig_is_refused) {
  // A strength means nothing to shared readers, and an exclusive writer would match none.
  FastDdsBusConfig config = loopback();
  config.ownership_strength = 20;
  const auto bus = make_fastdds_bus(config);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(bus.status().message().find("exclusive"), std::string::npos) << bus.status().message();
}

TEST(EndpointProfileTest, exclusive_ownership_names_the_exclusive_profiles_of_the_solvers_topics) {
  FastDdsBusConfig shared;
  FastDdsBusConfig exclusive;
  exclusive.exclusive_ownership = true;
  const std::map<std::string, std::string> none;
  const std::map<std::string, std::string> history{{"mwd/attitude", "mwd/attitude.latest.reader"}};
  const std::map<std::string, std::string> site{{"mwd/attitude", "site.attitude.reader"}};
  // A shared rig: the profiles as they were.
  EXPECT_EQ(endpoint_profile(shared, none, "mwd/attitude", ".writer"), "mwd/attitude.writer");
  EXPECT_EQ(endpoint_profile(shared, history, "mwd/attitude", ".reader"),
            "mwd/attitude.latest.reader");
  // An exclusive rig: the solver's topics, overrides included; other topics unchanged.
  EXPECT_EQ(endpoint_profile(exclusive, none, "mwd/attitude", ".writer"),
            "mwd/attitude.exclusive.writer");
  EXPECT_EQ(endpoint_profile(exclusive, history, "mwd/attitude", ".reader"),
            "mwd/attitude.exclusive.latest.reader");
  EXPECT_EQ(endpoint_profile(exclusive, none, "mwd/survey_station", ".recorder.reader"),
            "mwd/survey_station.exclusive.recorder.reader");
  EXPECT_EQ(endpoint_profile(exclusive, none, "mwd/raw_sample", ".reader"),
            "mwd/raw_sample.reader");
  // A profile named otherwise is the site's own: used as it is.
  EXPECT_EQ(endpoint_profile(exclusive, site, "mwd/attitude", ".reader"), "site.attitude.reader");
}

}  // namespace
}  // namespace mwd::transport
