// The secured rig over three hosts (network namespaces of tests/hosts/netns.sh, each service on
// its own host with its own per-host identity), its traffic captured where a stranger on the rig
// network would tap it: on the hosts' bridge (every port of it). The plain rig's tool id and
// attitude values are in the captured datagrams (the capture and the search work); the secured
// rig's are not.
#include <cstring>
#include <set>

#include "../hosts/hosts_fixture.hpp"
#include "packet_capture.hpp"
#include "security_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class SecureHostsTest : public HostsRigTest {
 protected:
  struct Seen {
    std::size_t datagrams = 0, with_tool_id = 0, with_attitude_value = 0, logged = 0;
    std::string error;
  };

  // Acquisition on "downhole", solver on "doghouse", gateway on "office" (secured: each as
  // SERVICE@HOST of a PKI copy); 50 samples of kTool; the bridge's traffic to the domain's
  // ports captured throughout.
  Seen run_captured(bool secured, const std::string& label) {
    Seen seen;
    std::string pki;
    if (secured) {
      pki = path(label + "-pki");
      if (!copy_pki(pki)) return {0, 0, 0, 0, "cannot copy the PKI: " + SharedPki::error()};
      for (const char* name :
           {"mwd-acquisition@downhole", "mwd-solver@doghouse", "mwd-gateway@office"}) {
        const RunResult issued = run({on_path("bash"), pki_script(), "issue", pki, name});
        if (issued.status != 0) return {0, 0, 0, 0, "mwd-pki issue: " + issued.err};
      }
    }
    const auto with = [&](const std::string& identity, std::vector<std::string> args) {
      if (secured) {
        args.insert(args.begin(), {"--security-dir", pki, "--security-identity", identity});
      }
      return args;
    };
    // Every port of the bridge, in the bridge's own namespace: a unicast datagram between two
    // hosts crosses their two ports, never the bridge device itself.
    PacketCapture capture(domain_id_, "",
                          "/var/run/netns/mwdh-" + std::to_string(getpid()) + "-br");
    if (!capture.error().empty()) return {0, 0, 0, 0, capture.error()};
    LegacyLine line;
    write_file(label + ".yaml",
               noise_free_scenario("  - id: " + std::string(kTool) +
                                   "\n    program: [{inclination_deg: 30, azimuth_deg: 120, "
                                   "toolface_deg: 40, hold_s: 60}]\n"));
    write_file(label + "-gateway.yaml", "log_level: info\n");
    const std::string log = label + ".sqlite";
    auto& gateway = start_service(
        "office", label + "-gateway", "mwd-gateway",
        with("mwd-gateway@office", {"--config", path(label + "-gateway.yaml"), "--device",
                                    line.device(), "--tool-id", kTool, "--log-store", path(log)}));
    auto& solver = start_service(
        "doghouse", label + "-solver", "mwd-solver",
        with("mwd-solver@doghouse", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"}));
    auto& acquisition = start_service(
        "downhole", label + "-acquisition", "mwd-acquisition",
        with("mwd-acquisition@downhole",
             {"--scenario", path(label + ".yaml"), "--count", "50", "--wait-for-readers-s", "30"}));
    if (acquisition.wait_for_exit(90s) != std::optional<int>(0)) {
      return {0, 0, 0, 0, "acquisition failed: " + acquisition.err()};
    }
    (void)eventually([&] { return log_count(log) >= 50; }, 30s, 200ms);
    (void)gateway.stop();
    (void)solver.stop();
    capture.stop();
    seen.logged = log_count(log);
    seen.datagrams = capture.datagrams();
    seen.with_tool_id = capture.count(kTool);
    auto store = open_log(log);
    if (!store) return {0, 0, 0, 0, "cannot open " + log + "; gateway: " + gateway.err()};
    auto rows = store->query({});
    if (!rows.ok()) return {0, 0, 0, 0, "cannot read " + log + ": " + rows.status().message()};
    for (const auto& row : *rows) {
      for (double value : {row.attitude.inclination_deg, row.attitude.azimuth_magnetic_deg,
                           row.attitude.toolface_deg}) {
        if (distinctive(value)) seen.with_attitude_value += capture.count(bytes_of(value));
      }
    }
    if (seen.logged < 50) seen.error = "gateway: " + gateway.err() + "\nsolver: " + solver.err();
    return seen;
  }
  static constexpr const char* kTool = "tool-cleartext-9";
};

TEST_F(SecureHostsTest, the_secured_rig_over_hosts_shows_nothing_in_clear_on_the_bridge) {
  ASSERT_FALSE(SharedPki::dir().empty()) << SharedPki::error();
  ASSERT_TRUE(make_hosts({"downhole", "doghouse", "office"}));
  // GIVEN the plain rig over the three hosts: its tool id and attitude values cross the bridge
  const Seen plain = run_captured(false, "plain");
  ASSERT_TRUE(plain.error.empty()) << plain.error;
  ASSERT_EQ(plain.logged, 50u);
  EXPECT_GT(plain.with_tool_id, 0u);
  EXPECT_GT(plain.with_attitude_value, 0u);
  // WHEN the same rig runs secured, each service with its per-host identity
  const Seen secured = run_captured(true, "secured");
  ASSERT_TRUE(secured.error.empty()) << secured.error;
  // THEN it logs every solution, and nothing on the bridge holds the tool id or a logged value
  EXPECT_EQ(secured.logged, 50u);
  EXPECT_GT(secured.datagrams, 100u);  // the whole run's traffic, not discovery alone
  EXPECT_EQ(secured.with_tool_id, 0u) << "of " << secured.datagrams << " datagrams";
  EXPECT_EQ(secured.with_attitude_value, 0u) << "of " << secured.datagrams << " datagrams";
  std::cout << "captured on the bridge: plain " << plain.datagrams << " datagrams ("
            << plain.with_tool_id << " with the tool id), secured " << secured.datagrams << " ("
            << secured.with_tool_id << ")\n";
}

}  // namespace
}  // namespace mwd::test
