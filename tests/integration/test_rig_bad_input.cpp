// Bad input at each boundary of the rig: configs, devices, samples, tool ids.
#include <cmath>
#include <mutex>

#include "mwd/core/qc_flags.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class RigBadInputTest : public RigTest {
 protected:
  std::unique_ptr<transport::MessageBus> test_bus() {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id_;
    config.qos_file = loopback_qos();
    config.participant_name = "rig-test";
    auto bus = transport::make_fastdds_bus(config);
    EXPECT_TRUE(bus.ok()) << bus.status().message();
    return bus.ok() ? std::move(bus).value() : nullptr;
  }
};

transport::RawSampleMsg good_sample(const std::string& tool, std::uint64_t sequence) {
  static core::SensorSimulator sim({}, {});
  const auto s = sim.sample({30.0, 89.4, 132.1});
  transport::RawSampleMsg msg;
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence) * 20'000'000;
  msg.alpha_x_deg = s.inclinometer.alpha_x_deg;
  msg.alpha_y_deg = s.inclinometer.alpha_y_deg;
  msg.mag_counts = {s.mag_counts.x(), s.mag_counts.y(), s.mag_counts.z()};
  return msg;
}

TEST_F(RigBadInputTest, every_service_refuses_a_malformed_config_with_a_message) {
  write_file("broken.yaml", "solver: [unclosed\n");
  write_file("typo.yaml", "log_levle: info\n");
  for (const std::string exe : {"mwd-acquisition", "mwd-solver", "mwd-gateway"}) {
    for (const std::string file : {"broken.yaml", "typo.yaml"}) {
      const auto result = run_process({bin(exe), "--config", path(file)});
      EXPECT_NE(result.exit_code, 0) << exe << " " << file;
      EXPECT_NE(result.exit_code, -1) << exe << " crashed on " << file;
      EXPECT_NE(result.err.find(file), std::string::npos)
          << exe << " does not name " << file << ": " << result.err;
    }
  }
}

TEST_F(RigBadInputTest, gateway_refuses_a_serial_device_that_does_not_exist) {
  const auto result = run_process({bin("mwd-gateway"), "--device", "/dev/ttyMWD-missing",
                                   "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("/dev/ttyMWD-missing"), std::string::npos) << result.err;
}

TEST_F(RigBadInputTest, nan_and_saturated_samples_are_logged_flagged_and_never_framed) {
  // GIVEN the solver and the gateway on a pty, and a test publisher on the same domain
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--device", line.device(), "--tool-id", "tool-1", "--log-store",
                         path("log.sqlite"), "--min-interval-ms", "1"});
  auto& solver = start("solver", "mwd-solver", {"--health-interval-ms", "200"});
  auto bus = test_bus();
  ASSERT_TRUE(bus);
  auto writer = std::move(bus->raw_sample_writer()).value();
  std::mutex mutex;
  std::vector<transport::ServiceHealthMsg> health;
  auto health_sub = std::move(bus->subscribe_health([&](const transport::ServiceHealthMsg& m,
                                                        const transport::ReceiveInfo&) {
                      const std::lock_guard<std::mutex> lock(mutex);
                      if (m.service == "mwd-solver") health.push_back(m);
                    })).value();
  std::this_thread::sleep_for(2s);
  // WHEN good samples alternate with NaN and saturated ones, each held apart in time so that
  // every good one is framed
  for (std::uint64_t seq = 0; seq < 30; ++seq) {
    transport::RawSampleMsg msg = good_sample("tool-1", seq);
    if (seq % 3 == 1) msg.alpha_y_deg = std::nan("");
    if (seq % 3 == 2) {
      msg.mag_counts[1] = core::kHmc5843OverflowCount;
      msg.magnetometer_status = core::kMagnetometerOverflow;
    }
    ASSERT_TRUE(writer->write(msg).ok());
    std::this_thread::sleep_for(30ms);
  }
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 30; }, 20s, 200ms))
      << gateway.err() << solver.err();
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return !health.empty() && health.back().samples_received >= 30;
      },
      10s));
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(solver.stop(), 0);

  // THEN the solver counted 20 rejected samples
  {
    const std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(health.back().samples_rejected, 20u);
  }
  // AND the log holds all 30, the bad ones flagged with their angles undefined
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 30u);
  for (const auto& row : *rows) {
    const auto& a = row.attitude;
    if (a.sequence % 3 == 1) {
      EXPECT_NE(a.qc & core::kQcNonFinite, 0u);
      EXPECT_TRUE(std::isnan(a.inclination_deg));
    } else if (a.sequence % 3 == 2) {
      EXPECT_NE(a.qc & core::kQcMagnetometerSaturated, 0u);
      EXPECT_TRUE(std::isnan(a.azimuth_magnetic_deg));
    } else {
      EXPECT_NEAR(a.inclination_deg, 30.0, 1e-6);
    }
  }
  // AND only good values reached the line
  const auto frames = line.frames();
  EXPECT_GE(frames.size(), 5u);
  for (const auto& frame : frames) {
    EXPECT_NEAR(frame.inclination_deg, 30.0, 0.0501);
    EXPECT_NEAR(frame.azimuth_deg, 89.4, 0.0501);
    EXPECT_NEAR(frame.toolface_deg, 132.1, 0.0501);
  }
}

TEST_F(RigBadInputTest, solver_counts_and_drops_an_unknown_tool) {
  // GIVEN a solver that serves tool-1 only
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway =
      start("gateway", "mwd-gateway",
            {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  auto& solver = start("solver", "mwd-solver", {"--tool", "tool-1", "--health-interval-ms", "200"});
  auto bus = test_bus();
  ASSERT_TRUE(bus);
  auto writer = std::move(bus->raw_sample_writer()).value();
  std::mutex mutex;
  std::optional<transport::ServiceHealthMsg> last;
  auto health_sub = std::move(bus->subscribe_health([&](const transport::ServiceHealthMsg& m,
                                                        const transport::ReceiveInfo&) {
                      const std::lock_guard<std::mutex> lock(mutex);
                      if (m.service == "mwd-solver") last = m;
                    })).value();
  std::this_thread::sleep_for(2s);
  // WHEN tool-1 and an unknown tool publish 10 samples each
  for (std::uint64_t seq = 0; seq < 10; ++seq) {
    ASSERT_TRUE(writer->write(good_sample("tool-1", seq)).ok());
    ASSERT_TRUE(writer->write(good_sample("stranger", seq)).ok());
  }
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return last && last->samples_received >= 20;
      },
      15s));
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 10; }, 15s, 200ms));
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(solver.stop(), 0);
  // THEN only tool-1 was solved and logged; the stranger's samples are counted
  {
    const std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(last->unknown_tools, 10u);
    EXPECT_EQ(last->solutions_published, 10u);
  }
  EXPECT_EQ(log_count("log.sqlite", "stranger"), 0u);
  EXPECT_EQ(log_count("log.sqlite", "tool-1"), 10u);
  EXPECT_NE(solver.err().find("stranger"), std::string::npos);
}

}  // namespace
}  // namespace mwd::test
