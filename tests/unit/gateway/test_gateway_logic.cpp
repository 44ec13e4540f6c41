// The gateway's pure logic: which attitudes may be framed, the one-slot mailbox, pacing to the
// line on a fake clock, and the config file.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/core/qc_flags.hpp"
#include "mwd/gateway/frame_policy.hpp"
#include "mwd/gateway/gateway_config.hpp"
#include "mwd/gateway/latest_value.hpp"
#include "mwd/gateway/line_pacer.hpp"

namespace mwd::gateway {
namespace {

using namespace std::chrono_literals;
using std::chrono::nanoseconds;

transport::AttitudeMsg attitude(double inc, double az, double tf, std::uint32_t qc = 0) {
  transport::AttitudeMsg msg;
  msg.tool_id = "tool-1";
  msg.inclination_deg = inc;
  msg.azimuth_magnetic_deg = az;
  msg.toolface_deg = tf;
  msg.qc = qc;
  return msg;
}

class FramePolicyTest : public ::testing::Test {};

TEST_F(FramePolicyTest, frames_a_valid_attitude_as_the_paper_example) {
  // GIVEN the paper's example: 30.0 deg inclination, 89.4 azimuth, 132.1 toolface
  const FrameDecision decision = decide_frame(attitude(30.0, 89.4, 132.1), {});
  // THEN the frame is FF 03 00 08 94 13 21
  ASSERT_TRUE(decision.frame);
  const core::LegacyFrameBytes expected{0xFF, 0x03, 0x00, 0x08, 0x94, 0x13, 0x21};
  EXPECT_EQ(*decision.frame, expected);
  EXPECT_FALSE(decision.suspect);
}

TEST_F(FramePolicyTest, uses_the_configured_header) {
  FramePolicy policy;
  policy.header = 0xF7;
  const FrameDecision decision = decide_frame(attitude(1.0, 2.0, 3.0), policy);
  ASSERT_TRUE(decision.frame);
  EXPECT_EQ((*decision.frame)[0], 0xF7);
}

TEST_F(FramePolicyTest, never_frames_an_undefined_angle) {
  for (const auto& msg :
       {attitude(transport::kUndefined, 10, 10), attitude(10, transport::kUndefined, 10),
        attitude(10, 10, transport::kUndefined)}) {
    const FrameDecision decision = decide_frame(msg, {});
    EXPECT_FALSE(decision.frame);
    EXPECT_FALSE(decision.reason.empty());
  }
}

TEST_F(FramePolicyTest, never_frames_an_invalidating_qc_flag_even_with_angles_present) {
  // GIVEN angles that look fine but a flag that says the reading is invalid
  for (std::uint32_t flag :
       {core::kQcNonFinite, core::kQcInclinometerInconsistent, core::kQcInclinometerAlarm,
        core::kQcGravityOutOfRange, core::kQcMagnetometerSaturated, core::kQcFieldMissing,
        core::kQcAzimuthUndefined}) {
    const FrameDecision decision = decide_frame(attitude(10, 20, 30, flag), {});
    // THEN nothing is framed and the reason names the flag
    EXPECT_FALSE(decision.frame) << core::qc_to_string(flag);
    EXPECT_NE(decision.reason.find(core::qc_to_string(flag)), std::string::npos) << decision.reason;
  }
}

TEST_F(FramePolicyTest, undefined_flag_of_the_reported_toolface_kind_stops_the_frame) {
  // GIVEN a gravity toolface flagged undefined, and a magnetic one flagged undefined
  transport::AttitudeMsg gravity = attitude(10, 20, 30, core::kQcGravityToolfaceUndefined);
  gravity.toolface_kind = 0;
  transport::AttitudeMsg magnetic = attitude(1, 20, 30, core::kQcMagneticToolfaceUndefined);
  magnetic.toolface_kind = 1;
  EXPECT_FALSE(decide_frame(gravity, {}).frame);
  EXPECT_FALSE(decide_frame(magnetic, {}).frame);
  // BUT a magnetic toolface reported where the gravity one is undefined (near vertical) frames
  transport::AttitudeMsg near_vertical = attitude(0.5, 20, 30, core::kQcGravityToolfaceUndefined);
  near_vertical.toolface_kind = 1;
  EXPECT_TRUE(decide_frame(near_vertical, {}).frame);
}

TEST_F(FramePolicyTest, frames_suspect_magnetic_flags_unless_told_to_reject_them) {
  for (std::uint32_t flag : {core::kQcTotalFieldOutOfTolerance, core::kQcDipOutOfTolerance,
                             core::kQcHemisphereAmbiguous}) {
    const FrameDecision framed = decide_frame(attitude(10, 20, 30, flag), {});
    ASSERT_TRUE(framed.frame);
    EXPECT_TRUE(framed.suspect);
    FramePolicy strict;
    strict.reject_suspect = true;
    EXPECT_FALSE(decide_frame(attitude(10, 20, 30, flag), strict).frame);
  }
}

TEST_F(FramePolicyTest, unknown_qc_bits_count_as_invalid) {
  const FrameDecision decision = decide_frame(attitude(10, 20, 30, 1u << 20), {});
  EXPECT_FALSE(decision.frame);
  EXPECT_NE(decision.reason.find("unknown QC bits"), std::string::npos);
}

TEST_F(FramePolicyTest, refuses_values_the_codec_cannot_carry) {
  EXPECT_FALSE(decide_frame(attitude(180.5, 20, 30), {}).frame);
  EXPECT_FALSE(decide_frame(attitude(10, 360.0, 30), {}).frame);
  EXPECT_FALSE(decide_frame(attitude(10, 20, -1.0), {}).frame);
  FramePolicy bcd_header;
  bcd_header.header = 0x99;
  EXPECT_FALSE(decide_frame(attitude(10, 20, 30), bcd_header).frame);
}

TEST_F(FramePolicyTest, only_attitudes_older_than_max_age_are_too_old) {
  const std::int64_t now = 1'000'000'000'000;
  EXPECT_FALSE(too_old_to_frame({now - 1'999'000'000, now}, 2000ms));
  EXPECT_TRUE(too_old_to_frame({now - 2'001'000'000, now}, 2000ms));
  EXPECT_FALSE(too_old_to_frame({now + 5'000'000'000, now}, 2000ms));  // clock skew: not old
  EXPECT_FALSE(too_old_to_frame({0, now}, 0ms));                       // no limit
}

class LatestValueTest : public ::testing::Test {};

TEST_F(LatestValueTest, keeps_only_the_newest_and_counts_the_replaced) {
  LatestValue<int> slot;
  EXPECT_FALSE(slot.put(1));
  EXPECT_TRUE(slot.put(2));
  EXPECT_TRUE(slot.put(3));
  EXPECT_EQ(slot.take(), 3);
  EXPECT_FALSE(slot.take().has_value());
  EXPECT_FALSE(slot.put(4));  // the slot was empty: nothing replaced
  EXPECT_EQ(slot.superseded(), 2u);
}

class LinePacerTest : public ::testing::Test {};

TEST_F(LinePacerTest, interval_is_the_frame_time_or_the_slower_minimum) {
  serial::SerialPortConfig line;  // 9600 8N1
  EXPECT_EQ(frame_interval(line, 0ms).count(), 7291667);
  EXPECT_EQ(frame_interval(line, 100ms), nanoseconds(100ms));
  line.baud = 1200;
  EXPECT_EQ(frame_interval(line, 50ms).count(), 58333334);  // 70 bits at 1200: longer
}

TEST_F(LinePacerTest, first_frame_goes_at_once_then_one_per_interval) {
  LinePacer pacer(7ms);
  EXPECT_EQ(pacer.wait_at(nanoseconds(1000ms)), 0ns);
  pacer.sent_at(nanoseconds(1000ms));
  EXPECT_EQ(pacer.wait_at(nanoseconds(1002ms)), nanoseconds(5ms));
  EXPECT_EQ(pacer.wait_at(nanoseconds(1007ms)), 0ns);
}

TEST_F(LinePacerTest, a_late_frame_does_not_earn_a_burst) {
  // GIVEN a frame sent long after the previous interval ended
  LinePacer pacer(7ms);
  pacer.sent_at(nanoseconds(0));
  pacer.sent_at(nanoseconds(100ms));
  // THEN the next still waits a whole interval from the late one
  EXPECT_EQ(pacer.wait_at(nanoseconds(101ms)), nanoseconds(6ms));
}

// The writer loop of GatewayService on a fake clock: attitudes arrive every `arrival`, the
// line takes one frame per `interval`. Returns the values sent, in order.
struct Simulation {
  std::vector<int> sent;
  std::uint64_t superseded = 0;
};

Simulation simulate(nanoseconds interval, nanoseconds arrival, int arrivals) {
  LinePacer pacer(interval);
  LatestValue<int> slot;
  Simulation result;
  const nanoseconds step = 100us;
  const nanoseconds end = arrival * arrivals + interval * 2;
  int next_value = 0;
  for (nanoseconds now{0}; now <= end; now += step) {
    if (next_value < arrivals && now >= arrival * next_value) slot.put(next_value++);
    if (slot.has_value() && pacer.wait_at(now) == 0ns) {
      result.sent.push_back(*slot.take());
      pacer.sent_at(now);
    }
  }
  result.superseded = slot.superseded();
  return result;
}

TEST_F(LinePacerTest, fast_arrivals_send_the_newest_at_line_rate_without_backlog) {
  // GIVEN attitudes every 1 ms on a 9600-baud line (one frame per 7.29 ms), for 100 ms
  const Simulation sim = simulate(nanoseconds(7291667), 1ms, 100);
  // THEN one frame per interval goes out: 14 while values arrive (at 0, 7.3, ... 94.9 ms),
  // and one more at 102.1 ms carrying the last value, which arrived at 99 ms
  EXPECT_EQ(sim.sent.size(), 15u);
  // AND every frame but the first carries the newest value at its time, in order
  for (std::size_t i = 1; i < sim.sent.size(); ++i) EXPECT_GT(sim.sent[i], sim.sent[i - 1]);
  // AND the last value is sent (no value is held back for ever), nothing twice
  EXPECT_EQ(sim.sent.back(), 99);
  // AND every value not sent was superseded, none queued
  EXPECT_EQ(sim.sent.size() + sim.superseded, 100u);
}

TEST_F(LinePacerTest, slow_arrivals_send_each_value_once_and_nothing_in_between) {
  // GIVEN attitudes every 50 ms on a line that could take one per 7.29 ms
  const Simulation sim = simulate(nanoseconds(7291667), 50ms, 10);
  // THEN each is sent exactly once: no repeats fill the gaps
  EXPECT_EQ(sim.sent, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(sim.superseded, 0u);
}

class GatewayConfigTest : public ::testing::Test {};

TEST_F(GatewayConfigTest, reads_every_section) {
  const YAML::Node root = YAML::Load(R"(
log_level: debug
health_interval_ms: 500
bus: {domain_id: 7}
serial: {device: /dev/ttyUSB0, baud: 4800, parity: even, header: 0xF7, tool_id: tool-9,
         min_interval_ms: 100, reject_suspect: true, max_age_ms: 750}
log_store: {path: /var/lib/mwd/log.sqlite, batch_size: 32, flush_interval_ms: 50}
)");
  GatewayAppConfig config;
  const core::Status status = read_gateway_config(root, config, "gw.yaml");
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.log_level, "debug");
  EXPECT_EQ(config.health_interval, 500ms);
  EXPECT_EQ(config.gateway.line.device, "/dev/ttyUSB0");
  EXPECT_EQ(config.gateway.line.baud, 4800);
  EXPECT_EQ(config.gateway.line.parity, serial::Parity::kEven);
  EXPECT_EQ(config.gateway.header, 0xF7);
  EXPECT_EQ(config.gateway.tool_id, "tool-9");
  EXPECT_EQ(config.gateway.min_interval, 100ms);
  EXPECT_TRUE(config.gateway.reject_suspect);
  EXPECT_EQ(config.gateway.max_age, 750ms);
  EXPECT_EQ(config.log_store.path, "/var/lib/mwd/log.sqlite");
  EXPECT_EQ(config.log_writer.batch_size, 32u);
  EXPECT_EQ(config.log_writer.flush_interval, 50ms);
  EXPECT_TRUE(check_gateway_config(config).ok());
}

TEST_F(GatewayConfigTest, rejects_unknown_keys_and_bad_values_naming_them) {
  struct Case {
    const char* yaml;
    const char* expected;
  };
  for (const Case& c :
       {Case{"serial: {devcie: /dev/ttyS0}", "devcie"}, Case{"seriall: {}", "seriall"},
        Case{"serial: {baud: 9601}", "9601"}, Case{"serial: {header: 0x99}", "header"},
        Case{"serial: {header: FT}", "header"},
        Case{"serial: {min_interval_ms: -5}", "min_interval_ms"},
        Case{"log_store: {batch_size: 0}", "batch_size"},
        Case{"log_store: {path: [a, b]}", "log_store.path"}, Case{"serial: 5", "must be a map"}}) {
    GatewayAppConfig config;
    const core::Status status = read_gateway_config(YAML::Load(c.yaml), config, "gw.yaml");
    EXPECT_FALSE(status.ok()) << c.yaml;
    EXPECT_NE(status.message().find(c.expected), std::string::npos)
        << c.yaml << " -> " << status.message();
  }
}

TEST_F(GatewayConfigTest, start_needs_a_device_a_tool_and_a_log_store) {
  GatewayAppConfig config;
  EXPECT_EQ(config.gateway.tool_id, "tool-1");  // the acquisition's default tool
  EXPECT_NE(check_gateway_config(config).message().find("device"), std::string::npos);
  config.gateway.line.device = "/dev/ttyS0";
  EXPECT_NE(check_gateway_config(config).message().find("log store"), std::string::npos);
  config.log_store.path = "log.sqlite";
  EXPECT_TRUE(check_gateway_config(config).ok());
  config.gateway.tool_id.clear();
  EXPECT_NE(check_gateway_config(config).message().find("tool id"), std::string::npos);
}

}  // namespace
}  // namespace mwd::gateway
