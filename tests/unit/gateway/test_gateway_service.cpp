// GatewayService end to end in one process: attitudes on an InProcessBus, frames on a real pty
// (decoded at the far end with the legacy decoder), every attitude in a real SQLite log store.

#include "mwd/gateway/gateway_service.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/null_sink.h>

#include "mwd/core/qc_flags.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::gateway {
namespace {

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

transport::AttitudeMsg attitude(const std::string& tool, std::uint64_t sequence, double inc,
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

std::string temp_path(const std::string& name) {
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

TEST_F(GatewayServiceTest, frames_decoded_at_the_far_end_match_the_attitudes) {
  start();
  // GIVEN attitudes over the whole range, rounding edges included
  const std::vector<std::array<double, 3>> cases{
      {30.0, 89.4, 132.1},  {0.0, 0.0, 0.0},       {180.0, 359.94, 359.9}, {45.04, 120.05, 7.25},
      {90.0, 270.0, 180.0}, {12.34, 56.78, 90.12}, {2.0, 359.96, 0.04}};
  std::uint64_t sequence = 0;
  for (const auto& [inc, az, tf] : cases) {
    // WHEN each is published and its frame read before the next
    publish(attitude("tool-1", ++sequence, inc, az, tf));
    const auto frame = next_frame();
    // THEN the far end decodes the same angles within the frame's 0.05 deg rounding (an
    // azimuth that rounds to 360.0 arrives as 0.0)
    expect_frame(frame, inc, az >= 359.95 ? 0.0 : az, tf);
  }
  wait_frames_written(cases.size());
  const GatewayStats stats = service_->stats();
  EXPECT_EQ(stats.attitudes_received, cases.size());
  EXPECT_EQ(stats.frames_written, cases.size());
  EXPECT_EQ(stats.rejected, 0u);
  EXPECT_EQ(stats.write_errors, 0u);
}

TEST_F(GatewayServiceTest, invalid_attitudes_are_never_framed_but_counted_and_logged) {
  start();
  // GIVEN invalid attitudes of the line's tool: flagged non-finite, saturated magnetometer,
  // undefined azimuth, and an inclination out of range
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0, core::kQcNonFinite));
  publish(attitude("tool-1", 2, 10.0, transport::kUndefined, 30.0, core::kQcMagnetometerSaturated));
  publish(attitude("tool-1", 3, 0.0, transport::kUndefined, transport::kUndefined,
                   core::kQcAzimuthUndefined | core::kQcGravityToolfaceUndefined));
  publish(attitude("tool-1", 4, 181.0, 20.0, 30.0));
  // AND then a valid one
  publish(attitude("tool-1", 5, 11.1, 22.2, 33.3));
  // THEN the first frame on the line is the valid one
  expect_frame(next_frame(), 11.1, 22.2, 33.3);
  // AND the next frame is the next valid attitude: nothing invalid slipped in between
  publish(attitude("tool-1", 6, 44.4, 55.5, 66.6));
  expect_frame(next_frame(), 44.4, 55.5, 66.6);
  wait_frames_written(2);
  const GatewayStats stats = service_->stats();
  EXPECT_EQ(stats.rejected, 4u);
  EXPECT_EQ(stats.frames_written, 2u);
  EXPECT_EQ(stats.qc_flagged, 2u);  // non_finite and magnetometer_saturated; geometry is not
  // AND every one of them is in the log store with its QC
  const auto rows = logged();
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].attitude.qc, core::kQcNonFinite);
  EXPECT_EQ(rows[1].attitude.qc, core::kQcMagnetometerSaturated);
  EXPECT_TRUE(std::isnan(rows[1].attitude.azimuth_magnetic_deg));
  EXPECT_DOUBLE_EQ(rows[3].attitude.inclination_deg, 181.0);
}

