// The solver's reference field from WMM through the rig: mwd-solver configured with WMM2025 at
// a NOAA test point's site solves real samples from the bus, the gateway logs them; every
// logged attitude's true azimuth is magnetic + the model's declination at its date and says
// wmm2025; samples dated outside the model are flagged, counted on the health topic, logged
// with no true azimuth. A model not valid today keeps the solver from starting.
#include <cmath>
#include <mutex>

#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kNsPerDay = 86'400'000'000'000LL;

class RigReferenceTest : public RigTest {
 protected:
  std::unique_ptr<transport::MessageBus> test_bus() {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id_;
    config.qos_file = loopback_qos();
    config.participant_name = "rig-reference-test";
    auto bus = transport::make_fastdds_bus(config);
    EXPECT_TRUE(bus.ok()) << bus.status().message();
    return bus.ok() ? std::move(bus).value() : nullptr;
  }
};

// WMM2025 at 80 N 0 E, the site of NOAA's first test point, at the start of a UTC day.
core::GeomagneticField wmm2025_at_site(std::int64_t t_ns) {
  auto model = common::builtin_geomagnetic_model("wmm2025");
  EXPECT_TRUE(model.ok());
  const std::int64_t day_start = (t_ns / kNsPerDay) * kNsPerDay;
  auto field = core::evaluate_geomagnetic_field(*model, {80.0, 0.0, 0.0},
                                                core::decimal_year_from_unix_ns(day_start));
  EXPECT_TRUE(field.ok()) << field.status().message();
  return field.ok() ? *field : core::GeomagneticField{};
}

transport::RawSampleMsg sample_in(core::SensorSimulator& sim, const std::string& tool,
                                  std::uint64_t sequence, std::int64_t t_ns) {
  const auto s = sim.sample({30.0, 89.4, 132.1});
  transport::RawSampleMsg msg;
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = t_ns;
  msg.alpha_x_deg = s.inclinometer.alpha_x_deg;
  msg.alpha_y_deg = s.inclinometer.alpha_y_deg;
  msg.mag_counts = {s.mag_counts.x(), s.mag_counts.y(), s.mag_counts.z()};
  msg.mag_counts_per_gauss = 1300.0;
  return msg;
}

