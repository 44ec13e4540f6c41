// The guest itself, before any CAN case relies on it: the project's executables and their
// shared libraries made it into the VM and run there, and the files services need are in place.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "mwd/test/process.hpp"
#include "vm_support.hpp"

namespace mwd::vm {
namespace {

// The service executables this build has (comma-separated, from tests/vm/CMakeLists.txt).
std::vector<std::string> expected_binaries() {
  std::vector<std::string> names;
  std::string list = MWD_VM_EXPECTED_BINARIES;
  std::size_t start = 0;
  while (start <= list.size() && !list.empty()) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    if (end > start) names.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return names;
}

class GuestSetupTest : public ::testing::Test {};

TEST_F(GuestSetupTest, every_service_executable_of_the_build_runs_in_the_guest) {
  // GIVEN the service executables the build made
  const std::vector<std::string> names = expected_binaries();
  ASSERT_FALSE(names.empty()) << "the build lists no service executables";
  for (const std::string& name : names) {
    const std::string path = project_binary(name);
    ASSERT_TRUE(is_executable(path)) << path << " is not in the guest: was " << name << " built?";

    // WHEN each is asked for its version
    const test::ProcessResult version = test::run_process({path, "--version"});

    // THEN it starts (its shared libraries load) and names itself and the project's version
    EXPECT_EQ(version.exit_code, 0) << name << ": " << version.err;
    EXPECT_EQ(version.out, name + " " + MWD_VERSION + "\n") << name << ": " << version.err;
  }
}

TEST_F(GuestSetupTest, deploy_files_are_at_their_repository_paths) {
  // GIVEN the guest's /mwd root; THEN the profiles, the DBC file and the scenarios are there
  for (const char* relative :
       {"fastdds/mwd_test_loopback.xml", "can/mwd.dbc", "scenarios/demo.yaml"}) {
    EXPECT_FALSE(read_text(deploy_file(relative)).empty()) << deploy_file(relative);
  }
}

TEST_F(GuestSetupTest, pseudo_terminals_and_shared_memory_are_usable) {
  // GIVEN the guest's /dev (a pty pair is the serial line of the rig, /dev/shm the Fast DDS
  // shared memory transport); WHEN a shell opens both; THEN it can
  const test::ProcessResult result =
      test::run_process({"/bin/sh", "-c",
                         "test -c /dev/ptmx && test -d /dev/pts && touch /dev/shm/mwd-probe && "
                         "rm /dev/shm/mwd-probe && echo ok"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "ok\n");
}

TEST_F(GuestSetupTest, fast_dds_carries_samples_from_acquisition_to_solver_over_loopback) {
  // GIVEN the solver on a domain of this case's own with the loopback-only profile (only lo is
  // up in the guest)
  const std::vector<std::string> bus{"--domain-id", "42", "--qos-file",
                                     deploy_file("fastdds/mwd_test_loopback.xml")};
  std::vector<std::string> solver_argv{project_binary("mwd-solver")};
  solver_argv.insert(solver_argv.end(), bus.begin(), bus.end());
  ASSERT_TRUE(is_executable(solver_argv[0])) << solver_argv[0];
  test::ChildProcess solver(solver_argv, "/tmp/dds-solver.out", "/tmp/dds-solver.err");
  ASSERT_TRUE(solver.started());

  // WHEN the simulator publishes 5 samples once it has matched a reader (and waits for their
  // acknowledgment before it exits)
  std::vector<std::string> acquisition_argv{project_binary("mwd-acquisition"),
                                            "--count",
                                            "5",
                                            "--rate-hz",
                                            "10",
                                            "--wait-for-readers-s",
                                            "120"};
  acquisition_argv.insert(acquisition_argv.end(), bus.begin(), bus.end());
  const test::ProcessResult acquisition = test::run_process(acquisition_argv);
  const std::string acquisition_log = acquisition.out + acquisition.err;
  EXPECT_EQ(acquisition.exit_code, 0) << acquisition_log;
  EXPECT_EQ(acquisition_log.find("no reader"), std::string::npos) << acquisition_log;

  // THEN the solver, stopped, received and solved all five
  EXPECT_EQ(solver.stop(std::chrono::seconds(30)), std::optional<int>(0)) << solver.err();
  const std::string solver_log = solver.out() + solver.err();
  EXPECT_NE(solver_log.find("5 samples received, 5 solutions, 0 rejected"), std::string::npos)
      << solver_log;
}

}  // namespace
}  // namespace mwd::vm