TEST_F(GatewayServiceTest, other_tools_are_logged_not_framed) {
  start();
  // GIVEN attitudes of two other tools, then one of the line's tool
  publish(attitude("tool-2", 1, 50.0, 60.0, 70.0));
  publish(attitude("tool-3", 1, 51.0, 61.0, 71.0));
  publish(attitude("tool-1", 1, 1.5, 2.5, 3.5));
  // THEN only the line's tool is framed
  expect_frame(next_frame(), 1.5, 2.5, 3.5);
  publish(attitude("tool-2", 2, 52.0, 62.0, 72.0));
  publish(attitude("tool-1", 2, 4.5, 5.5, 6.5));
  expect_frame(next_frame(), 4.5, 5.5, 6.5);
  EXPECT_EQ(service_->stats().other_tools, 3u);
  // AND every tool's attitudes are in the log store
  const auto rows = logged();
  ASSERT_EQ(rows.size(), 5u);
  std::map<std::string, int> per_tool;
  for (const auto& row : rows) ++per_tool[row.attitude.tool_id];
  EXPECT_EQ(per_tool["tool-1"], 2);
  EXPECT_EQ(per_tool["tool-2"], 2);
  EXPECT_EQ(per_tool["tool-3"], 1);
}

TEST_F(GatewayServiceTest, does_not_resend_when_nothing_new_arrived) {
  start();
  // GIVEN one attitude, framed
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  // WHEN nothing arrives for many frame times (7.3 ms each), then a new attitude does
  std::this_thread::sleep_for(100ms);
  publish(attitude("tool-1", 2, 40.0, 50.0, 60.0));
  // THEN the very next frame on the line is the new one: the old one was not repeated
  expect_frame(next_frame(), 40.0, 50.0, 60.0);
  wait_frames_written(2);
  EXPECT_EQ(service_->stats().frames_written, 2u);
}

TEST_F(GatewayServiceTest, a_burst_sends_only_the_newest_and_counts_the_superseded) {
  // GIVEN a line paced to one frame per 500 ms
  config_.min_interval = 500ms;
  start();
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  // WHEN three attitudes arrive at once, within that interval
  publish(attitude("tool-1", 2, 11.0, 21.0, 31.0));
  publish(attitude("tool-1", 3, 12.0, 22.0, 32.0));
  publish(attitude("tool-1", 4, 13.0, 23.0, 33.0));
  // THEN the next frame is the newest; the two before it were superseded, not queued
  expect_frame(next_frame(), 13.0, 23.0, 33.0);
  wait_frames_written(2);
  EXPECT_EQ(service_->stats().frames_superseded, 2u);
  EXPECT_EQ(service_->stats().frames_written, 2u);
}

TEST_F(GatewayServiceTest, a_flood_goes_out_at_line_rate_newest_first_never_queued) {
  // GIVEN a 9600-baud line (one frame per 7.29 ms) and a reader at its far end
  start();
  std::atomic<bool> reading{true};
  std::vector<core::LegacyFrameValues> received;
  std::thread reader([&] {
    core::LegacyFrameDecoder decoder;
    while (reading.load()) {
      const auto bytes = pty_->read_master(7, 50ms);
      decoder.push(bytes.data(), bytes.size(), received);
    }
  });
  // WHEN 1500 attitudes arrive at about 2 kHz, each with its number in the toolface
  constexpr int kCount = 1500;
  const auto begin = std::chrono::steady_clock::now();
  for (int n = 1; n <= kCount; ++n) {
    publish(attitude("tool-1", static_cast<std::uint64_t>(n), 10.0, 20.0, n / 10.0));
    std::this_thread::sleep_for(500us);
  }
  const double publish_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::this_thread::sleep_for(100ms);  // let the last frame go out
  service_->stop();
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::this_thread::sleep_for(100ms);
  reading = false;
  reader.join();
  const GatewayStats stats = service_->stats();
  // THEN every accepted attitude was either sent or superseded: none queued, none lost
  EXPECT_EQ(stats.frames_written + stats.frames_superseded, static_cast<std::uint64_t>(kCount));
  // AND no more frames went out than the line can carry in the time (plus the first)
  const double interval_s = std::chrono::duration<double>(service_->frame_interval()).count();
  EXPECT_LE(static_cast<double>(stats.frames_written), elapsed_s / interval_s + 1.0);
  // AND the far end got every frame written, each newer than the one before, the last last
  ASSERT_EQ(received.size(), stats.frames_written);
  for (std::size_t i = 1; i < received.size(); ++i) {
    EXPECT_GT(received[i].toolface_deg, received[i - 1].toolface_deg);
  }
  EXPECT_NEAR(received.back().toolface_deg, kCount / 10.0, 0.05);
  std::printf(
      "[ measured ] %d attitudes in %.3f s -> %llu frames (%.1f frames/s over %.3f s; "
      "line limit %.1f/s), %llu superseded\n",
      kCount, publish_s, static_cast<unsigned long long>(stats.frames_written),
      stats.frames_written / elapsed_s, elapsed_s, 1.0 / interval_s,
      static_cast<unsigned long long>(stats.frames_superseded));
}

