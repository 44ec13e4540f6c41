// mwd-can-bridge on the guest's real CAN stack (vcan0): the bridge against can-utils and every
// fault it must survive. Runs inside the VM.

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

}  // namespace
}  // namespace mwd::vm
