// The acquisition's CAN output and the bridge, joined by a fake port: samples go through the
// frame layout and come back with their values, and every fault is counted, never joined.

#include "mwd/can_bridge/can_bridge.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include "fake_port.hpp"
#include "mwd/can/can_output_bus.hpp"
#include "mwd/can/sample_conversion.hpp"

namespace mwd::can_bridge {
namespace {

using can::CanOutputBus;
using can::CanSampleWriter;
using can::NodeMap;
using testing::CollectingWriter;
using testing::FakePort;

transport::RawSampleMsg sample(const std::string& tool, std::uint64_t sequence) {
  transport::RawSampleMsg m;
  m.tool_id = tool;
  m.sequence = sequence;
  m.t_sample_ns = 123;
  m.alpha_x_deg = 10.0 + 0.025 * static_cast<double>(sequence % 100);
  m.alpha_y_deg = -20.0 - 0.025 * static_cast<double>(sequence % 100);
  m.mag_counts = {static_cast<double>(100 + sequence), -200.0, 300.0};
  m.mag_counts_per_gauss = 970.0;
  m.temperature_c = 85.5;
  m.magnetometer_status = 0;
  return m;
}

NodeMap nodes(std::vector<std::pair<std::string, std::uint8_t>> pairs = {{"tool-1", 1}}) {
  auto map = NodeMap::from_pairs(pairs);
  EXPECT_TRUE(map.ok()) << map.status().message();
  return map.value();
}

class CanBridgeTest : public ::testing::Test {
 protected:
  // Sends the samples through the CAN output into `port`'s sent frames.
  std::vector<can::CanFrame> frames_of(const std::vector<transport::RawSampleMsg>& samples) {
    FakePort out;
    CanOutputBus bus(out, nodes({{"tool-1", 1}, {"tool-2", 2}}), nullptr);
    auto writer = bus.writer<transport::RawSampleMsg>();
    EXPECT_TRUE(writer.ok());
    for (const auto& s : samples) EXPECT_TRUE(writer.value()->write(s).ok());
    // The writer first announced both nodes (boot-up); the samples follow.
    EXPECT_GE(out.sent.size(), 2u);
    EXPECT_EQ(can::bootup_node_of(out.sent.at(0)), 1);
    EXPECT_EQ(can::bootup_node_of(out.sent.at(1)), 2);
    return {out.sent.begin() + 2, out.sent.end()};
  }

  // A bridge over a port that receives `frames`; runs until the script is used up.
  void run_bridge(const std::vector<can::CanFrame>& frames,
                  std::vector<std::pair<std::string, std::uint8_t>> map = {{"tool-1", 1}}) {
    auto port = std::make_unique<FakePort>();
    for (const auto& f : frames) port->push(f);
    port_ = port.get();
    auto opened = std::make_shared<std::unique_ptr<can::FramePort>>(std::move(port));
    make_bridge(map, [opened]() -> core::Result<std::unique_ptr<can::FramePort>> {
      if (!*opened) return core::Status{core::StatusCode::kIoError, "fake: opened once only"};
      return std::move(*opened);
    });
    drain();
  }

  void make_bridge(std::vector<std::pair<std::string, std::uint8_t>> map, PortOpener opener) {
    BridgeConfig config;
    config.nodes = nodes(std::move(map));
    config.reconnect_interval = std::chrono::milliseconds(1);
    auto made = CanBridge::create(config, std::move(opener), out_, &health_, nullptr);
    ASSERT_TRUE(made.ok()) << made.status().message();
    bridge_ = std::move(made).value();
  }

  void drain() {
    bridge_->step(std::chrono::milliseconds(0));  // connects
    while (port_ != nullptr && !port_->script.empty()) bridge_->step(std::chrono::milliseconds(0));
  }

