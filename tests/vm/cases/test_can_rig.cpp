// The rig over the guest's real CAN stack (vcan0): a candump log replayed with canplayer, and the
// whole rig with the values checked against the simulator's truth. Runs inside the VM.

#include <gtest/gtest.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "can_bridge_fixture.hpp"
#include "mwd/can/can_output_bus.hpp"
#include "mwd/can/sample_conversion.hpp"
#include "mwd/can/socketcan_port.hpp"
#include "mwd/common/csv.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "vm_support.hpp"

namespace mwd::vm {
namespace {

using namespace bridge_test;  // NOLINT(google-build-using-namespace): the fixture
using namespace std::chrono_literals;

// The candump log of a tool's traffic, replayed with canplayer into a fresh bridge, gives the
// samples the live bridge gave.
TEST_F(CanBridgeVmTest, a_candump_log_replayed_with_canplayer_gives_the_same_samples) {
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  // candump -L writes the log format of candump -l (to stdout, so the test names the file).
  processes_.push_back(std::make_unique<ChildProcess>(
      std::vector<std::string>{can_util("candump"), "-L", kInterface}, path("candump.log"),
      path("candump.err")));
  ASSERT_TRUE(eventually([] { return kernel_can_receivers(kInterface) >= 1; }, 10s, 20ms));
  start_bridge();
  ASSERT_TRUE(wait_for_path(listener));
  ChildProcess& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--output", "can", "--can-interface", kInterface, "--count", "40", "--rate-hz", "50"},
            false);
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 40; }, 20s, 50ms));
  std::this_thread::sleep_for(300ms);
  const auto live = listener.samples();
  ASSERT_EQ(live.size(), 40u);
  processes_.clear();  // candump and the bridge stop

  // The log holds can-utils' log lines only: "(seconds.micros) vcan0 ID#DATA".
  const std::string log = read_text(path("candump.log"));
  const auto lines = lines_of(log);
  ASSERT_GE(lines.size(), 120u);
  const std::regex log_line(R"(^\(\d+\.\d{6}\) vcan0 [0-9A-F]{3}#[0-9A-F]*$)");
  for (const auto& line : lines) EXPECT_TRUE(std::regex_match(line, log_line)) << line;

  // WHEN a fresh bridge gets the log through canplayer
  listener.clear_samples();
  const std::size_t health_before = listener.health_count();
  start_bridge();
  // No probe sample (the log is fixed): the fresh bridge's own health reports show that the
  // listener has discovered it, however long discovery takes on a loaded machine; a fixed wait
  // lost the first replayed sample there.
  ASSERT_TRUE(eventually([&] { return listener.health_count() >= health_before + 2; }, 30s, 50ms));
  std::this_thread::sleep_for(300ms);
  const auto played = test::run_process({can_util("canplayer"), "-I", path("candump.log"),
                                         std::string(kInterface) + "=" + kInterface});
  ASSERT_EQ(played.exit_code, 0) << played.err;
  // THEN it publishes the same 40 samples as the live run, value for value
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 40 + 0u; }, 30s, 50ms));
  std::this_thread::sleep_for(300ms);
  std::map<std::uint64_t, transport::RawSampleMsg> replayed;
  for (const auto& m : listener.samples()) replayed[m.sequence] = m;
  for (const auto& m : live) {
    ASSERT_EQ(replayed.count(m.sequence), 1u) << m.sequence;
    const auto& r = replayed.at(m.sequence);
    EXPECT_EQ(r.alpha_x_deg, m.alpha_x_deg);
    EXPECT_EQ(r.alpha_y_deg, m.alpha_y_deg);
    EXPECT_EQ(r.mag_counts, m.mag_counts);
    EXPECT_EQ(r.mag_counts_per_gauss, m.mag_counts_per_gauss);
    EXPECT_EQ(r.inclinometer_status, m.inclinometer_status);
  }
}

// tool, sequence -> the simulator's true attitude (mwd-acquisition --truth-csv).
struct Truth {
  double inc, az, tf;
};
std::map<std::uint64_t, Truth> read_truth(const std::string& file) {
  std::map<std::uint64_t, Truth> truth;
  std::ifstream in(file);
  common::CsvReader reader(in);
  const auto header = reader.next();
  if (!header) return truth;
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header->fields.size(); ++i) column[header->fields[i]] = i;
  while (auto row = reader.next()) {
    if (!row->status.ok()) continue;
    const auto& c = row->fields;
    truth[std::stoull(c.at(column.at("sequence")))] = {
        std::stod(c.at(column.at("inclination_deg"))),
        std::stod(c.at(column.at("azimuth_magnetic_deg"))),
        std::stod(c.at(column.at("toolface_deg")))};
  }
  return truth;
}

double angle_error_deg(double a, double b) {
  return std::abs(std::remainder(a - b, 360.0));
}

