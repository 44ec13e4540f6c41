// GatewayService end to end in one process: history and age, a line that goes away, health and
// start-up errors.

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
#include "gateway_service_fixture.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/gateway/gateway_service.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::gateway {
namespace {

using namespace service_test;  // NOLINT(google-build-using-namespace): the fixture
using namespace std::chrono_literals;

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