  CollectingWriter<transport::RawSampleMsg> out_;
  CollectingWriter<transport::ServiceHealthMsg> health_;
  std::unique_ptr<CanBridge> bridge_;
  FakePort* port_ = nullptr;
};

TEST_F(CanBridgeTest, samples_sent_on_can_come_back_with_their_values) {
  // GIVEN three samples of tool-1 sent through the acquisition's CAN output
  const std::vector<transport::RawSampleMsg> sent = {sample("tool-1", 0), sample("tool-1", 1),
                                                     sample("tool-1", 2)};
  const auto frames = frames_of(sent);
  ASSERT_EQ(frames.size(), 9u);
  EXPECT_EQ(frames[0].id, 0x181u);
  EXPECT_EQ(frames[1].id, 0x281u);
  EXPECT_EQ(frames[2].id, 0x381u);
  // WHEN the bridge reads them
  run_bridge(frames);
  // THEN it publishes the three samples with the same values (exact: they are on the grid)
  ASSERT_EQ(out_.messages.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& got = out_.messages[i];
    EXPECT_EQ(got.tool_id, "tool-1");
    EXPECT_EQ(got.sequence, sent[i].sequence);
    EXPECT_NEAR(got.alpha_x_deg, sent[i].alpha_x_deg, 1e-9);
    EXPECT_NEAR(got.alpha_y_deg, sent[i].alpha_y_deg, 1e-9);
    EXPECT_EQ(got.mag_counts, sent[i].mag_counts);
    EXPECT_EQ(got.mag_counts_per_gauss, 970.0);
    EXPECT_NEAR(got.temperature_c, 85.5, 1e-9);
    EXPECT_EQ(got.t_sample_ns, 1000);  // the receive time, not the tool's clock
  }
  EXPECT_EQ(bridge_->counters().samples_published, 3u);
}

TEST_F(CanBridgeTest, output_rounds_to_the_frame_resolution) {
  // GIVEN a sample off the 0.025 deg and 1 count grid
  auto s = sample("tool-1", 0);
  s.alpha_x_deg = 10.0124;  // 400.496 LSB
  s.mag_counts = {100.4, -200.6, 300.0};
  run_bridge(frames_of({s}));
  // THEN the bridge gives the nearest grid values
  ASSERT_EQ(out_.messages.size(), 1u);
  EXPECT_NEAR(out_.messages[0].alpha_x_deg, 10.0, 1e-9);
  EXPECT_EQ(out_.messages[0].mag_counts, (std::array<double, 3>{100.0, -201.0, 300.0}));
}

TEST_F(CanBridgeTest, output_refuses_what_the_layout_cannot_carry) {
  FakePort out;
  CanOutputBus bus(out, nodes(), nullptr);
  auto writer = bus.writer<transport::RawSampleMsg>();
  ASSERT_TRUE(writer.ok());
  auto unknown = sample("tool-9", 0);
  auto accel = sample("tool-1", 0);
  accel.gravity_sensor = transport::GravitySensor::kAccelerometer;
  auto odd_gain = sample("tool-1", 0);
  odd_gain.mag_counts_per_gauss = 1000.0;
  auto nan_angle = sample("tool-1", 0);
  nan_angle.alpha_x_deg = std::nan("");
  auto huge_count = sample("tool-1", 0);
  huge_count.mag_counts[1] = 40000.0;
  for (const auto& bad : {unknown, accel, odd_gain, nan_angle, huge_count}) {
    const core::Status st = writer.value()->write(bad);
    EXPECT_EQ(st.code(), core::StatusCode::kInvalidArgument) << st.message();
  }
  EXPECT_EQ(out.sent.size(), 1u);  // the boot-up frame only: nothing half-sent
}

// Expects `made` to be the bus's refusal of `topic` in `direction` ("write" or "read").
template <typename Made>
void expect_not_carried(const Made& made, const std::string& topic, const std::string& direction) {
  ASSERT_FALSE(made.ok()) << topic;
  EXPECT_EQ(made.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(made.status().message(), "the CAN output does not " + direction + " topic " + topic);
}

template <typename Msg>
void expect_cannot_read(transport::MessageBus& bus) {
  EXPECT_FALSE(bus.subscribes<Msg>());
  expect_not_carried(bus.subscribe<Msg>([](const Msg&, const transport::ReceiveInfo&) {}),
                     transport::TopicOf<Msg>::kName, "read");
}

TEST_F(CanBridgeTest, output_carries_raw_samples_and_health_only_and_refuses_the_rest) {
  // GIVEN the CAN output
  FakePort out;
  CanOutputBus bus(out, nodes(), nullptr);
  // THEN it writes raw samples (as frames) and health (to the log)
  EXPECT_TRUE(bus.publishes<transport::RawSampleMsg>());
  EXPECT_TRUE(bus.publishes<transport::ServiceHealthMsg>());
  EXPECT_TRUE(bus.writer<transport::ServiceHealthMsg>().ok());
  // AND refuses, naming the topic, every other writer and every subscription
  EXPECT_FALSE(bus.publishes<transport::AttitudeMsg>());
  expect_not_carried(bus.writer<transport::AttitudeMsg>(), "mwd/attitude", "write");
  expect_not_carried(bus.writer<transport::MagCalibrationMsg>(), "mwd/mag_calibration", "write");
  expect_not_carried(bus.writer<transport::SurveyStationMsg>(), "mwd/survey_station", "write");
  expect_not_carried(bus.writer<transport::RigDepthMsg>(), "mwd/rig_depth", "write");
  expect_cannot_read<transport::RawSampleMsg>(bus);
  expect_cannot_read<transport::AttitudeMsg>(bus);
  expect_cannot_read<transport::MagCalibrationMsg>(bus);
  expect_cannot_read<transport::SurveyStationMsg>(bus);
  expect_cannot_read<transport::ServiceHealthMsg>(bus);
  expect_cannot_read<transport::RigDepthMsg>(bus);
  // AND no refusal sent anything
  EXPECT_TRUE(out.sent.empty());
}

TEST_F(CanBridgeTest, a_tool_restart_keeps_the_published_sequence_increasing) {
  // GIVEN samples 0..2 of a tool, then the tool restarts (boot-up) and sends 0..1 again
  auto first = frames_of({sample("tool-1", 0), sample("tool-1", 1), sample("tool-1", 2)});
  auto again = frames_of({sample("tool-1", 0), sample("tool-1", 1)});
  first.push_back(can::bootup_frame(1));
  first.insert(first.end(), again.begin(), again.end());
  // WHEN the bridge reads it all
  run_bridge(first);
  // THEN five samples come out, numbered 0..4, and the restart is counted
  ASSERT_EQ(out_.messages.size(), 5u);
  for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(out_.messages[i].sequence, i);
  EXPECT_EQ(out_.messages[3].mag_counts[0], 100.0);  // the restarted tool's sample 0
  EXPECT_EQ(bridge_->counters().tool_restarts, 1u);
  EXPECT_EQ(bridge_->reassembly().late_frames, 0u);
}

TEST_F(CanBridgeTest, the_sender_counts_the_controllers_error_frames) {
  FakePort out;
  CanSampleWriter writer(out, nodes(), nullptr);
  out.push_error(CAN_ERR_BUSOFF);
  out.push_error(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  EXPECT_TRUE(writer.write(sample("tool-1", 0)).ok());
  EXPECT_EQ(writer.counters().error_frames, 2u);
  EXPECT_EQ(writer.counters().bus_off, 1u);
  EXPECT_EQ(out.sent.size(), 3u);  // the sample still went to the port
}

TEST_F(CanBridgeTest, a_send_failure_leaves_a_sample_the_bridge_drops) {
  // GIVEN a port that takes only the first frame of the second sample
  FakePort out;
  out.fail_sends_after(5);  // the boot-up frame, sample 0, one frame of sample 1
  CanOutputBus bus(out, nodes(), nullptr);
  auto writer = bus.writer<transport::RawSampleMsg>();
  ASSERT_TRUE(writer.ok());
  EXPECT_TRUE(writer.value()->write(sample("tool-1", 0)).ok());
  EXPECT_EQ(writer.value()->write(sample("tool-1", 1)).code(), core::StatusCode::kIoError);
  out.fail_sends_after(-1);
  EXPECT_TRUE(writer.value()->write(sample("tool-1", 2)).ok());
  // WHEN the bridge reads what went out
  run_bridge(out.sent);  // (the boot-up frame first: a restart of a node not yet seen)
  // THEN samples 0 and 2 are published, 1 is dropped and counted, never joined with 2
  ASSERT_EQ(out_.messages.size(), 2u);
  EXPECT_EQ(out_.messages[0].sequence, 0u);
  EXPECT_EQ(out_.messages[1].sequence, 2u);
  EXPECT_EQ(out_.messages[1].mag_counts[0], 102.0);
  EXPECT_EQ(bridge_->reassembly().incomplete_samples_dropped, 1u);
}

TEST_F(CanBridgeTest, a_whole_missing_sample_is_counted_as_a_gap) {
  auto frames = frames_of(
      {sample("tool-1", 0), sample("tool-1", 1), sample("tool-1", 2), sample("tool-1", 3)});
  frames.erase(frames.begin() + 3, frames.begin() + 9);  // samples 1 and 2 never arrive
  run_bridge(frames);
  ASSERT_EQ(out_.messages.size(), 2u);
  EXPECT_EQ(bridge_->counters().sequence_gaps, 2u);
}

TEST_F(CanBridgeTest, duplicated_and_reordered_frames_give_each_sample_once) {
  auto f = frames_of({sample("tool-1", 0), sample("tool-1", 1)});
  // 0a 1a 0b 0c 0c 1b 1c : sample 0's last two frames after a frame of sample 1, one twice
  run_bridge({f[0], f[3], f[1], f[2], f[2], f[4], f[5]});
  ASSERT_EQ(out_.messages.size(), 2u);
  EXPECT_EQ(out_.messages[0].sequence, 0u);
  EXPECT_EQ(out_.messages[1].sequence, 1u);
  EXPECT_EQ(out_.messages[1].mag_counts[0], 101.0);
  EXPECT_EQ(bridge_->reassembly().duplicate_frames, 1u);
  EXPECT_GE(bridge_->reassembly().out_of_order_frames, 1u);
}

TEST_F(CanBridgeTest, unknown_ids_wrong_dlc_and_extended_frames_are_counted) {
  auto f = frames_of({sample("tool-1", 0), sample("tool-2", 0)});  // tool-2 is not read
  can::CanFrame short_frame = f[1];
  short_frame.dlc = 6;
  can::CanFrame other_device{0x701, 1, {0x05}};  // a CANopen heartbeat of another node
  run_bridge({f[0], short_frame, other_device, f[3], f[1], f[2]});
  ASSERT_EQ(out_.messages.size(), 1u);
  EXPECT_EQ(bridge_->reassembly().wrong_dlc_frames, 1u);
  EXPECT_EQ(bridge_->reassembly().unknown_id_frames, 2u);  // the heartbeat and tool-2's frame
  // An extended-id frame is not ours either.
  can::ReceivedFrame extended;
  extended.frame = f[0];
  extended.extended_id = true;
  port_->script.push_back({extended, false});
  drain();
  EXPECT_EQ(bridge_->counters().not_classic_frames, 1u);
  EXPECT_EQ(out_.messages.size(), 1u);
}

TEST_F(CanBridgeTest, error_frames_are_counted_by_kind) {
  run_bridge({});
  port_->push_error(CAN_ERR_BUSOFF);
  port_->push_error(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  port_->push_error(CAN_ERR_RESTARTED);
  port_->push_error(CAN_ERR_ACK);
  drain();
  EXPECT_EQ(bridge_->counters().error_frames, 4u);
  EXPECT_EQ(bridge_->counters().bus_off, 1u);
  EXPECT_EQ(bridge_->counters().error_passive, 1u);
  EXPECT_EQ(bridge_->counters().controller_restarts, 1u);
  bridge_->publish_health(42);
  ASSERT_EQ(health_.messages.size(), 1u);
  EXPECT_NE(health_.messages[0].detail.find("bus_off=1"), std::string::npos)
      << health_.messages[0].detail;
}

TEST_F(CanBridgeTest, a_failed_port_is_reopened_and_reading_goes_on) {
  // GIVEN a port that fails after sample 0, an interface that stays down for two attempts,
  // then a new port with sample 1
  const auto f = frames_of({sample("tool-1", 0), sample("tool-1", 1)});
  int attempts = 0;
  make_bridge({{"tool-1", 1}}, [&]() -> core::Result<std::unique_ptr<can::FramePort>> {
    ++attempts;
    auto port = std::make_unique<FakePort>();
    if (attempts == 1) {
      for (int i = 0; i < 3; ++i) port->push(f[static_cast<std::size_t>(i)]);
      port->push_failure();
    } else if (attempts <= 3) {
      return core::Status{core::StatusCode::kIoError, "CAN interface vcan0 is down"};
    } else {
      for (int i = 3; i < 6; ++i) port->push(f[static_cast<std::size_t>(i)]);
    }
    return std::unique_ptr<can::FramePort>(std::move(port));
  });
  // WHEN the bridge steps until both samples are out (bounded)
  for (int i = 0; i < 2000 && out_.messages.size() < 2; ++i) {
    bridge_->step(std::chrono::milliseconds(0));
  }
  // THEN it read both, counted the failure and one reconnect after the down attempts
  ASSERT_EQ(out_.messages.size(), 2u);
  EXPECT_EQ(out_.messages[1].sequence, 1u);
  EXPECT_EQ(bridge_->counters().port_failures, 1u);
  EXPECT_EQ(bridge_->counters().reconnects, 1u);
  EXPECT_EQ(attempts, 4);
  EXPECT_TRUE(bridge_->connected());
}

TEST_F(CanBridgeTest, refuses_an_empty_node_map) {
  BridgeConfig config;
  auto made = CanBridge::create(config, nullptr, out_, nullptr, nullptr);
  EXPECT_EQ(made.status().code(), core::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mwd::can_bridge
