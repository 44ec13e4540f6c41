// The service skeleton: standard flags, config file then flags, the bus section, exit status.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/cli_app.hpp"
#include "mwd/service/service_app.hpp"

namespace mwd::service {
namespace {

class ServiceAppTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const std::string& file : files_) std::remove(file.c_str());
  }
  std::string write_config(const std::string& text) {
    const std::string path = ::testing::TempDir() + "service_app_" + std::to_string(::getpid()) +
                             "_" + std::to_string(files_.size()) + ".yaml";
    std::ofstream(path) << text;
    files_.push_back(path);
    return path;
  }
  static std::optional<int> parse(ServiceApp& app, std::vector<std::string> args) {
    std::vector<const char*> argv{"mwd-test"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    return app.parse(static_cast<int>(argv.size()), argv.data());
  }

 private:
  std::vector<std::string> files_;
};

TEST_F(ServiceAppTest, the_file_is_read_first_and_the_flags_override_it) {
  // GIVEN a config with a log level, a bus section and a service key, and flags for two of them
  const std::string path =
      write_config("log_level: debug\nrate: 5\nbus: {domain_id: 17, participant_profile: p}\n");
  ServiceApp app{"mwd-test", "test"};
  BusOptions bus{app};
  int rate_flag = 0;
  app.cli().add_option("--rate", rate_flag);
  ASSERT_FALSE(parse(app, {"--config", path, "--domain-id", "23", "--log-level", "warn"}));
  // WHEN the config is loaded and the flags laid over it
  int rate = 0;
  std::string level = "info";
  const core::Status st = app.load_config([&](const YAML::Node& root) -> core::Status {
    if (auto s = runtime::reject_unknown_keys(root, {"log_level", "rate", "bus"}, path); !s.ok()) {
      return s;
    }
    if (auto s = runtime::read_optional(root, "log_level", level, path); !s.ok()) return s;
    return runtime::read_optional(root, "rate", rate, path);
  });
  ASSERT_TRUE(st.ok()) << st.message();
  // THEN the file's values stand where no flag was given, and the flags win where given
  EXPECT_EQ(rate, 5);
  EXPECT_EQ(bus.config().participant_profile, "p");
  EXPECT_EQ(bus.config().domain_id, 23);
  EXPECT_EQ(bus.config().participant_name, "mwd-test");
  auto logger = app.make_logger(level);
  ASSERT_TRUE(logger.ok());
  EXPECT_EQ(logger.value()->level(), spdlog::level::warn);
  // AND the bus takes the logger for its own messages
  EXPECT_EQ(bus.config().logger, logger.value());
}

TEST_F(ServiceAppTest, without_a_file_the_defaults_and_flags_stand) {
  ServiceApp app{"mwd-test2", "test"};
  BusOptions bus{app};
  bus.config().domain_id = 9;
  ASSERT_FALSE(parse(app, {}));
  bool read = false;
  ASSERT_TRUE(app.load_config([&](const YAML::Node&) -> core::Status {
                   read = true;
                   return {};
                 })
                  .ok());
  EXPECT_FALSE(read);
  EXPECT_EQ(bus.config().domain_id, 9);
  EXPECT_EQ(app.config_where(), "config");
}

TEST_F(ServiceAppTest, a_bad_bus_section_fails_naming_the_file_and_key) {
  const std::string path = write_config("bus: {domain_id: 999}\n");
  ServiceApp app{"mwd-test3", "test"};
  BusOptions bus{app};
  ASSERT_FALSE(parse(app, {"--config", path}));
  const core::Status st = app.load_config([](const YAML::Node&) { return core::Status{}; });
  EXPECT_EQ(st.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find(path + ".bus.domain_id"), std::string::npos) << st.message();
}

TEST_F(ServiceAppTest, an_unknown_log_level_is_refused_naming_where_it_came_from) {
  ServiceApp app{"mwd-test4", "test"};
  ASSERT_FALSE(parse(app, {"--log-level", "loud"}));
  auto logger = app.make_logger("info");
  ASSERT_FALSE(logger.ok());
  EXPECT_NE(logger.status().message().find("--log-level: unknown log level 'loud'"),
            std::string::npos)
      << logger.status().message();
}

TEST_F(ServiceAppTest, bad_flags_are_usage_errors_and_help_and_version_end_with_zero) {
  {
    ServiceApp app{"mwd-test5", "test"};
    EXPECT_EQ(parse(app, {"--no-such-flag"}), kExitUsage);
  }
  {
    ServiceApp app{"mwd-test6", "test"};
    BusOptions bus{app};
    EXPECT_EQ(parse(app, {"--domain-id", "500"}), kExitUsage);
  }
  {
    ServiceApp app{"mwd-test7", "test"};
    EXPECT_EQ(parse(app, {"--config", "/no/such/config.yaml"}), kExitUsage);
  }
  {
    ServiceApp app{"mwd-test8", "test"};
    testing::internal::CaptureStdout();
    EXPECT_EQ(parse(app, {"--version"}), kExitOk);
    EXPECT_EQ(testing::internal::GetCapturedStdout(),
              std::string("mwd-test8 ") + MWD_VERSION + "\n");
  }
}

TEST(ExitCodesTest, help_lists_the_standard_codes_with_the_executables_notes) {
  const std::string help =
      exit_codes_help({{kExitUnavailable, "the serial device"}, {kExitIncomplete, "partial"}});
  EXPECT_EQ(help,
            "Exit status (the same for every mwd executable):\n"
            "    0  done (a service stopped by SIGINT/SIGTERM too)\n"
            "    1  failed while running\n"
            "    2  bad usage: a flag, the config file or an input file\n"
            "    3  could not open the bus, a device or the log store; the serial device\n"
            "    4  partial\n");
  CliApp app{"mwd-x", "x"};
  EXPECT_NE(app.cli().help().find("    3  could not open the bus"), std::string::npos);
}

TEST(ExitCodesTest, a_refused_request_is_usage_and_anything_else_unavailable) {
  EXPECT_EQ(exit_code_for_open({core::StatusCode::kInvalidArgument, "no profile"}), kExitUsage);
  EXPECT_EQ(exit_code_for_open({core::StatusCode::kParseError, "bad XML"}), kExitUsage);
  EXPECT_EQ(exit_code_for_open({core::StatusCode::kIoError, "no device"}), kExitUnavailable);
}

}  // namespace
}  // namespace mwd::service
