// mwd-can-bridge and mwd-acquisition's CAN output on the guest's real CAN stack (vcan0): the
// bridge against can-utils, every fault it must survive, and the whole rig over CAN with the
// values checked against the simulator's truth. Runs inside the VM.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <iostream>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;

// What an in-test DDS participant received from the bridge.
class RigListener {
 public:
  explicit RigListener(int domain_id) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = deploy_file("fastdds/mwd_test_loopback.xml");
    config.participant_name = "vm-case";
    auto bus = transport::make_fastdds_bus(config);
    if (!bus.ok()) {
      error_ = bus.status().message();
      return;
    }
    bus_ = std::move(bus).value();
    auto samples = bus_->subscribe<transport::RawSampleMsg>(
        [this](const transport::RawSampleMsg& m, const transport::ReceiveInfo&) {
          const std::lock_guard<std::mutex> lock(mutex_);
          samples_.push_back(m);
        });
    auto health = bus_->subscribe<transport::ServiceHealthMsg>(
        [this](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
          const std::lock_guard<std::mutex> lock(mutex_);
          if (m.service == "mwd-can-bridge") health_.push_back(m);
        });
    if (!samples.ok() || !health.ok()) {
      error_ = !samples.ok() ? samples.status().message() : health.status().message();
      return;
    }
    sample_subscription_ = std::move(samples).value();
    health_subscription_ = std::move(health).value();
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  std::vector<transport::RawSampleMsg> samples() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  void clear_samples() {
    const std::lock_guard<std::mutex> lock(mutex_);
    samples_.clear();
  }
  std::size_t health_count() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return health_.size();
  }
  // The value of `key=` in the newest health report's detail; -1 when there is none.
  long long counter(const std::string& key) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (health_.empty()) return -1;
    const std::string& detail = health_.back().detail;
    const std::string needle = key + "=";
    std::size_t at = detail.find(needle);
    while (at != std::string::npos && at > 0 && detail[at - 1] != ' ') {
      at = detail.find(needle, at + 1);
    }
    if (at == std::string::npos) return -1;
    return std::stoll(detail.substr(at + needle.size()));
  }

 private:
  std::string error_;
  std::unique_ptr<transport::MessageBus> bus_;
  std::unique_ptr<transport::Subscription> sample_subscription_, health_subscription_;
  std::mutex mutex_;
  std::vector<transport::RawSampleMsg> samples_;
  std::vector<transport::ServiceHealthMsg> health_;
};

transport::RawSampleMsg sample(std::uint64_t sequence) {
  transport::RawSampleMsg m;
  m.tool_id = "tool-1";
  m.sequence = sequence;
  m.alpha_x_deg = 12.5 + 0.025 * static_cast<double>(sequence % 200);
  m.alpha_y_deg = -7.25;
  m.mag_counts = {static_cast<double>(sequence % 1000), -350.0, 420.0};
  m.mag_counts_per_gauss = 1300.0;
  m.temperature_c = 71.3;
  return m;
}

class CanBridgeVmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path("/tmp") / ("can-" + std::string(info->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    static int next_domain = 10;
    domain_id_ = next_domain++;
    can::SocketCanOptions options;
    options.receive_data_frames = false;
    auto port = can::SocketCanPort::open(options);
    ASSERT_TRUE(port.ok()) << port.status().message();
    port_ = std::move(port).value();
  }
  void TearDown() override { processes_.clear(); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  ChildProcess& start(const std::string& label, const std::string& exe,
                      std::vector<std::string> args, bool with_bus = true) {
    std::vector<std::string> argv{project_binary(exe)};
    if (with_bus) {
      for (const std::string& a :
           {std::string("--domain-id"), std::to_string(domain_id_), std::string("--qos-file"),
            deploy_file("fastdds/mwd_test_loopback.xml")}) {
        argv.push_back(a);
      }
    }
    for (auto& a : args) argv.push_back(std::move(a));
    processes_.push_back(
        std::make_unique<ChildProcess>(argv, path(label + ".out"), path(label + ".err")));
    return *processes_.back();
  }

  ChildProcess& start_bridge(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--interface",          kInterface, "--tool", "tool-1",
                                  "--health-interval-ms", "200"};
    for (auto& a : extra) args.push_back(std::move(a));
    ChildProcess& bridge = start("bridge", "mwd-can-bridge", args);
    EXPECT_TRUE(eventually([&] { return bridge.err().find("CAN port open") != std::string::npos; },
                           20s, 50ms))
        << bridge.err();
    return bridge;
  }

  // Sends samples from `next_` until the listener has one: the bridge and the listener have
  // matched, so nothing sent after is lost to discovery. Clears what came.
  bool wait_for_path(RigListener& listener) {
    for (int i = 0; i < 200; ++i) {
      if (!send(sample(next_++)).ok()) return false;
      if (eventually([&] { return !listener.samples().empty(); }, 200ms, 20ms)) {
        std::this_thread::sleep_for(200ms);
        listener.clear_samples();
        return true;
      }
    }
    return false;
  }

  core::Status send(const transport::RawSampleMsg& m) {
    auto frames = frames_of(m);
    if (!frames.ok()) return frames.status();
    for (const auto& f : frames.value()) {
      if (core::Status st = port_->send(f); !st.ok()) return st;
    }
    return {};
  }
  static core::Result<std::array<can::CanFrame, can::kFrameKindCount>> frames_of(
      const transport::RawSampleMsg& m) {
    auto s = can::to_can_sample(m, 1);
    if (!s.ok()) return s.status();
    return can::encode_sample(s.value());
  }

  std::filesystem::path dir_;
  int domain_id_ = 0;
  std::uint64_t next_ = 0;
  std::unique_ptr<can::SocketCanPort> port_;
  std::vector<std::unique_ptr<ChildProcess>> processes_;
};

