#pragma once
// The rig's services started secured, for the tests of tests/security: each with its identity of
// a PKI of mwd-pki (the shared one unless a test passes its own copy), on the test's domain.

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rig_fixture.hpp"
#include "rig_truth.hpp"
#include "security_fixture.hpp"

namespace mwd::test {

inline std::string one_tool(const std::string& id, double inclination_deg) {
  return "  - id: " + id + "\n    program: [{inclination_deg: " + std::to_string(inclination_deg) +
         ", azimuth_deg: 120, toolface_deg: 40, hold_s: 60}]\n";
}

// The gateway reads the solver's kept attitude history when it starts (and on a gap), so a
// solution published before its secured reader matched still reaches the log store.
inline std::string gateway_config(const std::string& more_bus_keys) {
  return more_bus_keys.empty() ? std::string("log_level: info\n")
                               : "log_level: info\nbus:" + more_bus_keys + "\n";
}

class SecureRigTest : public RigTest {
 protected:
  void SetUp() override {
    RigTest::SetUp();
    ASSERT_FALSE(SharedPki::dir().empty()) << SharedPki::error();
  }
  // Starts exe secured with the PKI at `pki` (the shared one by default).
  ChildProcess& start_secure(const std::string& label, const std::string& exe,
                             std::vector<std::string> args, std::string pki = {}) {
    args.insert(args.begin(), {"--security-dir", pki.empty() ? SharedPki::dir() : pki});
    return start(label, exe, std::move(args));
  }
  // Runs the secured acquisition until the line has `frames` frames, then stops it (SIGTERM), and
  // returns the sequences of `tool` it published (its truth file). Under load a secured gateway
  // may match the solver seconds after the others: what was solved before reaches the log store
  // from the solver's kept history, too old for the line. So the samples go on until the line
  // shows live ones, not for a count that may be over first.
  std::set<std::uint64_t> publish_until_framed(LegacyLine& line, std::size_t frames,
                                               const std::string& tool,
                                               std::vector<std::string> args,
                                               std::string pki = {}) {
    args.insert(args.end(), {"--truth-csv", path("truth.csv"), "--wait-for-readers-s", "20"});
    auto& acquisition = start_secure("acquisition", "mwd-acquisition", std::move(args), pki);
    const bool framed =
        eventually([&] { return line.frames().size() >= frames || !acquisition.running(); },
                   std::chrono::seconds(60), std::chrono::milliseconds(100));
    EXPECT_TRUE(framed && acquisition.running())
        << "the line has " << line.frames().size() << " frames\n"
        << acquisition.err();
    EXPECT_EQ(acquisition.stop(), 0) << acquisition.err();
    const auto truth = read_truth(path("truth.csv"));
    std::set<std::uint64_t> published;
    if (const auto of_tool = truth.find(tool); of_tool != truth.end()) {
      for (const auto& [sequence, attitude] : of_tool->second) published.insert(sequence);
    }
    return published;
  }
  std::string solver_counts(ChildProcess& solver) {
    const std::string err = solver.err();
    const auto at = err.find("stopped: ");
    return at == std::string::npos ? "" : err.substr(at, err.find(',', at) - at);
  }
  // A solver run that must be refused: its exit status and log.
  std::pair<std::optional<int>, std::string> refused_solver(const std::string& pki) {
    auto& solver = start_secure("refused", "mwd-solver",
                                {"--ref-field-nt", "50000", "--ref-dip-deg", "60"}, pki);
    const auto status = solver.wait_for_exit(std::chrono::seconds(30));
    return {status, solver.err()};
  }
};

}  // namespace mwd::test
