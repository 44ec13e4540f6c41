#pragma once
// The CAN bridge VM cases' fixture: a DDS listener of what the bridge publishes, and a bridge
// started on vcan0.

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
#include "mwd/can/can_output_bus.hpp"
#include "mwd/can/sample_conversion.hpp"
#include "mwd/can/socketcan_port.hpp"
#include "mwd/common/csv.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "vm_support.hpp"

namespace mwd::vm::bridge_test {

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

inline transport::RawSampleMsg sample(std::uint64_t sequence) {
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

}  // namespace mwd::vm::bridge_test