TEST_F(CanBridgeVmTest, publishes_every_sample_sent_on_vcan0_and_candump_sees_its_frames) {
  // GIVEN candump, the bridge and a DDS listener on the rig's topics
  test::ChildProcess candump({can_util("candump"), "-L", kInterface});
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  start_bridge();
  ASSERT_TRUE(wait_for_path(listener));
  // WHEN 50 samples go on the bus
  const std::uint64_t first = next_;
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(send(sample(next_++)).ok());
  // THEN the bridge publishes all 50 with their values, in order
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 50; }, 20s, 50ms))
      << listener.samples().size();
  const auto got = listener.samples();
  ASSERT_EQ(got.size(), 50u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto expected = sample(first + i);
    EXPECT_EQ(got[i].tool_id, "tool-1");
    EXPECT_EQ(got[i].sequence, first + i);
    EXPECT_NEAR(got[i].alpha_x_deg, expected.alpha_x_deg, 1e-9);
    EXPECT_NEAR(got[i].alpha_y_deg, expected.alpha_y_deg, 1e-9);
    EXPECT_EQ(got[i].mag_counts, expected.mag_counts);
    EXPECT_NEAR(got[i].temperature_c, 71.3, 1e-9);
  }
  // AND candump printed the three frames of the last sample as can-utils' log lines
  const auto last = frames_of(sample(next_ - 1));
  ASSERT_TRUE(last.ok());
  for (const auto& f : last.value()) {
    can_frame frame = make_frame(f.id, {f.data.begin(), f.data.end()});
    EXPECT_TRUE(candump.wait_for_output(std::string(kInterface) + " " + to_compact(frame), 10s))
        << to_compact(frame);
  }
}

TEST_F(CanBridgeVmTest, kernel_filters_keep_cangen_traffic_of_other_ids_away) {
  // GIVEN two bridges on one bus, one with kernel filters (the default), one without
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  std::ofstream(path("unfiltered.yaml")) << "can: {kernel_filters: false}\n";
  start_bridge();
  // On a domain of its own, so the listener hears the filtered bridge only.
  ChildProcess& unfiltered =
      start("unfiltered", "mwd-can-bridge",
            {"--config", path("unfiltered.yaml"), "--interface", kInterface, "--tool", "tool-1",
             "--domain-id", std::to_string(domain_id_ + 50), "--qos-file",
             deploy_file("fastdds/mwd_test_loopback.xml")},
            false);
  ASSERT_TRUE(eventually(
      [&] { return unfiltered.err().find("CAN port open") != std::string::npos; }, 20s, 50ms));
  ASSERT_TRUE(wait_for_path(listener));
  // WHEN cangen sends 300 frames of another device's id, then our samples follow
  const auto cangen = test::run_process(
      {can_util("cangen"), kInterface, "-I", "123", "-L", "8", "-D", "i", "-g", "0", "-n", "300"});
  ASSERT_EQ(cangen.exit_code, 0) << cangen.err;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(send(sample(next_++)).ok());
  // THEN the filtered bridge never saw them and still published our samples
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 10; }, 20s, 50ms));
  ASSERT_TRUE(eventually([&] { return listener.counter("frames") >= 3 * 10; }, 20s, 100ms));
  EXPECT_EQ(listener.counter("unknown_id"), 0);
  // AND the unfiltered one accounted for every frame on the bus, on stopping: cangen's 300 and
  // the three of each sample sent, each received (cangen's counted as unknown ids) or, since
  // cangen sends without a gap, reported by the kernel as dropped from the full socket queue
  // (SO_RXQ_OVFL); none lost in silence
  EXPECT_EQ(unfiltered.stop(), 0);
  const std::string report = unfiltered.err();
  const auto counter = [&report](const std::string& key) -> long long {
    const auto at = report.rfind(" " + key + "=");
    return at == std::string::npos ? -1 : std::stoll(report.substr(at + key.size() + 2));
  };
  EXPECT_GT(counter("unknown_id"), 0) << report;
  EXPECT_EQ(counter("frames") + counter("kernel_rx_dropped"),
            300 + 3 * static_cast<long long>(next_))
      << report;
}

