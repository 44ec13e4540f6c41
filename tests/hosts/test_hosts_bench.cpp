// The latency benchmark across hosts (bench/latency/across-hosts.sh): a smoke run of one tool for
// 2 s with the latency tool, the solver (then the bare relay) and the gateway each on a host of
// its own. It checks that the run ends well and its figures are whole, never how fast they are.
#include <nlohmann/json.hpp>
#include <set>

#include "hosts_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

std::string across_hosts_script() {
  return std::string(MWD_SOURCE_DIR) + "/bench/latency/across-hosts.sh";
}

class HostsBenchTest : public RigTest {};

TEST_F(HostsBenchTest, one_tool_across_three_hosts_reaches_the_rig_and_the_relay) {
  // GIVEN the benchmark over three namespace hosts, one tool at 100 Hz for 2 s
  auto& bench = *processes_.emplace_back(std::make_unique<ChildProcess>(
      std::vector<std::string>{across_hosts_script(), "--bin-dir", MWD_BIN_DIR, "--tools", "1",
                               "--seconds", "2", "--json", path("bench.json"), "--work-dir",
                               path("work")},
      path("bench.out"), path("bench.err")));
  // WHEN it runs to its end THEN it exits 0
  const auto status = bench.wait_for_exit(150s);
  ASSERT_TRUE(status.has_value()) << "still running after 150 s\n" << bench.err();
  ASSERT_EQ(*status, 0) << "the hosts tests need root and iproute2 (deploy/install-deps.sh)\n"
                        << bench.out() << bench.err();

  // AND its JSON holds one rig and one relay run that both received samples
  const auto json = nlohmann::json::parse(ChildProcess::read_file(path("bench.json")),
                                          /*callback=*/nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(json.is_discarded()) << ChildProcess::read_file(path("bench.json"));
  ASSERT_TRUE(json.contains("runs") && json["runs"].is_array());
  ASSERT_EQ(json["runs"].size(), 2u) << json.dump(2);
  std::set<std::string> paths;
  for (const auto& run : json["runs"]) {
    const std::string name = run.value("path", "");
    paths.insert(name);
    EXPECT_EQ(run.value("tools", 0), 1);
    EXPECT_GT(run.value("published", 0u), 0u) << name;
    EXPECT_GT(run.value("received", 0u), 0u) << name;
    for (const char* key : {"p50", "p99", "p99_9"}) {
      EXPECT_TRUE(run["latency"][key].is_number()) << name << " " << key;
    }
    // AND each process ran on a host of its own: one UDP namespace per process, CPU of each
    const std::set<std::string> expected =
        name == "rig" ? std::set<std::string>{"mwd-gateway", "mwd-pipeline-latency", "mwd-solver"}
                      : std::set<std::string>{"mwd-bare-relay", "mwd-pipeline-latency"};
    std::set<std::string> namespaces, cpu;
    for (const auto& [label, counters] : run["udp"].items()) {
      namespaces.insert(label);
      EXPECT_GT(counters.value("in_datagrams", 0u), 0u) << name << " " << label;
    }
    for (const auto& [process, percent] : run["cpu_percent"].items()) {
      cpu.insert(process);
      EXPECT_TRUE(percent.is_number()) << name << " " << process;
    }
    EXPECT_EQ(namespaces, expected) << name;
    EXPECT_EQ(cpu, expected) << name;
  }
  EXPECT_EQ(paths, (std::set<std::string>{"rig", "relay"}));
  EXPECT_TRUE(json["host"]["load_average_before"].is_string());

  // AND the printed report has the table, a row per path, and the hosts it ran on
  const std::string out = bench.out();
  for (const char* text : {"across-hosts.sh: hosts tool 169.254.10.", "tools  path", "    1  rig ",
                           "    1  relay ", "UDP per network namespace", "load average"}) {
    EXPECT_NE(out.find(text), std::string::npos) << "no '" << text << "' in:\n" << out;
  }
}

TEST_F(HostsBenchTest, a_bad_flag_exits_2_with_the_reason) {
  // GIVEN each bad flag of the script WHEN it runs THEN it exits 2 saying why
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--loss", "101"},
                                               {"--shape", "fast"},
                                               {"--discovery", "ring"},
                                               {"--launcher", "mwd-solver=true"},
                                               {"--bin-dir", "/nonexistent"}}) {
    std::vector<std::string> argv{across_hosts_script()};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_NE(r.err.find("ERROR: "), std::string::npos) << r.err;
  }
  // AND the latency tool's own --launcher is checked before anything starts
  for (const char* spec : {"mwd-solver", "mwd-recorder=true", "mwd-solver= "}) {
    const ProcessResult r =
        run_process({std::string(MWD_BIN_DIR) + "/mwd-pipeline-latency", "--launcher", spec});
    EXPECT_EQ(r.exit_code, 2) << spec << ": " << r.err;
    EXPECT_NE(r.err.find("launcher: "), std::string::npos) << spec << ": " << r.err;
  }
}

}  // namespace
}  // namespace mwd::test
