// The rig split over hosts, one test per discovery profile: mwd-acquisition on host a, mwd-solver
// on host b, mwd-gateway (the pty, the log store) on host c, each a network namespace with its
// own /dev/shm, so the services talk over UDP as on three machines. The far end is checked as in
// the single-host rig test: every solution once in the log store with the simulator's truth, and
// every frame on the pty one of the true attitudes.
#include <set>

#include "../integration/rig_truth.hpp"
#include "hosts_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kSamples = 200;  // 4 s at 50 Hz

// Seconds of the day of a log line's timestamp ("2026-12-17T07:23:32.318 info ..."), or -1.
double log_time_s(const std::string& line) {
  const auto t = line.find('T');
  if (t == std::string::npos || line.size() < t + 13) return -1;
  try {
    return std::stoi(line.substr(t + 1, 2)) * 3600.0 + std::stoi(line.substr(t + 4, 2)) * 60.0 +
           std::stod(line.substr(t + 7, 6));
  } catch (const std::exception&) {
    return -1;
  }
}

// From the acquisition's start to its first sample: how long its raw-sample writer took to
// find the solver's reader on the other host (--wait-for-readers-s holds the first sample).
double discovery_s(const std::string& acquisition_err) {
  std::istringstream lines(acquisition_err);
  std::string line;
  double first = -1;
  while (std::getline(lines, line)) {
    if (first < 0) first = log_time_s(line);
    if (line.find("acquiring") != std::string::npos) return log_time_s(line) - first;
  }
  return -1;
}

