// The `bus:` section of a service's YAML and the bus flags.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include "mwd/service/bus_options.hpp"

namespace mwd::service {
namespace {

using transport::FastDdsBusConfig;

class BusConfigTest : public ::testing::Test {
 protected:
  static core::Status read(const std::string& yaml, FastDdsBusConfig& config) {
    return read_bus_config(YAML::Load(yaml)["bus"], config, "svc.yaml: bus");
  }
};

TEST_F(BusConfigTest, reads_every_key_of_a_good_section) {
  // GIVEN a section with every key
  FastDdsBusConfig config;
  const core::Status status = read(R"(
bus:
  domain_id: 57
  qos_file: deploy/fastdds/mwd_test_loopback.xml
  participant_profile: other_participant
  writer_profiles: {mwd/attitude: mwd/attitude.fast.writer}
  reader_profiles:
    mwd/attitude: mwd/attitude.latest.reader
)",
                                   config);
  // THEN each lands in the config
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.domain_id, 57);
  EXPECT_EQ(config.qos_file, "deploy/fastdds/mwd_test_loopback.xml");
  EXPECT_EQ(config.participant_profile, "other_participant");
  EXPECT_EQ(config.writer_profiles.at("mwd/attitude"), "mwd/attitude.fast.writer");
  EXPECT_EQ(config.reader_profiles.at("mwd/attitude"), "mwd/attitude.latest.reader");
}

TEST_F(BusConfigTest, keeps_defaults_for_absent_keys) {
  FastDdsBusConfig config;
  config.participant_name = "mwd-solver";
  ASSERT_TRUE(read("bus:\n  domain_id: 3\n", config).ok());
  EXPECT_EQ(config.domain_id, 3);
  EXPECT_EQ(config.qos_file, "");
  EXPECT_EQ(config.participant_profile, "mwd_participant");
  EXPECT_EQ(config.participant_name, "mwd-solver");
  EXPECT_TRUE(config.reader_profiles.empty());
}

TEST_F(BusConfigTest, rejects_unknown_key_naming_it) {
  // GIVEN a typo in a key
  FastDdsBusConfig config;
  const core::Status status = read("bus:\n  domain_idd: 3\n", config);
  // THEN it is refused by name, and the config is untouched
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("domain_idd"), std::string::npos) << status.message();
  EXPECT_EQ(config.domain_id, 0);
}

TEST_F(BusConfigTest, reads_the_ownership_of_a_rig_with_a_hot_standby) {
  FastDdsBusConfig config;
  const core::Status status =
      read("bus:\n  ownership: exclusive\n  ownership_strength: 20\n", config);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(config.exclusive_ownership);
  EXPECT_EQ(config.ownership_strength, 20u);
  // The default: shared, strength 0 (the rig as it was).
  FastDdsBusConfig plain;
  ASSERT_TRUE(read("bus:\n  domain_id: 3\n", plain).ok());
  EXPECT_FALSE(plain.exclusive_ownership);
  EXPECT_EQ(plain.ownership_strength, 0u);
}

TEST_F(BusConfigTest, rejects_a_bad_ownership_naming_the_key) {
  for (const char* yaml : {"bus:\n  ownership: exclusiv\n", "bus:\n  ownership_strength: -1\n",
                           "bus:\n  ownership_strength: 10\n"}) {
    FastDdsBusConfig config;
    const core::Status status = read(yaml, config);
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << yaml;
    EXPECT_NE(status.message().find("ownership"), std::string::npos) << status.message();
    EXPECT_FALSE(config.exclusive_ownership);
    EXPECT_EQ(config.ownership_strength, 0u);
  }
}

TEST_F(BusConfigTest, reads_the_security_directory) {
  FastDdsBusConfig config;
  const core::Status status = read("bus:\n  security: {dir: /etc/mwd/security}\n", config);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.security_dir, "/etc/mwd/security");
}

TEST_F(BusConfigTest, rejects_a_bad_security_section_naming_the_key) {
  // GIVEN a typo inside security, an empty dir, a security that is not a map
  for (const auto& [yaml, expected] :
       {std::pair{"bus:\n  security: {directory: /x}\n", "security"},
        std::pair{"bus:\n  security: {dir: ''}\n", "svc.yaml: bus.security.dir: empty"},
        std::pair{"bus:\n  security: /x\n",
                  "svc.yaml: bus.security: must be a map (dir, identity)"},
        std::pair{"bus:\n  security: {dir: /x, identity: ''}\n",
                  "svc.yaml: bus.security.identity: empty"}}) {
    FastDdsBusConfig config;
    const core::Status status = read(yaml, config);
    // THEN each is refused by name, and the config stays unsecured
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << yaml;
    EXPECT_NE(status.message().find(expected), std::string::npos) << status.message();
    EXPECT_EQ(config.security_dir, "");
  }
}

