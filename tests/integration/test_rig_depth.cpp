// Survey depth through the rig: mwd-rig-depth holds the bit depth entered by hand, the solver
// gives each survey station the depth of its sensor (bit depth less its offset), the gateway
// logs the stations with their depth and sends WITS record 7 with the position the trajectory
// gives; the depths change between the two stations as when the driller drills a stand.
#include <cmath>

#include "wits_client.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;
constexpr double kPi = 3.14159265358979323846;

// One minimum-curvature interval, written here from its textbook form (independent of the
// core library): inclination and azimuth in degrees; returns dTVD, dN, dE and dogleg in deg.
struct Interval {
  double tvd, north, east, dogleg_deg;
};
Interval min_curvature(double md1, double i1, double a1, double md2, double i2, double a2) {
  const double r = kPi / 180.0;
  const double beta = std::acos(std::cos(i1 * r) * std::cos(i2 * r) +
                                std::sin(i1 * r) * std::sin(i2 * r) * std::cos((a2 - a1) * r));
  const double rf = beta > 1e-9 ? 2.0 / beta * std::tan(beta / 2.0) : 1.0;
  const double half = (md2 - md1) / 2.0 * rf;
  return {half * (std::cos(i1 * r) + std::cos(i2 * r)),
          half * (std::sin(i1 * r) * std::cos(a1 * r) + std::sin(i2 * r) * std::cos(a2 * r)),
          half * (std::sin(i1 * r) * std::sin(a1 * r) + std::sin(i2 * r) * std::sin(a2 * r)),
          beta / r};
}

class RigDepthTest : public RigTest {
 protected:
  std::vector<log_store::StoredSurveyStation> stations() const {
    if (!std::filesystem::exists(path("log.sqlite"))) return {};
    auto store = open_log("log.sqlite");
    if (!store) return {};
    auto rows = store->query_survey_stations({});
    return rows.ok() ? rows.value() : std::vector<log_store::StoredSurveyStation>{};
  }
};

TEST_F(RigDepthTest, stations_get_the_sensor_depth_and_wits_sends_their_position) {
  // GIVEN a tool still at 30 deg, then built to 40 deg, still again; sensor 15 m behind the bit
  write_file("scenario.yaml", noise_free_scenario(R"(  - id: tool-1
    at_end: hold
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 3}
      - {inclination_deg: 40, azimuth_deg: 95, toolface_deg: 132.1, ramp_s: 3, hold_s: 3}
)"));
  write_file("solver.yaml", "survey: {sensor_offset_m: 15}\n");
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& depth1 = start("depth1", "mwd-rig-depth", {"--set", "1000"});
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--log-store", path("log.sqlite"), "--wits-tcp-port", "0"});
  const int port = wits_port_of(gateway);
  ASSERT_GT(port, 0) << gateway.err();
  WitsClient client(port);
  ASSERT_TRUE(client.connected());
  auto& solver =
      start("solver", "mwd-solver",
            {"--config", path("solver.yaml"), "--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  std::this_thread::sleep_for(1500ms);
  // WHEN the tool sends 9 s of samples, and the bit drills 12.5 m after the first survey
  auto& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--scenario", path("scenario.yaml"), "--count", "450", "--wait-for-readers-s", "10"});
  ASSERT_TRUE(eventually([&] { return stations().size() >= 1; }, 20s, 50ms))
      << solver.err() << gateway.err();
  EXPECT_EQ(depth1.stop(), 0) << depth1.err();
  auto& depth2 = start("depth2", "mwd-rig-depth", {"--set", "1012.5"});
  ASSERT_EQ(acquisition.wait_for_exit(30s), 0) << acquisition.err();
  ASSERT_TRUE(eventually([&] { return stations().size() >= 2; }, 20s, 100ms))
      << solver.err() << gateway.err();

  // THEN the log store holds both stations with the sensor's depth, from the rig
  const auto rows = stations();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].station.measured_depth_m, 985.0, 1e-9);
  EXPECT_NEAR(rows[1].station.measured_depth_m, 997.5, 1e-9);
  EXPECT_EQ(rows[0].depth_source, "rig");
  // (the end of a ramp is slow enough to pass as still: the window may hold its last samples)
  EXPECT_NEAR(rows[0].station.attitude.inclination_deg, 30.0, 0.01);
  EXPECT_NEAR(rows[1].station.attitude.inclination_deg, 40.0, 0.01);

  // AND WITS record 7 carries depth and the position from the wellhead by minimum curvature
  std::vector<Record> surveys;
  ASSERT_TRUE(eventually(
      [&] {
        surveys.clear();
        for (const Record& r : client.records()) {
          if (r.count("0713")) surveys.push_back(r);
        }
        return surveys.size() >= 2;
      },
      20s, 100ms))
      << gateway.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(depth2.stop(), 0);
  // The expected positions from the logged stations' own attitudes.
  const auto& a1 = rows[0].station.attitude;
  const auto& a2 = rows[1].station.attitude;
  const Interval first = min_curvature(0, 0, 0, 985.0, a1.inclination_deg, a1.azimuth_true_deg);
  const Interval second = min_curvature(985.0, a1.inclination_deg, a1.azimuth_true_deg, 997.5,
                                        a2.inclination_deg, a2.azimuth_true_deg);
  ASSERT_EQ(surveys.size(), 2u);
  EXPECT_EQ(surveys[0].at("0708"), "985.00");
  EXPECT_NEAR(std::stod(surveys[0].at("0709")), first.tvd, 0.006);
  EXPECT_NEAR(std::stod(surveys[0].at("0718")), first.north, 0.006);
  EXPECT_NEAR(std::stod(surveys[0].at("0719")), first.east, 0.006);
  EXPECT_NEAR(std::stod(surveys[0].at("0720")), first.dogleg_deg / 985.0 * 30.0, 0.006);
  EXPECT_EQ(surveys[1].at("0708"), "997.50");
  EXPECT_NEAR(std::stod(surveys[1].at("0709")), first.tvd + second.tvd, 0.006);
  EXPECT_NEAR(std::stod(surveys[1].at("0718")), first.north + second.north, 0.006);
  EXPECT_NEAR(std::stod(surveys[1].at("0719")), first.east + second.east, 0.006);
  EXPECT_NEAR(std::stod(surveys[1].at("0720")), second.dogleg_deg / 12.5 * 30.0, 0.006);
}

}  // namespace
}  // namespace mwd::test