TEST_F(CanBridgeVmTest, counts_each_fault_and_never_joins_two_samples) {
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  start_bridge();
  ASSERT_TRUE(wait_for_path(listener));
  const std::uint64_t s0 = next_;
  next_ += 6;
  std::vector<can::CanFrame> frames;
  auto f = [&](std::uint64_t seq) { return frames_of(sample(seq)).value(); };
  const auto a = f(s0), b = f(s0 + 1), c = f(s0 + 2), d = f(s0 + 3), e = f(s0 + 4), g = f(s0 + 5);
  can::CanFrame short_mag = d[1];
  short_mag.dlc = 5;
  // s0 complete; s0+1 loses its magnetometer frame; s0+2 with a duplicate; s0+3 with a wrong
  // DLC frame before the good one; s0+4's last two frames after the first of s0+5.
  frames = {a[0],      a[1], a[2], b[0], b[2], c[0], c[1], c[1], c[2], d[0],
            short_mag, d[1], d[2], e[0], g[0], e[1], e[2], g[1], g[2]};
  for (const auto& frame : frames) ASSERT_TRUE(port_->send(frame).ok());
  // THEN five samples come out, each with its own values; the rest is counted
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 5; }, 20s, 50ms));
  std::this_thread::sleep_for(500ms);
  const auto got = listener.samples();
  ASSERT_EQ(got.size(), 5u);
  const std::vector<std::uint64_t> expected{s0, s0 + 2, s0 + 3, s0 + 4, s0 + 5};
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, expected[i]);
    EXPECT_EQ(got[i].mag_counts, sample(expected[i]).mag_counts);
    EXPECT_NEAR(got[i].alpha_x_deg, sample(expected[i]).alpha_x_deg, 1e-9);
  }
  ASSERT_TRUE(eventually([&] { return listener.counter("wrong_dlc") == 1; }, 10s, 100ms));
  EXPECT_EQ(listener.counter("incomplete"), 1);
  EXPECT_EQ(listener.counter("duplicate"), 1);
  EXPECT_GE(listener.counter("out_of_order"), 1);
}

TEST_F(CanBridgeVmTest, reports_error_frames_and_bus_off) {
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  ChildProcess& bridge = start_bridge();
  ASSERT_TRUE(eventually([&] { return listener.health_count() > 0; }, 20s, 50ms));
  // WHEN a controller's error frames appear on the bus: bus-off, error-passive, restarted
  for (const char* frame :
       {"20000040#0000000000000000", "20000004#0010000000000000", "20000100#0000000000000000"}) {
    const auto sent = test::run_process({can_util("cansend"), kInterface, frame});
    ASSERT_EQ(sent.exit_code, 0) << frame << ": " << sent.err;
  }
  // THEN each is counted by kind, and bus-off is logged as an error
  ASSERT_TRUE(eventually([&] { return listener.counter("error_frames") == 3; }, 20s, 100ms))
      << listener.counter("error_frames");
  EXPECT_EQ(listener.counter("bus_off"), 1);
  EXPECT_EQ(listener.counter("error_passive"), 1);
  EXPECT_EQ(listener.counter("restarts"), 1);
  EXPECT_NE(bridge.err().find("bus-off"), std::string::npos) << bridge.err();
}

TEST_F(CanBridgeVmTest, reconnects_when_the_interface_goes_down_and_comes_back) {
  RigListener listener(domain_id_);
  ASSERT_TRUE(listener.ok()) << listener.error();
  std::ofstream(path("bridge.yaml")) << "can: {reconnect_interval_ms: 100}\n";
  start_bridge({"--config", path("bridge.yaml")});
  ASSERT_TRUE(wait_for_path(listener));
  LinkRestorer restore(kInterface);
  // WHEN vcan0 goes down
  ASSERT_EQ(ip({"link", "set", kInterface, "down"}).exit_code, 0);
  // THEN the bridge reports it is not connected
  ASSERT_TRUE(eventually([&] { return listener.counter("connected") == 0; }, 20s, 100ms))
      << processes_.back()->err();
  EXPECT_GE(listener.counter("port_failures"), 1);
  // WHEN it comes back, the bridge reconnects and samples flow again
  ASSERT_EQ(ip({"link", "set", kInterface, "up"}).exit_code, 0);
  ASSERT_TRUE(eventually([&] { return listener.counter("reconnects") >= 1; }, 20s, 100ms))
      << processes_.back()->err();
  listener.clear_samples();
  // The sender's socket stayed bound across the down and up; the kernel reports the down to
  // it once, on its next send, so the first sample after up is refused (as the acquisition's
  // would be: counted, its number not reused).
  EXPECT_FALSE(send(sample(next_++)).ok());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(send(sample(next_++)).ok());
  ASSERT_TRUE(eventually([&] { return listener.samples().size() >= 5; }, 20s, 50ms));
  EXPECT_EQ(listener.samples().back().sequence, next_ - 1);
}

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
