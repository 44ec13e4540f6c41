// The topic table the recorder uses: names, type names and IDL agree with the generated types.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "mwd/transport/idl_convert.hpp"

namespace mwd::transport {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class FastDdsTopicsTest : public ::testing::Test {};

template <typename Msg>
void expect_topic_matches_generated_type() {
  using Traits = fastdds::TopicTraits<Msg>;
  const FastDdsTopic* topic = find_fastdds_topic(Traits::kTopic);
  ASSERT_NE(topic, nullptr) << Traits::kTopic;
  typename Traits::PubSubType type;
  EXPECT_EQ(topic->type_name, type.getName());
  EXPECT_TRUE(type.m_isGetKeyDefined) << topic->topic << " must be keyed";
  EXPECT_EQ(topic->writer_profile, topic->topic + ".writer");
  EXPECT_EQ(topic->reader_profile, topic->topic + ".reader");
  // The IDL defines the struct the type name ends with.
  const std::string struct_name = topic->type_name.substr(topic->type_name.rfind(':') + 1);
  EXPECT_NE(topic->idl.find("struct " + struct_name), std::string::npos) << topic->idl;
  EXPECT_NE(topic->idl.find("module idl"), std::string::npos);
  EXPECT_EQ(topic->idl.find("#include"), std::string::npos) << "includes must be resolved";
}

TEST_F(FastDdsTopicsTest, lists_every_topic_with_its_generated_type_name_and_idl) {
  EXPECT_EQ(fastdds_topics().size(), 6U);
  expect_topic_matches_generated_type<RawSampleMsg>();
  expect_topic_matches_generated_type<AttitudeMsg>();
  expect_topic_matches_generated_type<MagCalibrationMsg>();
  expect_topic_matches_generated_type<SurveyStationMsg>();
  expect_topic_matches_generated_type<ServiceHealthMsg>();
  expect_topic_matches_generated_type<RigDepthMsg>();
}

TEST_F(FastDdsTopicsTest, survey_station_idl_carries_the_attitude_it_nests) {
  const FastDdsTopic* topic = find_fastdds_topic(kSurveyStationTopic);
  ASSERT_NE(topic, nullptr);
  const auto attitude = topic->idl.find("struct Attitude");
  const auto station = topic->idl.find("struct SurveyStation");
  ASSERT_NE(attitude, std::string::npos);
  ASSERT_NE(station, std::string::npos);
  EXPECT_LT(attitude, station) << "a type must be defined before it is used";
}

TEST_F(FastDdsTopicsTest, idl_text_is_the_idl_file) {
  const FastDdsTopic* topic = find_fastdds_topic(kRawSampleTopic);
  ASSERT_NE(topic, nullptr);
  EXPECT_EQ(topic->idl, read_file(std::string(MWD_SOURCE_DIR) + "/idl/mwd/raw_sample.idl"));
}

TEST_F(FastDdsTopicsTest, finds_no_topic_outside_the_rig) {
  EXPECT_EQ(find_fastdds_topic("mwd/raw_samples"), nullptr);
  EXPECT_EQ(find_fastdds_topic(""), nullptr);
}

TEST_F(FastDdsTopicsTest, embedded_profiles_are_the_single_host_file) {
  EXPECT_EQ(std::string(embedded_qos_profiles()),
            read_file(std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd_single_host.xml"));
}

TEST_F(FastDdsTopicsTest, every_profile_file_defines_the_same_endpoints) {
  // Only the participant may differ between the deployment, the site and the test profiles.
  auto endpoints = [](const std::string& xml) {
    const auto first = xml.find("<data_writer");
    const auto end = xml.find("</profiles>");
    return first == std::string::npos || end == std::string::npos ? std::string()
                                                                  : xml.substr(first, end - first);
  };
  const std::string dir = std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/";
  const std::string single = endpoints(read_file(dir + "mwd_single_host.xml"));
  ASSERT_FALSE(single.empty());
  for (const char* file :
       {"mwd_test_loopback.xml", "mwd_discovery_server.xml", "mwd_unicast_peers.xml"}) {
    EXPECT_EQ(single, endpoints(read_file(dir + file))) << file;
  }
}

TEST_F(FastDdsTopicsTest, site_profiles_are_what_mwd_profile_sh_writes_for_the_example_site) {
  // deploy/rig-hosts.example's addresses; the file's header names the command that wrote it.
  const std::string dir = std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/";
  const std::map<std::string, std::vector<std::string>> written{
      {"mwd_discovery_server.xml", {"server", "192.168.10.11:11811", "192.168.10.12:11811"}},
      {"mwd_unicast_peers.xml", {"peers", "192.168.10.11", "192.168.10.12", "192.168.10.13"}}};
  for (const auto& [file, args] : written) {
    std::vector<std::string> argv{dir + "mwd-profile.sh"};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto made = test::run_process(argv);
    ASSERT_EQ(made.exit_code, 0) << made.err;
    EXPECT_EQ(made.out, read_file(dir + file))
        << file << " is not mwd-profile.sh's output: write it again with the script";
  }
  EXPECT_NE(test::run_process({dir + "mwd-profile.sh", "peers", "300.1.1.1"}).exit_code, 0);
  EXPECT_NE(test::run_process({dir + "mwd-profile.sh", "server", "10.0.0.1"}).exit_code, 0);
}

}  // namespace
}  // namespace mwd::transport
