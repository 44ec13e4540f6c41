#pragma once
// The rig as real processes for integration tests: each service started from build/bin on the
// test's own DDS domain with the loopback-only QoS profile, the serial line on a real
// pseudo-terminal whose master end the test reads, the log store a real SQLite file.

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/test/process.hpp"
#include "mwd/test/temp_dir.hpp"
#include "mwd/test/test_domain.hpp"

namespace mwd::test {

inline std::string bin(const std::string& name) {
  return std::string(MWD_BIN_DIR) + "/" + name;
}
// The tests' profiles: UDP on 127.0.0.1 only; MWD_TEST_QOS_FILE names others (the chaos driver
// over shared memory: tests/chaos/run_chaos.sh --qos-file).
inline std::string loopback_qos() {
  if (const char* file = std::getenv("MWD_TEST_QOS_FILE"); file != nullptr && *file != '\0') {
    return file;
  }
  return std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd_test_loopback.xml";
}

// Noise-free sensors: what the rig reports is the model's, and the exact model is exact.
inline std::string noise_free_scenario(const std::string& tools_yaml, double rate_hz = 50.0) {
  std::ostringstream out;
  out << "rate_hz: " << rate_hz << R"(
seed: 3
earth: {total_field_nT: 50000, dip_deg: 60, declination_deg: 0}
errors:
  inclinometer: {quantize: false, noise_deg: 0}
  magnetometer: {gain: 1, quantize: false, noise_nT: 0}
tools:
)" << tools_yaml;
  return out.str();
}

// The far end of the serial line: a pty whose slave the gateway opens; a thread reads the
// master and decodes frames as the legacy surface equipment would.
class LegacyLine {
 public:
  LegacyLine() {
    char name[256] = {};
    if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) return;
    slave_path_ = name;
    termios raw{};
    tcgetattr(slave_, &raw);
    cfmakeraw(&raw);
    tcsetattr(slave_, TCSANOW, &raw);
    reader_ = std::thread([this] { read_loop(); });
  }
  ~LegacyLine() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    if (slave_ >= 0) close(slave_);
    if (master_ >= 0) close(master_);
  }
  LegacyLine(const LegacyLine&) = delete;
  LegacyLine& operator=(const LegacyLine&) = delete;

  bool ok() const { return master_ >= 0 && !slave_path_.empty(); }
  const std::string& device() const { return slave_path_; }

  std::vector<core::LegacyFrameValues> frames() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }
  core::LegacyDecoderStats stats() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return decoder_.stats();
  }

 private:
  void read_loop() {
    std::uint8_t buffer[4096];
    while (!stop_) {
      pollfd fd{master_, POLLIN, 0};
      if (poll(&fd, 1, 50) <= 0) continue;
      const ssize_t got = read(master_, buffer, sizeof buffer);
      if (got <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      const std::lock_guard<std::mutex> lock(mutex_);
      decoder_.push(buffer, static_cast<std::size_t>(got), frames_);
    }
  }

  // The test keeps the slave open too, so the master never reads EIO between gateway runs.
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  core::LegacyFrameDecoder decoder_;
  std::vector<core::LegacyFrameValues> frames_;
  std::thread reader_;
};

class RigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_.emplace("mwd-rig-" + std::string(info->name()));
    // A domain no other test holds while this one runs, so tests run in parallel without
    // crosstalk.
    domain_.emplace(100, 199);
    ASSERT_GE(domain_->id(), 0) << domain_->error();
    domain_id_ = domain_->id();
  }
  void TearDown() override {
    processes_.clear();              // SIGKILL anything still running
    if (HasFailure()) dir_->keep();  // the services' output, for a look
    dir_.reset();
  }

  std::string path(const std::string& name) const { return dir_->file(name); }
  void write_file(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
  }

  std::vector<std::string> bus_args() const {
    return {"--domain-id", std::to_string(domain_id_), "--qos-file", loopback_qos()};
  }

  // Starts build/bin/<exe> with the bus arguments and extra ones; output to <label>.out/.err.
  ChildProcess& start(const std::string& label, const std::string& exe,
                      std::vector<std::string> args, bool with_bus = true) {
    std::vector<std::string> argv{bin(exe)};
    if (with_bus) {
      for (const auto& a : bus_args()) argv.push_back(a);
    }
    for (auto& a : args) argv.push_back(std::move(a));
    processes_.push_back(
        std::make_unique<ChildProcess>(argv, path(label + ".out"), path(label + ".err")));
    return *processes_.back();
  }

  std::unique_ptr<log_store::LogStore> open_log(const std::string& name) const {
    log_store::LogStoreConfig config;
    config.path = path(name);
    config.read_only = true;
    auto store = log_store::LogStore::open(config);
    if (!store.ok()) return nullptr;
    return std::move(store).value();
  }

  std::uint64_t log_count(const std::string& name, const std::string& tool = {}) const {
    if (!std::filesystem::exists(path(name))) return 0;
    auto store = open_log(name);
    if (!store) return 0;
    auto count = store->count(tool);
    return count.ok() ? *count : 0;
  }

  std::optional<TempDir> dir_;
  std::optional<TestDomain> domain_;  // released after every process below (and a subclass's)
  int domain_id_ = 0;
  std::vector<std::unique_ptr<ChildProcess>> processes_;
};

}  // namespace mwd::test
