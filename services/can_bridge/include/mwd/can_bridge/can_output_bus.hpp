#pragma once
// The acquisition's CAN output: a MessageBus whose raw-sample writer puts each sample on the
// CAN bus as three frames (docs/CAN.md). A downhole tool on CAN has no DDS, so health reports
// go to the service log, and the bus has nothing to subscribe to.
//
// Creating the raw-sample writer sends every node's boot-up frame (the tool started). Error
// frames the port receives (the sender enables them) are counted on each write; bus-off and
// error-passive are logged as errors.
//
// What can fail: raw_sample_writer() fails (kIoError) when a boot-up frame cannot be sent;
// the raw-sample writer refuses (kInvalidArgument) a tool that has no node id
// and a sample the layout cannot carry (sample_conversion.hpp), and fails (kIoError) when the
// port cannot send: a frame that was not sent ends the sample, and the sample counts as not
// published. Subscriptions and the other writers fail with kInvalidArgument.

#include <memory>

#include <spdlog/logger.h>

#include "mwd/can/frame_port.hpp"
#include "mwd/can_bridge/node_map.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::can_bridge {

struct CanWriterCounters {
  std::uint64_t samples_sent = 0;
  std::uint64_t samples_refused = 0;  // no node id, or the layout cannot carry the sample
  std::uint64_t send_failures = 0;    // a frame the port could not send
  std::uint64_t error_frames = 0;     // the controller's error frames seen while sending
  std::uint64_t bus_off = 0;          // of which bus-off: nothing goes out until it recovers
};

class CanSampleWriter final : public transport::Writer<transport::RawSampleMsg> {
 public:
  // logger may be null.
  CanSampleWriter(can::FramePort& port, NodeMap nodes,
                  std::shared_ptr<spdlog::logger> logger = nullptr)
      : port_(port), nodes_(std::move(nodes)), logger_(std::move(logger)) {}
  core::Status write(const transport::RawSampleMsg& message) override;
  // A CAN bus has no discovery: every node on it hears the frames. Reported as one reader so
  // a publisher that waits for readers does not wait.
  int matched_readers() const override { return 1; }
  // A frame the socket took is the kernel's to send; there is no end-to-end acknowledgment.
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }
  const CanWriterCounters& counters() const { return counters_; }

 private:
  // The port's error frames (a sender asks for them, not for data): counted, bus-off logged.
  void take_error_frames();

  can::FramePort& port_;
  NodeMap nodes_;
  std::shared_ptr<spdlog::logger> logger_;
  CanWriterCounters counters_;
};

class CanOutputBus final : public transport::MessageBus {
 public:
  // The port is not owned; logger may be null.
  CanOutputBus(can::FramePort& port, NodeMap nodes, std::shared_ptr<spdlog::logger> logger)
      : port_(port), nodes_(std::move(nodes)), logger_(std::move(logger)) {}

  core::Result<std::unique_ptr<transport::Writer<transport::RawSampleMsg>>> raw_sample_writer()
      override;
  core::Result<std::unique_ptr<transport::Writer<transport::AttitudeMsg>>> attitude_writer()
      override;
  core::Result<std::unique_ptr<transport::Writer<transport::MagCalibrationMsg>>>
  calibration_writer() override;
  core::Result<std::unique_ptr<transport::Writer<transport::SurveyStationMsg>>>
  survey_station_writer() override;
  core::Result<std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>>> health_writer()
      override;
  core::Result<std::unique_ptr<transport::Writer<transport::RigDepthMsg>>> rig_depth_writer()
      override;

  core::Result<std::unique_ptr<transport::Subscription>> subscribe_raw_samples(
      transport::Handler<transport::RawSampleMsg>) override;
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_attitude(
      transport::Handler<transport::AttitudeMsg>) override;
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_calibrations(
      transport::Handler<transport::MagCalibrationMsg>) override;
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_survey_stations(
      transport::Handler<transport::SurveyStationMsg>) override;
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_health(
      transport::Handler<transport::ServiceHealthMsg>) override;
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_rig_depth(
      transport::Handler<transport::RigDepthMsg>) override;

 private:
  can::FramePort& port_;
  NodeMap nodes_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace mwd::can_bridge