TEST_F(BusConfigTest, reads_a_per_host_identity) {
  FastDdsBusConfig config;
  config.security_identity = "mwd-solver";
  const core::Status status =
      read("bus:\n  security: {dir: /etc/mwd/security, identity: mwd-solver@doghouse}\n", config);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.security_identity, "mwd-solver@doghouse");
}

TEST(SecurityIdentityTest, a_service_authenticates_as_itself_or_itself_at_a_host) {
  EXPECT_TRUE(check_security_identity("mwd-solver", "mwd-solver").ok());
  EXPECT_TRUE(check_security_identity("mwd-solver", "mwd-solver@doghouse").ok());
  EXPECT_TRUE(check_security_identity("mwd-solver", "mwd-solver@rig-7.site").ok());
  // Another service's identity, a path out of the directory, a bad or over-long host, a
  // control character: each refused, naming the rule.
  for (const std::string& bad : std::vector<std::string>{
           "mwd-gateway", "mwd-solverx", "mwd-solver@", "mwd-solver@../mwd-gateway",
           "mwd-solver@a/b", "mwd-solver@-x", "mwd-solver@" + std::string(64, 'h'),
           std::string("mwd-solver@a\nb"), std::string("../mwd-solver")}) {
    const core::Status status = check_security_identity("mwd-solver", bad);
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(status.message().find("must be 'mwd-solver' or 'mwd-solver@HOST'"), std::string::npos)
        << status.message();
    EXPECT_EQ(status.message().find('\n'), std::string::npos) << "escaped in the message";
  }
}

TEST_F(BusConfigTest, rejects_wrong_type_naming_the_key) {
  FastDdsBusConfig config;
  const core::Status status = read("bus:\n  domain_id: seven\n", config);
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("svc.yaml: bus.domain_id"), std::string::npos)
      << status.message();
}

TEST_F(BusConfigTest, rejects_domain_id_out_of_range) {
  FastDdsBusConfig config;
  EXPECT_FALSE(read("bus:\n  domain_id: 233\n", config).ok());
  EXPECT_FALSE(read("bus:\n  domain_id: -1\n", config).ok());
  EXPECT_TRUE(read("bus:\n  domain_id: 232\n", config).ok());
  EXPECT_EQ(config.domain_id, 232);
}

TEST_F(BusConfigTest, rejects_profile_override_of_unknown_topic) {
  FastDdsBusConfig config;
  const core::Status status =
      read("bus:\n  reader_profiles: {mwd/attitud: mwd/attitude.latest.reader}\n", config);
  EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("mwd/attitud"), std::string::npos) << status.message();
}

TEST_F(BusConfigTest, rejects_section_that_is_not_a_map) {
  FastDdsBusConfig config;
  EXPECT_EQ(read("bus: 57\n", config).code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(read("bus:\n  reader_profiles: [a, b]\n", config).code(),
            core::StatusCode::kInvalidArgument);
}

TEST_F(BusConfigTest, flags_set_domain_and_qos_file) {
  // GIVEN the bus options on an app
  CLI::App app{"test"};
  FastDdsBusConfig config;
  add_bus_options(app, config);
  const std::string qos = MWD_QOS_TEST_FILE;
  std::vector<std::string> args{"--qos-file", qos, "--domain-id", "42"};
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  // WHEN parsed
  app.parse(args);
  // THEN both are set
  EXPECT_EQ(config.domain_id, 42);
  EXPECT_EQ(config.qos_file, qos);
  EXPECT_EQ(app.count("--domain-id"), 1U);
}

TEST_F(BusConfigTest, flags_refuse_domain_out_of_range_and_missing_file) {
  FastDdsBusConfig config;
  {
    CLI::App app{"test"};
    add_bus_options(app, config);
    std::vector<std::string> args{"500", "--domain-id"};
    EXPECT_THROW(app.parse(args), CLI::ValidationError);
  }
  {
    CLI::App app{"test"};
    add_bus_options(app, config);
    std::vector<std::string> args{"/no/such/profiles.xml", "--qos-file"};
    EXPECT_THROW(app.parse(args), CLI::ValidationError);
  }
}

TEST_F(BusConfigTest, the_identity_flag_takes_the_services_own_per_host_name_only) {
  FastDdsBusConfig config;
  {
    CLI::App app{"a solver", "mwd-solver"};
    add_bus_options(app, config);
    std::vector<std::string> args{"mwd-solver@doghouse", "--security-identity"};
    app.parse(args);
    EXPECT_EQ(config.security_identity, "mwd-solver@doghouse");
  }
  {
    CLI::App app{"a solver", "mwd-solver"};
    add_bus_options(app, config);
    std::vector<std::string> args{"mwd-gateway", "--security-identity"};
    EXPECT_THROW(app.parse(args), CLI::ValidationError);
  }
}

}  // namespace
}  // namespace mwd::service
