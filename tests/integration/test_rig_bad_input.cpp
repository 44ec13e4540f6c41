// Bad input at each boundary of the rig: configs, devices, samples, tool ids.
#include <cmath>
#include <mutex>
#include <regex>
#include <sstream>

#include "mwd/acquisition/simulator_source.hpp"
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

// Every line of a service's log in the one format: time, level, [service], message.
void expect_every_line_in_the_log_format(const std::string& log, const std::string& service) {
  const std::regex format(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3} )"
                          R"((trace|debug|info|warning|error|critical) \[)" +
                          service + R"(\] .*$)");
  std::istringstream lines(log);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_TRUE(std::regex_match(line, format)) << service << " line " << count << ": " << line;
  }
  EXPECT_GT(count, 0) << service << " wrote no log";
}

transport::RawSampleMsg good_sample(const std::string& tool, std::uint64_t sequence) {
  static core::SensorSimulator sim({}, {});
  const auto s = sim.sample({30.0, 89.4, 132.1});
  transport::RawSampleMsg msg = acquisition::to_raw_sample(s, {}, messages::kUndefined);
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence) * 20'000'000;
  return msg;
}

TEST_F(RigBadInputTest, every_service_refuses_a_malformed_config_with_a_message) {
  write_file("broken.yaml", "solver: [unclosed\n");
  write_file("typo.yaml", "log_levle: info\n");
  for (const std::string exe : {"mwd-acquisition", "mwd-solver", "mwd-gateway"}) {
    for (const std::string file : {"broken.yaml", "typo.yaml"}) {
      const auto result = run_process({bin(exe), "--config", path(file)});
      EXPECT_EQ(result.exit_code, 2) << exe << " " << file;  // bad usage: the config file
      EXPECT_NE(result.err.find(file), std::string::npos)
          << exe << " does not name " << file << ": " << result.err;
    }
  }
}

TEST_F(RigBadInputTest, gateway_refuses_a_serial_device_that_does_not_exist) {
  const auto result = run_process({bin("mwd-gateway"), "--device", "/dev/ttyMWD-missing",
                                   "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  EXPECT_EQ(result.exit_code, 3);  // a device that could not be opened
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
  auto writer = std::move(bus->writer<transport::RawSampleMsg>()).value();
  std::mutex mutex;
  std::optional<transport::ServiceHealthMsg> last;
  auto health_sub =
      std::move(bus->subscribe<transport::ServiceHealthMsg>(
                    [&](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
                      const std::lock_guard<std::mutex> lock(mutex);
                      if (m.service == "mwd-solver") last = m;
                    }))
          .value();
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

TEST_F(RigBadInputTest, fast_dds_errors_reach_the_service_log_in_its_format) {
  // GIVEN a profiles file Fast DDS cannot parse
  write_file("broken.xml", "<?xml version=\"1.0\"?>\n<profiles><participant profile_name=\"x\">\n");
  // WHEN the solver starts with it
  const auto result = run_process({bin("mwd-solver"), "--qos-file", path("broken.xml")});
  // THEN it is a usage error, and Fast DDS's own lines are in the solver's log format
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("error [mwd-solver] fastdds XMLPARSER: "), std::string::npos)
      << result.err;
  expect_every_line_in_the_log_format(result.err, "mwd-solver");
}

TEST_F(RigBadInputTest, a_hostile_tool_id_is_refused_counted_and_cannot_forge_a_log_line) {
  // GIVEN the solver and the gateway, and a publisher on their domain (this process)
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--device", line.device(), "--tool-id", "tool-1", "--log-store",
                         path("log.sqlite"), "--health-interval-ms", "200"});
  auto& solver = start("solver", "mwd-solver", {"--health-interval-ms", "200"});
  auto bus = test_bus();
  ASSERT_TRUE(bus);
  auto samples = std::move(bus->writer<transport::RawSampleMsg>()).value();
  auto attitudes = std::move(bus->writer<transport::AttitudeMsg>()).value();
  std::mutex mutex;
  std::map<std::string, transport::ServiceHealthMsg> health;
  auto health_sub =
      std::move(bus->subscribe<transport::ServiceHealthMsg>(
                    [&](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
                      const std::lock_guard<std::mutex> lock(mutex);
                      health[m.service] = m;
                    }))
          .value();
  std::this_thread::sleep_for(2s);
  // WHEN it sends samples whose tool ids forge a log line, are empty, too long or drive the
  // terminal, then good ones; and an attitude whose tool id forges a line straight to the
  // gateway
  // 56 bytes: refused for the line break, not for its length.
  const std::string forged = "tool-1\n2026-12-17T00:00:00.000 error [mwd-solver] FORGED";
  const std::vector<std::string> hostile{forged, "", std::string(65, 'x'), "tool\x1b[2J"};
  for (std::uint64_t seq = 0; seq < hostile.size(); ++seq) {
    ASSERT_TRUE(samples->write(good_sample(hostile[seq], seq)).ok());
  }
  for (std::uint64_t seq = 0; seq < 5; ++seq) {
    ASSERT_TRUE(samples->write(good_sample("tool-1", seq)).ok());
    std::this_thread::sleep_for(20ms);
  }
  transport::AttitudeMsg bad_attitude;
  bad_attitude.tool_id = "tool-2\n2026-12-17T00:00:00.000 info [mwd-gateway] FORGED";
  bad_attitude.model = "exact";
  ASSERT_TRUE(attitudes->write(bad_attitude).ok());
  // THEN both count the refusals on the health topic
  const auto detail_has = [&](const std::string& service, const std::string& text) {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = health.find(service);
    return it != health.end() && it->second.detail.find(text) != std::string::npos;
  };
  EXPECT_TRUE(eventually([&] { return detail_has("mwd-solver", "invalid_tool_ids=4"); }, 20s))
      << solver.err();
  EXPECT_TRUE(eventually([&] { return detail_has("mwd-gateway", "invalid_tool_ids=1"); }, 20s))
      << gateway.err();
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 5; }, 20s)) << gateway.err();
  EXPECT_EQ(gateway.stop(), 0);
  EXPECT_EQ(solver.stop(), 0);
  // AND their logs name each refusal escaped, and every line has the one format: no line was
  // forged
  const std::string solver_log = solver.err();
  const std::string gateway_log = gateway.err();
  EXPECT_NE(solver_log.find("a raw sample refused: tool id with a byte that is not printable "
                            "ASCII: 'tool-1\\n2026-12-17T00:00:00.000 error [mwd-solver] FORGED"),
            std::string::npos)
      << solver_log;
  EXPECT_NE(solver_log.find("a raw sample refused: empty tool id"), std::string::npos);
  EXPECT_NE(solver_log.find("tool id of 65 bytes (at most 64)"), std::string::npos);
  EXPECT_NE(solver_log.find("'tool\\x1B[2J'"), std::string::npos);
  EXPECT_NE(gateway_log.find("an attitude refused, not logged: tool id with a byte that is not "
                             "printable ASCII: 'tool-2\\n2026"),
            std::string::npos)
      << gateway_log;
  expect_every_line_in_the_log_format(solver_log, "mwd-solver");
  expect_every_line_in_the_log_format(gateway_log, "mwd-gateway");
  // AND the log store holds the good tool's attitudes only
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->size(), 5u);
  for (const auto& row : *rows) EXPECT_EQ(row.attitude.tool_id, "tool-1");
}

}  // namespace
}  // namespace mwd::test