class HostsDiscoveryTest : public HostsRigTest {
 protected:
  // Gateway on c and solver on b (started by the caller or here), then the acquisition on a;
  // checks the log store and the pty.
  void run_rig_and_check(const std::function<void()>& before_acquisition = {}) {
    LegacyLine line;
    ASSERT_TRUE(line.ok());
    write_file("scenario.yaml", noise_free_scenario(kOneTool));
    auto& gateway = start_service(
        "c", "gateway", "mwd-gateway",
        {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
    auto& solver = start_service("b", "solver", "mwd-solver",
                                 {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
    if (before_acquisition) before_acquisition();
    // No sleep for discovery: the acquisition holds its first sample until the solver's reader
    // matched, and the gateway's history reader gets every solution the solver kept.
    auto& acquisition =
        start_service("a", "acquisition", "mwd-acquisition",
                      {"--scenario", path("scenario.yaml"), "--count", std::to_string(kSamples),
                       "--truth-csv", path("truth.csv"), "--wait-for-readers-s", "30"});
    ASSERT_EQ(acquisition.wait_for_exit(90s), 0) << acquisition.err() << solver.err();
    const double found = discovery_s(acquisition.err());
    std::cout << "discovery across hosts (acquisition to the solver's reader): " << found << " s\n";
    RecordProperty("discovery_s", std::to_string(found));
    ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= kSamples; }, 60s, 200ms))
        << "log holds " << log_count("log.sqlite") << "\n"
        << gateway.err() << solver.err();
    EXPECT_EQ(gateway.stop(), 0) << gateway.err();
    EXPECT_EQ(solver.stop(), 0) << solver.err();

    // THEN the log store on c holds every solution, once, with the true values
    const auto truth = read_truth(path("truth.csv"));
    ASSERT_EQ(truth.count("tool-1"), 1u);
    ASSERT_EQ(truth.at("tool-1").size(), kSamples);
    auto store = open_log("log.sqlite");
    ASSERT_TRUE(store);
    auto rows = store->query({});
    ASSERT_TRUE(rows.ok()) << rows.status().message();
    ASSERT_EQ(rows->size(), kSamples);
    std::set<std::uint64_t> sequences;
    for (const auto& row : *rows) {
      const auto& a = row.attitude;
      sequences.insert(a.sequence);
      ASSERT_EQ(truth.at("tool-1").count(a.sequence), 1u) << a.sequence;
      const Truth& t = truth.at("tool-1").at(a.sequence);
      EXPECT_NEAR(a.inclination_deg, t.inclination_deg, 2e-6) << a.sequence;
      EXPECT_LT(angle_error_deg(a.azimuth_magnetic_deg, t.azimuth_deg), 2e-6) << a.sequence;
      EXPECT_LT(angle_error_deg(a.toolface_deg, reported_toolface_deg(t)), 2e-6) << a.sequence;
      EXPECT_EQ(a.toolface_kind, t.inclination_deg < 2.0 ? 1 : 0) << a.sequence;
    }
    EXPECT_EQ(sequences.size(), kSamples);
    EXPECT_EQ(*sequences.begin(), truth.at("tool-1").begin()->first);

    // AND every frame at the far end of c's serial line is one of the true attitudes
    const auto frames = line.frames();
    EXPECT_GE(frames.size(), 20u);
    EXPECT_EQ(line.stats().bad_bytes, 0u);
    EXPECT_EQ(line.stats().rejected_frames, 0u);
    for (const auto& frame : frames) {
      EXPECT_TRUE(frame_matches_truth(frame, truth.at("tool-1")))
          << "frame " << frame.inclination_deg << " " << frame.azimuth_deg << " "
          << frame.toolface_deg << " matches no true attitude";
    }
  }

  // Writes deploy/fastdds/mwd-profile.sh's output for this site into the test's directory.
  std::string site_profile(const std::vector<std::string>& args) {
    std::vector<std::string> argv{std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd-profile.sh"};
    argv.insert(argv.end(), args.begin(), args.end());
    const ProcessResult made = run_process(argv);
    EXPECT_EQ(made.exit_code, 0) << made.err;
    write_file("site.xml", made.out);
    return path("site.xml");
  }
};

TEST_F(HostsDiscoveryTest, multicast_discovery_with_the_built_in_profile) {
  // GIVEN three hosts on one multicast-capable link and the services' built-in profiles
  // (shared memory and UDPv4, SIMPLE discovery by multicast: the default)
  ASSERT_TRUE(make_hosts({"a", "b", "c"}));
  // WHEN the rig runs split over them THEN the far end gets every true value
  run_rig_and_check();
}

TEST_F(HostsDiscoveryTest, two_redundant_discovery_servers_either_one_is_enough) {
  // GIVEN five hosts on a link that carries no multicast, Fast DDS discovery servers 0 and 1 on
  // hosts s0 and s1, and every service a CLIENT of both (the site profile)
  ASSERT_TRUE(make_hosts({"a", "b", "c", "s0", "s1"}, /*multicast=*/false));
  const std::string s0 = hosts().address("s0"), s1 = hosts().address("s1");
  qos_file_ = site_profile({"server", s0 + ":11811", s1 + ":11811"});
  auto& server0 = start_on("s0", "server0", discovery_server(0, s0));
  auto& server1 = start_on("s1", "server1", discovery_server(1, s1));
  ASSERT_TRUE(server0.wait_for_output("Server Addresses", 20s))
      << "fast-discovery-server (Debian fastdds-tools, deploy/install-deps.sh): " << server0.err();
  ASSERT_TRUE(server1.wait_for_output("Server Addresses", 20s)) << server1.err();
  // WHEN the first server stops before the acquisition starts, so the acquisition can only be
  // discovered through the second
  run_rig_and_check([&] { EXPECT_TRUE(server0.stop().has_value()); });
  // THEN (checked inside) the far end still gets every true value
  EXPECT_TRUE(server1.running());
}

TEST_F(HostsDiscoveryTest, unicast_initial_peers_on_a_link_without_multicast) {
  // GIVEN three hosts on a link that carries no multicast, each service's profile naming the
  // three hosts as its initial peers
  ASSERT_TRUE(make_hosts({"a", "b", "c"}, /*multicast=*/false));
  qos_file_ =
      site_profile({"peers", hosts().address("a"), hosts().address("b"), hosts().address("c")});
  // WHEN the rig runs split over them THEN the far end gets every true value
  run_rig_and_check();
}

TEST_F(HostsDiscoveryTest, rig_sh_starts_the_rig_over_hosts_from_one_hosts_file) {
  // GIVEN three hosts on a link without multicast and a hosts file placing a service on each,
  // the discovery servers on the acquisition's and the solver's hosts, reached by command prefix
  ASSERT_TRUE(make_hosts({"a", "b", "c"}, /*multicast=*/false));
  std::ostringstream file;
  for (const char* h : {"a", "b", "c"}) {
    file << "host " << h << "-pc " << hosts().address(h) << " exec";
    for (const auto& word : hosts().on(h, {})) file << " " << word;
    file << "\n";
  }
  file << "service acquisition a-pc\nservice solver b-pc\nservice gateway c-pc\n"
       << "discovery server a-pc:11811 b-pc:11811  # the two servers\ndomain " << domain_id_
       << "\n";
  write_file("rig.hosts", file.str());
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    program: [{inclination_deg: 20, azimuth_deg: 120, toolface_deg: 220, hold_s: 60}]
)"));
  // WHEN deploy/rig.sh runs the rig from it until 100 solutions are logged, then gets SIGTERM
  auto& rig = *processes_.emplace_back(std::make_unique<ChildProcess>(
      std::vector<std::string>{std::string(MWD_SOURCE_DIR) + "/deploy/rig.sh", "--hosts",
                               path("rig.hosts"), "--scenario", path("scenario.yaml"), "--work-dir",
                               path("rig"), "--bin-dir", MWD_BIN_DIR, "--csv"},
      path("rig.out"), path("rig.err")));
  EXPECT_TRUE(eventually([&] { return log_count("rig/mwd-log.sqlite") >= 100; }, 60s, 200ms))
      << rig.err();
  ASSERT_EQ(rig.stop(30s), 0) << rig.err();
  // THEN the monitor beside the gateway decoded the true attitude, frame after frame
  std::istringstream csv(rig.out());
  std::string row;
  std::getline(csv, row);
  EXPECT_EQ(row, "frame,t_received_ns,inc_deg,azi_deg,tf_deg");
  int frames = 0;
  while (std::getline(csv, row)) {
    ++frames;
    // frame,t_received_ns then the three angles, as the 0.1 deg frames carry them
    const auto angles = row.find(',', row.find(',') + 1);
    EXPECT_EQ(angles == std::string::npos ? row : row.substr(angles), ",20.0,120.0,220.0") << row;
  }
  EXPECT_GE(frames, 20) << rig.err();
  // AND the log store on the gateway's host holds the true attitude, each sequence once
  auto store = open_log("rig/mwd-log.sqlite");
  ASSERT_TRUE(store) << rig.err();
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  EXPECT_GE(rows->size(), 100u) << rig.err();
  std::set<std::uint64_t> sequences;
  for (const auto& r : *rows) {
    sequences.insert(r.attitude.sequence);
    EXPECT_EQ(r.attitude.tool_id, "tool-1");
    EXPECT_NEAR(r.attitude.inclination_deg, 20.0, 1e-6);
    EXPECT_LT(angle_error_deg(r.attitude.azimuth_magnetic_deg, 120.0), 1e-6);
    EXPECT_LT(angle_error_deg(r.attitude.toolface_deg, 220.0), 1e-6);
  }
  EXPECT_EQ(sequences.size(), rows->size());
  EXPECT_NE(rig.err().find("discovery: server"), std::string::npos) << rig.err();
}

TEST_F(HostsDiscoveryTest, a_link_without_multicast_stops_the_default_discovery) {
  // The control of the two tests above: their link really carries no multicast.
  // GIVEN two hosts on a link without multicast and the built-in (multicast) profiles
  ASSERT_TRUE(make_hosts({"a", "b"}, /*multicast=*/false));
  write_file("scenario.yaml", noise_free_scenario(kOneTool));
  auto& solver = start_service("b", "solver", "mwd-solver", {});
  // WHEN the acquisition waits 5 s for the solver's reader
  auto& acquisition = start_service(
      "a", "acquisition", "mwd-acquisition",
      {"--scenario", path("scenario.yaml"), "--count", "10", "--wait-for-readers-s", "5"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  // THEN it never finds it, and the solver never gets a sample
  EXPECT_NE(acquisition.err().find("0 of 1 reader(s) of the raw samples"), std::string::npos)
      << acquisition.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  EXPECT_NE(solver.err().find("0 samples received"), std::string::npos) << solver.err();
}

}  // namespace
}  // namespace mwd::test