TEST_F(RigReferenceTest, solver_takes_the_reference_from_wmm_and_the_log_store_says_so) {
  // GIVEN the gateway logging, and the solver with WMM2025 at 80 N 0 E, nothing typed
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  auto& solver = start("solver", "mwd-solver",
                       {"--ref-model", "wmm2025", "--ref-latitude-deg", "80", "--ref-longitude-deg",
                        "0", "--ref-height-m", "0", "--health-interval-ms", "200"});
  auto bus = test_bus();
  ASSERT_TRUE(bus);
  auto writer = std::move(bus->writer<transport::RawSampleMsg>()).value();
  std::mutex mutex;
  std::vector<transport::ServiceHealthMsg> health;
  auto health_sub =
      std::move(bus->subscribe<transport::ServiceHealthMsg>(
                    [&](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
                      const std::lock_guard<std::mutex> lock(mutex);
                      if (m.service == "mwd-solver") health.push_back(m);
                    }))
          .value();
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return !health.empty();
      },
      20s))
      << solver.err();
  std::this_thread::sleep_for(1s);  // the gateway's discovery of the solver, as the rig tests
  // WHEN tool-1 sends 20 samples dated now, in the model's own field at the site, and tool-2
  // sends 5 dated 2031-01-02 (after WMM2025's window)
  const std::int64_t now_ns = runtime::wall_clock_ns();
  const core::GeomagneticField field = wmm2025_at_site(now_ns);
  core::SensorSimulator sim({field.total_nT, field.inclination_deg, 1.0}, {});
  for (std::uint64_t seq = 0; seq < 20; ++seq) {
    ASSERT_TRUE(writer->write(sample_in(sim, "tool-1", seq, now_ns + seq * 20'000'000LL)).ok());
    std::this_thread::sleep_for(20ms);
  }
  const std::int64_t t_2031 = 22'281 * kNsPerDay;  // 2031-01-02
  for (std::uint64_t seq = 0; seq < 5; ++seq) {
    ASSERT_TRUE(writer->write(sample_in(sim, "tool-2", seq, t_2031 + seq * 20'000'000LL)).ok());
  }
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 25; }, 20s, 200ms))
      << gateway.err() << solver.err();
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return !health.empty() && health.back().samples_received >= 25;
      },
      20s));
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();

  // THEN every logged attitude of tool-1 has true = magnetic + the model's declination at its
  // date, passes the field and dip checks against the model's values, and says wmm2025
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  log_store::LogStore::Query query;
  query.tool_id = "tool-1";
  auto rows = store->query(query);
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), 20u);
  for (const auto& row : *rows) {
    const auto& a = row.attitude;
    const core::GeomagneticField day = wmm2025_at_site(a.t_sample_ns);
    EXPECT_NEAR(a.azimuth_magnetic_deg, 89.4, 1e-6);
    EXPECT_NEAR(std::remainder(a.azimuth_true_deg - a.azimuth_magnetic_deg, 360.0),
                day.declination_deg, 1e-9);
    EXPECT_EQ(a.qc, core::kQcOk) << core::qc_to_string(a.qc);
    EXPECT_NEAR(a.total_field_nT, field.total_nT, 1e-6);
    EXPECT_EQ(a.reference_source, "wmm2025");
  }
  // AND tool-2's are flagged, have no true or grid azimuth, and say none
  query.tool_id = "tool-2";
  rows = store->query(query);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 5u);
  for (const auto& row : *rows) {
    EXPECT_NE(row.attitude.qc & core::kQcReferenceUnavailable, 0u);
    EXPECT_TRUE(std::isnan(row.attitude.azimuth_true_deg));
    EXPECT_TRUE(std::isnan(row.attitude.azimuth_grid_deg));
    EXPECT_NEAR(row.attitude.azimuth_magnetic_deg, 89.4, 1e-6);
    EXPECT_EQ(row.attitude.reference_source, "none");
  }
  // AND the solver's health says the reference in use and counted the 5
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string& detail = health.back().detail;
  EXPECT_NE(detail.find("reference=wmm2025@80.0000,0.0000,0m:F,I,D"), std::string::npos) << detail;
  EXPECT_NE(detail.find("reference_unavailable=5"), std::string::npos) << detail;
  // (one evaluation per tool and UTC day: tool-1's samples span under a second)
  const std::int64_t last_ns = now_ns + 19 * 20'000'000LL;
  const int days = 1 + static_cast<int>(last_ns / kNsPerDay != now_ns / kNsPerDay) + 1;
  EXPECT_NE(detail.find("reference_evaluations=" + std::to_string(days)), std::string::npos)
      << detail;
}

TEST_F(RigReferenceTest, solver_refuses_to_start_with_a_model_not_valid_today) {
  // GIVEN WMM2020 (2020.0 to 2025.0), past its window on any date this build runs
  const auto result =
      run_process({bin("mwd-solver"), "--domain-id", std::to_string(domain_id_), "--ref-model",
                   "wmm2020", "--ref-latitude-deg", "80", "--ref-longitude-deg", "0"});
  // THEN it does not start: bad usage, the window named
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("2020.00 to 2025.00"), std::string::npos) << result.err;
  // AND a model without its site is refused by name
  const auto no_site = run_process({bin("mwd-solver"), "--ref-model", "wmm2025"});
  EXPECT_EQ(no_site.exit_code, 2);
  EXPECT_NE(no_site.err.find("latitude_deg"), std::string::npos) << no_site.err;
}

}  // namespace
}  // namespace mwd::test
