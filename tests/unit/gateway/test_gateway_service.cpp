// GatewayService end to end in one process: attitudes on an InProcessBus, frames on a real pty
// (decoded at the far end with the legacy decoder), every attitude in a real SQLite log store.
// This file: what is framed and what is not.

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

TEST_F(GatewayServiceTest, the_health_report_names_the_missing_sequences_of_each_tool) {
  start();
  // GIVEN tool-1's attitudes 1-3 and 8-9 (4-7 lost before the gateway), tool-2's 1 and 3
  for (std::uint64_t s : {1u, 2u, 3u, 8u, 9u}) publish(attitude("tool-1", s, 10.0, 20.0, 30.0));
  for (std::uint64_t s : {1u, 3u}) publish(attitude("tool-2", s, 10.0, 20.0, 30.0));
  // WHEN they are in the log store
  ASSERT_EQ(logged().size(), 7u);
  // THEN the health report's detail gives the ranges per tool, as the log store holds them
  const std::string detail = service_->health_message().detail;
  EXPECT_NE(detail.find(" gaps=2 missing=5 gap_ranges=tool-1:4-7;tool-2:2 "), std::string::npos)
      << detail;
  // AND a late attitude 5 splits tool-1's gap; tool-2's 2 closes its own
  publish(attitude("tool-1", 5, 10.0, 20.0, 30.0));
  publish(attitude("tool-2", 2, 10.0, 20.0, 30.0));
  ASSERT_EQ(logged().size(), 9u);
  EXPECT_NE(service_->health_message().detail.find(" gaps=2 missing=3 gap_ranges=tool-1:4,6-7 "),
            std::string::npos)
      << service_->health_message().detail;
}

}  // namespace
}  // namespace mwd::gateway
