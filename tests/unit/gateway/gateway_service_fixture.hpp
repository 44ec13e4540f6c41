#pragma once
// The GatewayService fixture: an InProcessBus that can age attitudes, a real pty, a real SQLite
// log store.

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <unistd.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>
#include "mwd/core/qc_flags.hpp"
#include "mwd/gateway/gateway_service.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::gateway::service_test {

using namespace std::chrono_literals;
using serial::test_support::PtyPair;

constexpr auto kFrameWait = 3000ms;  // generous: the machine may be busy

// An InProcessBus whose attitude deliveries claim to have been written `age` before they
// arrived, as the history a late-joining DDS reader receives does. It carries only what the
// gateway uses: attitudes and survey stations in, health out.
class AgedBus final : public transport::MessageBus {
 public:
  explicit AgedBus(transport::MessageBus& inner)
      : MessageBus("the aged bus"), attitudes_(inner, age_ns), stations_(inner), health_(inner) {
    add_subscriber(attitudes_);
    add_subscriber(stations_);
    add_publisher(health_);
  }
  std::atomic<std::int64_t> age_ns{0};

 private:
  class AgedAttitudes final : public transport::Subscriber<transport::AttitudeMsg> {
   public:
    AgedAttitudes(transport::MessageBus& inner, const std::atomic<std::int64_t>& age)
        : inner_(inner), age_ns_(age) {}
    core::Result<std::unique_ptr<transport::Subscription>> subscribe(
        transport::Handler<transport::AttitudeMsg> handler) override {
      return inner_.subscribe<transport::AttitudeMsg>(
          [this, handler = std::move(handler)](const transport::AttitudeMsg& msg,
                                               const transport::ReceiveInfo& info) {
            transport::ReceiveInfo aged = info;
            aged.source_timestamp_ns -= age_ns_.load();
            handler(msg, aged);
          });
    }

   private:
    transport::MessageBus& inner_;
    const std::atomic<std::int64_t>& age_ns_;
  };
  class Stations final : public transport::Subscriber<transport::SurveyStationMsg> {
   public:
    explicit Stations(transport::MessageBus& inner) : inner_(inner) {}
    core::Result<std::unique_ptr<transport::Subscription>> subscribe(
        transport::Handler<transport::SurveyStationMsg> handler) override {
      return inner_.subscribe<transport::SurveyStationMsg>(std::move(handler));
    }

   private:
    transport::MessageBus& inner_;
  };
  class Health final : public transport::Publisher<transport::ServiceHealthMsg> {
   public:
    explicit Health(transport::MessageBus& inner) : inner_(inner) {}
    core::Result<std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>>> make_writer()
        override {
      return inner_.writer<transport::ServiceHealthMsg>();
    }

   private:
    transport::MessageBus& inner_;
  };

  AgedAttitudes attitudes_;
  Stations stations_;
  Health health_;
};

inline transport::AttitudeMsg attitude(const std::string& tool, std::uint64_t sequence, double inc,
                                       double az, double tf, std::uint32_t qc = 0) {
  transport::AttitudeMsg msg;
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence) * 1000000;
  msg.inclination_deg = inc;
  msg.azimuth_magnetic_deg = az;
  msg.toolface_deg = tf;
  msg.qc = qc;
  msg.model = "exact";
  return msg;
}

inline std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "gateway_service_" + std::to_string(::getpid()) + "_" + name;
}

class GatewayServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto pty = PtyPair::open();
    ASSERT_TRUE(pty.ok()) << pty.status().message();
    pty_.emplace(std::move(pty).value());
    log_path_ = temp_path(
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".sqlite");
    std::remove(log_path_.c_str());
    logger_ = std::make_shared<spdlog::logger>("gateway-test",
                                               std::make_shared<spdlog::sinks::null_sink_mt>());
    config_.line.device = pty_->slave_path();
    config_.tool_id = "tool-1";
    auto writer = bus_.writer<transport::AttitudeMsg>();
    ASSERT_TRUE(writer.ok());
    attitude_writer_ = std::move(writer).value();
  }

  void TearDown() override {
    service_.reset();
    log_writer_.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((log_path_ + suffix).c_str());
  }

  void start(transport::MessageBus* bus = nullptr) {
    auto store = log_store::LogStore::open({log_path_});
    ASSERT_TRUE(store.ok()) << store.status().message();
    log_store::LogWriterConfig writer_config;
    writer_config.flush_interval = 10ms;
    log_writer_ =
        std::make_unique<log_store::LogWriter>(std::move(store).value(), writer_config, logger_);
    service_ = std::make_unique<GatewayService>(bus ? *bus : bus_, *log_writer_, config_, logger_);
    const core::Status status = service_->start();
    ASSERT_TRUE(status.ok()) << status.message();
  }

  void publish(const transport::AttitudeMsg& msg) {
    ASSERT_TRUE(attitude_writer_->write(msg).ok());
  }

  // The next frame at the far end of the line, decoded; nullopt if none came.
  std::optional<core::LegacyFrameValues> next_frame(PtyPair& pty) {
    const auto deadline = std::chrono::steady_clock::now() + kFrameWait;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!decoded_.empty()) {
        const core::LegacyFrameValues frame = decoded_.front();
        decoded_.erase(decoded_.begin());
        return frame;
      }
      const std::vector<std::uint8_t> bytes = pty.read_master(1, 100ms);
      decoder_.push(bytes.data(), bytes.size(), decoded_);
    }
    return std::nullopt;
  }
  std::optional<core::LegacyFrameValues> next_frame() { return next_frame(*pty_); }

  static void expect_frame(const std::optional<core::LegacyFrameValues>& frame, double inc,
                           double az, double tf) {
    ASSERT_TRUE(frame.has_value()) << "no frame arrived";
    // The frame carries tenths, rounded half away from zero.
    EXPECT_NEAR(frame->inclination_deg, inc, 0.05 + 1e-9);
    EXPECT_NEAR(frame->azimuth_deg, az, 0.05 + 1e-9);
    EXPECT_NEAR(frame->toolface_deg, tf, 0.05 + 1e-9);
  }

  // The far end can read a frame before the writer thread has counted it: wait for the count.
  void wait_frames_written(std::uint64_t count) {
    const auto deadline = std::chrono::steady_clock::now() + kFrameWait;
    while (service_->stats().frames_written < count &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
  }

  std::vector<log_store::StoredAttitude> logged() {
    log_writer_->flush();
    log_store::LogStoreConfig read_config{log_path_};
    read_config.read_only = true;
    auto store = log_store::LogStore::open(read_config);
    EXPECT_TRUE(store.ok()) << store.status().message();
    if (!store.ok()) return {};
    auto rows = store.value()->query({});
    EXPECT_TRUE(rows.ok()) << rows.status().message();
    return rows.ok() ? rows.value() : std::vector<log_store::StoredAttitude>{};
  }

  std::optional<PtyPair> pty_;
  std::string log_path_;
  std::shared_ptr<spdlog::logger> logger_;
  transport::InProcessBus bus_;
  std::unique_ptr<transport::Writer<transport::AttitudeMsg>> attitude_writer_;
  GatewayConfig config_;
  std::unique_ptr<log_store::LogWriter> log_writer_;
  std::unique_ptr<GatewayService> service_;
  core::LegacyFrameDecoder decoder_;
  std::vector<core::LegacyFrameValues> decoded_;
};

}  // namespace mwd::gateway::service_test
