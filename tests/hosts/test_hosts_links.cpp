// A host's cable cut for a short while and healed, with the rig split over three hosts
// (acquisition on a, solver on b, gateway on c; the built-in profiles, multicast discovery):
// a cut shorter than the kept histories loses nothing and duplicates nothing in the log store.
#include <set>

#include "../integration/rig_truth.hpp"
#include "hosts_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kSamples = 500;  // 10 s at 50 Hz

class HostsLinkCutTest : public HostsRigTest {
 protected:
  void cut_for_one_second_and_check(const std::string& cut_host);
};

void HostsLinkCutTest::cut_for_one_second_and_check(const std::string& cut_host) {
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

TEST_F(HostsLinkCutTest, a_one_second_cut_of_the_acquisition_loses_and_duplicates_nothing) {
  cut_for_one_second_and_check("a");  // the raw samples' writer to the solver
}

TEST_F(HostsLinkCutTest, a_one_second_cut_of_the_gateway_loses_and_duplicates_nothing) {
  cut_for_one_second_and_check("c");  // the attitudes' reader, from the solver
}

}  // namespace
}  // namespace mwd::test
