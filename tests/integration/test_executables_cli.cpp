// Every mwd executable is built on the one skeleton: --version names it, --help lists the one
// exit status scheme, and a bad flag is a usage error (exit 2).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mwd/test/process.hpp"

namespace mwd::test {
namespace {

const std::vector<std::string>& executables() {
  static const std::vector<std::string> kExecutables = [] {
    std::vector<std::string> names{
        "mwd-acquisition", "mwd-solver",    "mwd-gateway", "mwd-can-bridge",
        "mwd-rig-depth",   "mwd-record",    "mwd-replay",  "mwd-calibrate",
        "mwd-log",         "mwd-mcap",      "mwd-monitor", "mwd-solve",
        "mwd-survey",      "mwd-turntable", "mwd-field",   "mwd-dashboard"};
#ifdef MWD_WITH_LATENCY_BENCH
    names.insert(names.end(), {"mwd-bare-relay", "mwd-pipeline-latency"});
#endif
    return names;
  }();
  return kExecutables;
}

std::string bin_path(const std::string& name) {
  return std::string(MWD_BIN_DIR) + "/" + name;
}

TEST(ExecutablesCliTest, every_executable_shows_the_one_exit_status_scheme_in_its_help) {
  for (const std::string& exe : executables()) {
    // WHEN asked for help and for its version
    const ProcessResult help = run_process({bin_path(exe), "--help"});
    const ProcessResult version = run_process({bin_path(exe), "--version"});
    // THEN both end with 0, the help lists the standard codes and the version names the tool
    EXPECT_EQ(help.exit_code, 0) << exe << help.err;
    for (const char* line :
         {"Exit status (the same for every mwd executable):", "    1  failed while running",
          "    2  bad usage: a flag, the config file or an input file",
          "    3  could not open the bus, a device or the log store"}) {
      EXPECT_NE(help.out.find(line), std::string::npos) << exe << " --help lacks: " << line;
    }
    EXPECT_EQ(version.exit_code, 0) << exe;
    EXPECT_EQ(version.out.rfind(exe + " ", 0), 0u) << exe << ": " << version.out;
  }
}

TEST(ExecutablesCliTest, a_flag_no_executable_has_is_a_usage_error) {
  for (const std::string& exe : executables()) {
    const ProcessResult result = run_process({bin_path(exe), "--no-such-flag"});
    EXPECT_EQ(result.exit_code, 2) << exe << ": " << result.err;
  }
}

TEST(ExecutablesCliTest, every_service_takes_the_standard_flags) {
  for (const std::string& exe : executables()) {
    const ProcessResult help = run_process({bin_path(exe), "--help"});
    const bool file_tool = exe == "mwd-mcap" || exe == "mwd-solve" || exe == "mwd-survey" ||
                           exe == "mwd-turntable" || exe == "mwd-field";
    if (file_tool) continue;  // no config file, no logger: CliApp only
    for (const char* flag : {"--config", "--log-level", "--version"}) {
      EXPECT_NE(help.out.find(flag), std::string::npos) << exe << " lacks " << flag;
    }
  }
}

TEST(ExecutablesCliTest, a_tool_id_flag_that_is_not_printable_is_a_usage_error) {
  // A tool id given on the command line enters here: refused before anything starts.
  const std::string forged = "tool-1\nforged";
  const std::vector<std::vector<std::string>> runs{
      {bin_path("mwd-solver"), "--tool", forged},
      {bin_path("mwd-gateway"), "--tool-id", forged, "--device", "/dev/null", "--log-store",
       "/nonexistent/never.sqlite"},
      {bin_path("mwd-can-bridge"), "--tool", forged}};
  for (const auto& argv : runs) {
    const ProcessResult result = run_process(argv);
    EXPECT_EQ(result.exit_code, 2) << argv[0] << ": " << result.err;
    EXPECT_NE(result.err.find("'tool-1\\nforged'"), std::string::npos) << argv[0] << result.err;
  }
}

}  // namespace
}  // namespace mwd::test
