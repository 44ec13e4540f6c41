// A host's link cut for a short while and healed, or limited to 1 Mbit/s, with the rig split over
// three hosts (acquisition on a, solver on b, gateway on c; the built-in profiles, multicast
// discovery): a cut shorter than the kept histories loses nothing and duplicates nothing in the log
// store.
#include <map>
#include <set>

#include "../integration/rig_truth.hpp"
#include "hosts_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kSamples = 500;  // 10 s at 50 Hz

class HostsLinkTest : public HostsRigTest {
 protected:
  void cut_for_one_second_and_check(const std::string& cut_host);
};

void HostsLinkTest::cut_for_one_second_and_check(const std::string& cut_host) {
  // GIVEN the rig over three hosts, the acquisition publishing 500 samples at 50 Hz
  ASSERT_TRUE(make_hosts({"a", "b", "c"}));
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    at_end: loop
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 1}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 2, hold_s: 1}
)"));
  auto& gateway = start_service(
      "c", "gateway", "mwd-gateway",
      {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  auto& solver = start_service("b", "solver", "mwd-solver",
                               {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  auto& acquisition =
      start_service("a", "acquisition", "mwd-acquisition",
                    {"--scenario", path("scenario.yaml"), "--count", std::to_string(kSamples),
                     "--truth-csv", path("truth.csv"), "--wait-for-readers-s", "30"});
  // WHEN, once 100 solutions are logged, the host's cable is cut for 1 s and healed
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 100; }, 60s, 50ms))
      << acquisition.err() << solver.err() << gateway.err();
  ASSERT_TRUE(hosts().set_link(cut_host, false));
  const auto logged_at_cut = log_count("log.sqlite");
  std::this_thread::sleep_for(1s);  // the fault's length, not a synchronisation
  const auto logged_at_heal = log_count("log.sqlite");
  ASSERT_TRUE(hosts().set_link(cut_host, true));
  ASSERT_EQ(acquisition.wait_for_exit(90s), 0) << acquisition.err();
  // THEN every solution reaches the log store, once, with its true values
  EXPECT_TRUE(eventually([&] { return log_count("log.sqlite") >= kSamples; }, 60s, 200ms))
      << "log holds " << log_count("log.sqlite") << "\n"
      << solver.err() << gateway.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  std::cout << "cut of " << cut_host << ": " << logged_at_cut << " logged at the cut, "
            << logged_at_heal << " at the heal\n";
  EXPECT_LT(logged_at_heal, kSamples) << "the cut came after the last sample: it proves nothing";

  const auto truth = read_truth(path("truth.csv"));
  ASSERT_EQ(truth.count("tool-1"), 1u);
  ASSERT_EQ(truth.at("tool-1").size(), kSamples);
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  EXPECT_EQ(rows->size(), kSamples);
  std::set<std::uint64_t> sequences;
  for (const auto& row : *rows) {
    const auto& a = row.attitude;
    EXPECT_TRUE(sequences.insert(a.sequence).second) << "sequence " << a.sequence << " twice";
    ASSERT_EQ(truth.at("tool-1").count(a.sequence), 1u) << a.sequence;
    const Truth& t = truth.at("tool-1").at(a.sequence);
    EXPECT_NEAR(a.inclination_deg, t.inclination_deg, 2e-6) << a.sequence;
    EXPECT_LT(angle_error_deg(a.azimuth_magnetic_deg, t.azimuth_deg), 2e-6) << a.sequence;
  }
  EXPECT_EQ(sequences.size(), kSamples);
  for (const auto& frame : line.frames()) {
    EXPECT_TRUE(frame_matches_truth(frame, truth.at("tool-1")))
        << "frame " << frame.inclination_deg << " " << frame.azimuth_deg << " "
        << frame.toolface_deg << " matches no true attitude";
  }
}

TEST_F(HostsLinkTest, a_one_second_cut_of_the_acquisition_loses_and_duplicates_nothing) {
  cut_for_one_second_and_check("a");  // the raw samples' writer to the solver
}

TEST_F(HostsLinkTest, a_one_second_cut_of_the_gateway_loses_and_duplicates_nothing) {
  cut_for_one_second_and_check("c");  // the attitudes' reader, from the solver
}

TEST_F(HostsLinkTest, three_tools_through_a_one_megabit_link_lose_nothing) {
  // GIVEN the solver's host on a 1 Mbit/s link (both ways), three tools at 50 Hz
  ASSERT_TRUE(make_hosts({"a", "b", "c"}));
  ASSERT_TRUE(hosts().shape("b", "1mbit"));
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    program: [{inclination_deg: 10, azimuth_deg: 10, toolface_deg: 10, hold_s: 60}]
  - id: tool-2
    program: [{inclination_deg: 20, azimuth_deg: 120, toolface_deg: 220, hold_s: 60}]
  - id: tool-3
    program: [{inclination_deg: 60, azimuth_deg: 250, toolface_deg: 330, hold_s: 60}]
)"));
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start_service(
      "c", "gateway", "mwd-gateway",
      {"--device", line.device(), "--tool-id", "tool-2", "--log-store", path("log.sqlite")});
  auto& solver = start_service("b", "solver", "mwd-solver", {});
  // WHEN 200 samples of each are published
  auto& acquisition = start_service(
      "a", "acquisition", "mwd-acquisition",
      {"--scenario", path("scenario.yaml"), "--count", "200", "--wait-for-readers-s", "30"});
  ASSERT_EQ(acquisition.wait_for_exit(90s), 0) << acquisition.err();
  EXPECT_TRUE(eventually([&] { return log_count("log.sqlite") >= 600; }, 60s, 200ms))
      << "log holds " << log_count("log.sqlite") << "\n"
      << solver.err() << gateway.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  // THEN each tool has its 200 solutions, once each, with its own attitude
  const std::map<std::string, double> inclination{{"tool-1", 10}, {"tool-2", 20}, {"tool-3", 60}};
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  for (const auto& [tool, inc] : inclination) {
    log_store::LogStore::Query query;
    query.tool_id = tool;
    auto rows = store->query(query);
    ASSERT_TRUE(rows.ok());
    EXPECT_EQ(rows->size(), 200u) << tool;
    std::set<std::uint64_t> sequences;
    for (const auto& row : *rows) {
      sequences.insert(row.attitude.sequence);
      EXPECT_NEAR(row.attitude.inclination_deg, inc, 1e-6) << tool;
    }
    EXPECT_EQ(sequences.size(), 200u) << tool;
  }
  for (const auto& frame : line.frames()) {
    EXPECT_NEAR(frame.inclination_deg, 20.0, 0.0501);
    EXPECT_NEAR(frame.azimuth_deg, 120.0, 0.0501);
  }
}

}  // namespace
}  // namespace mwd::test