// acquisition -> vcan0 -> bridge -> solver -> gateway -> pty -> monitor, every value checked.
TEST_F(CanBridgeVmTest, the_rig_over_can_gives_the_simulated_truth_on_the_legacy_line) {
  // GIVEN a noise-free tool above the toolface switch (gravity toolface throughout)
  std::ofstream(path("scenario.yaml")) << R"(rate_hz: 20
seed: 3
earth: {total_field_nT: 50000, dip_deg: 60, declination_deg: 0}
errors:
  inclinometer: {quantize: false, noise_deg: 0}
  magnetometer: {gain: 1, quantize: false, noise_nT: 0}
tools:
  - id: tool-1
    at_end: loop
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 2}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 2, hold_s: 2}
)";
  // AND the surface side: the monitor on a pty, the gateway, the solver, then the bridge
  ChildProcess& monitor = start("monitor", "mwd-monitor",
                                {"--pty-link", path("ttyMWD0"), "--csv", "--count", "100"}, false);
  ASSERT_TRUE(eventually([&] { return std::filesystem::exists(path("ttyMWD0")); }, 20s, 20ms))
      << monitor.err();
  ChildProcess& gateway = start(
      "gateway", "mwd-gateway",
      {"--device", path("ttyMWD0"), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
  ChildProcess& solver =
      start("solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  start_bridge({"--wait-for-readers-s", "60"});
  // WHEN the tool sends 100 samples on the CAN bus
  ChildProcess& acquisition =
      start("acquisition", "mwd-acquisition",
            {"--output", "can", "--can-interface", kInterface, "--scenario", path("scenario.yaml"),
             "--count", "100", "--truth-csv", path("truth.csv")},
            false);
  ASSERT_EQ(acquisition.wait_for_exit(120s), 0) << acquisition.err();

  // THEN the log store holds the 100 solutions, each the truth to the frames' resolution
  const auto count_rows = [&]() -> std::uint64_t {
    log_store::LogStoreConfig config;
    config.path = path("log.sqlite");
    config.read_only = true;
    auto store = log_store::LogStore::open(config);
    if (!store.ok()) return 0;
    auto n = store.value()->count("tool-1");
    return n.ok() ? *n : 0;
  };
  ASSERT_TRUE(eventually([&] { return count_rows() >= 100; }, 60s, 200ms))
      << count_rows() << "\n"
      << solver.err() << gateway.err();
  const auto truth = read_truth(path("truth.csv"));
  ASSERT_EQ(truth.size(), 100u);
  log_store::LogStoreConfig config;
  config.path = path("log.sqlite");
  config.read_only = true;
  auto store = log_store::LogStore::open(config);
  ASSERT_TRUE(store.ok());
  auto rows = store.value()->query({});
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 100u);
  // The frames carry the sensors' resolution (0.025 deg inclinometer steps, whole magnetometer
  // counts): the solutions are the truth to that resolution, not exactly.
  double worst_inc = 0.0, worst_az = 0.0, worst_tf = 0.0;
  for (const auto& row : *rows) {
    const auto& a = row.attitude;
    ASSERT_EQ(truth.count(a.sequence), 1u) << a.sequence;
    const Truth& t = truth.at(a.sequence);
    worst_inc = std::max(worst_inc, std::abs(a.inclination_deg - t.inc));
    worst_az = std::max(worst_az, angle_error_deg(a.azimuth_magnetic_deg, t.az));
    worst_tf = std::max(worst_tf, angle_error_deg(a.toolface_deg, t.tf));
  }
  std::cout << "rig over CAN, 100 samples: worst error inc " << worst_inc << " az " << worst_az
            << " tf " << worst_tf << " deg\n";
  EXPECT_LT(worst_inc, 0.05);
  EXPECT_LT(worst_az, 0.25);
  EXPECT_LT(worst_tf, 0.25);

  // AND the monitor at the far end of the line decoded frames of those solutions
  ASSERT_TRUE(
      eventually([&] { return lines_of(read_text(path("monitor.out"))).size() >= 20; }, 30s, 100ms))
      << monitor.err();
  const auto frames = lines_of(read_text(path("monitor.out")));
  std::size_t checked = 0;
  for (const auto& line : frames) {
    if (line.rfind("frame", 0) == 0) continue;  // the CSV header
    std::istringstream fields(line);
    std::string frame_no, t_ns, inc, az, tf;
    std::getline(fields, frame_no, ',');
    std::getline(fields, t_ns, ',');
    std::getline(fields, inc, ',');
    std::getline(fields, az, ',');
    std::getline(fields, tf, ',');
    // Every frame is one of the logged solutions, to the frame's 0.1 deg.
    bool matched = false;
    for (const auto& row : *rows) {
      const auto& a = row.attitude;
      matched = matched || (std::abs(std::stod(inc) - a.inclination_deg) <= 0.051 &&
                            angle_error_deg(std::stod(az), a.azimuth_magnetic_deg) <= 0.051 &&
                            angle_error_deg(std::stod(tf), a.toolface_deg) <= 0.051);
    }
    EXPECT_TRUE(matched) << line;
    ++checked;
  }
  EXPECT_GE(checked, 20u);
}

}  // namespace
}  // namespace mwd::vm