TEST_F(GatewayServiceTest, a_stalled_line_resumes_with_the_newest_frame_not_a_backlog) {
  // GIVEN a fast line whose far end stops reading, so the pty's buffer fills
  config_.line.baud = 921600;
  config_.write_timeout = 20ms;
  start();
  std::uint64_t sequence = 0;
  for (int i = 0; i < 20000 && service_->stats().write_errors == 0; ++i) {
    ++sequence;
    publish(attitude("tool-1", sequence, 10.0, 20.0, static_cast<double>(sequence % 3000) / 10));
    std::this_thread::sleep_for(50us);
  }
  // THEN the writes time out, counted as errors, and the service carries on
  ASSERT_GE(service_->stats().write_errors, 1u);
  const std::uint64_t written_before = service_->stats().frames_written;
  // WHEN the far end reads again and a new attitude arrives
  std::vector<std::uint8_t> drained;
  for (std::vector<std::uint8_t> chunk = pty_->read_master(65536, 200ms); !chunk.empty();
       chunk = pty_->read_master(65536, 200ms)) {
    drained.insert(drained.end(), chunk.begin(), chunk.end());
  }
  publish(attitude("tool-1", ++sequence, 77.7, 88.8, 99.9));
  // THEN the stale bytes were discarded (far fewer than the frames written before the stall)
  EXPECT_LT(drained.size(), written_before * core::kLegacyFrameSize);
  // AND the next frame is the new attitude
  expect_frame(next_frame(), 77.7, 88.8, 99.9);
  std::printf("[ measured ] stall after %llu frames; %zu bytes left at the far end\n",
              static_cast<unsigned long long>(written_before), drained.size());
}

TEST_F(GatewayServiceTest, history_older_than_max_age_is_logged_not_framed) {
  // GIVEN a gateway whose bus delivers attitudes written 10 s ago (a late join's history)
  AgedBus aged(bus_);
  aged.age_ns = 10'000'000'000;
  config_.max_age = 2000ms;
  start(&aged);
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  publish(attitude("tool-1", 2, 11.0, 21.0, 31.0));
  // WHEN live attitudes follow
  aged.age_ns = 5'000'000;  // 5 ms: the ordinary delay of a live sample
  publish(attitude("tool-1", 3, 12.0, 22.0, 32.0));
  // THEN the first frame is the live one; the old ones are counted as stale and logged
  expect_frame(next_frame(), 12.0, 22.0, 32.0);
  EXPECT_EQ(service_->stats().stale, 2u);
  EXPECT_EQ(service_->stats().rejected, 0u);
  EXPECT_EQ(logged().size(), 3u);
}

TEST_F(GatewayServiceTest, zero_max_age_frames_history_too) {
  AgedBus aged(bus_);
  aged.age_ns = 10'000'000'000;
  config_.max_age = 0ms;
  start(&aged);
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  EXPECT_EQ(service_->stats().stale, 0u);
}

TEST_F(GatewayServiceTest, suspect_magnetic_attitudes_are_framed_and_counted) {
  start();
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0, core::kQcDipOutOfTolerance));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  EXPECT_EQ(service_->stats().frames_suspect, 1u);
  EXPECT_EQ(service_->stats().qc_flagged, 1u);
}

