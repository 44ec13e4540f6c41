// WITS level 0 from the rig: mwd-gateway with its WITS output on a TCP port, fed by the real
// solver and acquisition; a client on loopback reads the records back with a decoder written
// here, and checks them against the simulated truth and the log store.
#include <cmath>
#include <regex>
#include <sstream>

#include "wits_client.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;
using Record = std::map<std::string, std::string>;
class RigWitsTest : public RigTest {};

TEST_F(RigWitsTest, gateway_sends_survey_live_toolface_and_heartbeat_records_over_tcp) {
  // GIVEN a noise-free tool that holds still twice (two survey stations), at 50 Hz
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 2}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 1, hold_s: 2}
)"));
  write_file("gateway.yaml",
             "wits: {well_id: RIG-1, live_interval_ms: 100, heartbeat_interval_ms: 1000}\n");
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--config", path("gateway.yaml"), "--device", line.device(), "--log-store",
                         path("log.sqlite"), "--wits-tcp-port", "0"});
  const int port = wits_port_of(gateway);
  ASSERT_GT(port, 0) << gateway.err();
  WitsClient client(port);
  ASSERT_TRUE(client.connected());
  auto& solver = start("solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  std::this_thread::sleep_for(1500ms);
  // WHEN the tool sends 250 samples (5 s)
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "250", "--wait-for-readers-s", "10"});
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 250; }, 30s, 200ms))
      << solver.err() << gateway.err();
  // THEN two survey records came, with the holds' attitudes
  std::vector<Record> surveys, live, heartbeats;
  ASSERT_TRUE(eventually(
      [&] {
        surveys.clear();
        for (const Record& r : client.records()) {
          if (r.count("0713")) surveys.push_back(r);
        }
        return surveys.size() >= 2;
      },
      20s, 100ms))
      << gateway.err() << solver.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  for (const Record& r : client.records()) {
    if (r.count("0101")) heartbeats.push_back(r);
    if (r.size() == 1 && (r.count("0717") || r.count("0716"))) live.push_back(r);
  }
  ASSERT_EQ(surveys.size(), 2u);
  EXPECT_EQ(surveys[0].at("0713"), "30.00");
  EXPECT_EQ(surveys[0].at("0715"), "89.40");
  EXPECT_EQ(surveys[0].at("0717"), "132.10");
  EXPECT_EQ(surveys[1].at("0713"), "45.00");
  EXPECT_EQ(surveys[1].at("0715"), "200.00");
  EXPECT_EQ(surveys[1].at("0717"), "10.00");
  EXPECT_EQ(surveys[0].count("0708"), 0u);  // no depth source: no measured depth sent
  // AND heartbeats with the well id, and live gravity toolface records of logged solutions
  ASSERT_GE(heartbeats.size(), 1u);
  EXPECT_EQ(heartbeats[0].at("0101"), "RIG-1");
  ASSERT_GE(live.size(), 5u);
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  for (const Record& r : live) {
    ASSERT_EQ(r.count("0717"), 1u);  // above 2 deg: gravity toolface
    const double tf = std::stod(r.at("0717"));
    bool logged = false;
    for (const auto& row : *rows) {
      logged = logged || std::abs(std::remainder(row.attitude.toolface_deg - tf, 360.0)) < 0.006;
    }
    EXPECT_TRUE(logged) << r.at("0717");
  }
}

}  // namespace
}  // namespace mwd::test