TEST_F(GatewayServiceTest, reopens_the_line_after_the_device_goes_away) {
  // GIVEN the gateway's device is a link to a pty, as udev links name a USB adapter
  const std::string link = temp_path("line-link");
  std::remove(link.c_str());
  ASSERT_EQ(::symlink(pty_->slave_path().c_str(), link.c_str()), 0);
  config_.line.device = link;
  config_.reopen_backoff_initial = 20ms;
  config_.reopen_backoff_max = 100ms;
  start();
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  // WHEN the adapter is pulled (the pty's far end closes) and a frame is due
  pty_->close_master();
  pty_->close_slave();
  publish(attitude("tool-1", 2, 11.0, 21.0, 31.0));
  for (int i = 0; i < 300 && service_->stats().write_errors == 0; ++i) {
    std::this_thread::sleep_for(10ms);
  }
  // THEN the write error is counted and attitudes still reach the log store
  EXPECT_GE(service_->stats().write_errors, 1u);
  publish(attitude("tool-1", 3, 12.0, 22.0, 32.0));
  // WHEN a new adapter appears under the same name
  auto replacement = PtyPair::open();
  ASSERT_TRUE(replacement.ok());
  const std::string staged = link + ".new";
  std::remove(staged.c_str());
  ASSERT_EQ(::symlink(replacement.value().slave_path().c_str(), staged.c_str()), 0);
  ASSERT_EQ(::rename(staged.c_str(), link.c_str()), 0);
  publish(attitude("tool-1", 4, 13.0, 23.0, 33.0));
  // THEN the port is reopened and the newest attitude goes out on it
  decoded_.clear();
  decoder_ = core::LegacyFrameDecoder();
  expect_frame(next_frame(replacement.value()), 13.0, 23.0, 33.0);
  EXPECT_EQ(service_->stats().port_reopens, 1u);
  EXPECT_EQ(logged().size(), 4u);
  service_.reset();
  std::remove(link.c_str());
}

TEST_F(GatewayServiceTest, publishes_its_counters_on_the_health_topic) {
  std::vector<transport::ServiceHealthMsg> health;
  auto subscription = bus_.subscribe<transport::ServiceHealthMsg>(
      [&](const transport::ServiceHealthMsg& msg, const transport::ReceiveInfo&) {
        health.push_back(msg);
      });
  ASSERT_TRUE(subscription.ok());
  start();
  publish(attitude("tool-1", 1, 10.0, 20.0, 30.0));
  expect_frame(next_frame(), 10.0, 20.0, 30.0);
  wait_frames_written(1);
  publish(attitude("tool-1", 2, 10.0, 20.0, 30.0, core::kQcNonFinite));
  publish(attitude("tool-7", 1, 10.0, 20.0, 30.0));
  // WHEN the health is published
  ASSERT_TRUE(service_->publish_health().ok());
  // THEN one message carries the counters under the service's name
  ASSERT_EQ(health.size(), 1u);
  EXPECT_EQ(health[0].service, "mwd-gateway");
  EXPECT_EQ(health[0].samples_received, 3u);
  EXPECT_EQ(health[0].solutions_published, 1u);
  EXPECT_EQ(health[0].samples_rejected, 1u);
  EXPECT_EQ(health[0].unknown_tools, 1u);
  EXPECT_EQ(health[0].qc_flagged, 1u);
  EXPECT_NE(health[0].detail.find("frames_superseded=0"), std::string::npos) << health[0].detail;
  EXPECT_NE(health[0].detail.find("write_errors=0"), std::string::npos);
  EXPECT_GT(health[0].t_report_ns, 0);
}

TEST_F(GatewayServiceTest, start_fails_clearly_on_a_missing_device_or_no_tool) {
  config_.line.device = "/dev/mwd-no-such-tty";
  auto store = log_store::LogStore::open({log_path_});
  ASSERT_TRUE(store.ok());
  log_store::LogWriter writer(std::move(store).value(), {}, logger_);
  GatewayService missing(bus_, writer, config_, logger_);
  const core::Status status = missing.start();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("does not exist"), std::string::npos) << status.message();

  config_.line.device = pty_->slave_path();
  config_.tool_id.clear();
  GatewayService no_tool(bus_, writer, config_, logger_);
  EXPECT_NE(no_tool.start().message().find("tool id"), std::string::npos);
}

}  // namespace
}  // namespace mwd::gateway
