#pragma once
// The acquisition's CAN output: a MessageBus whose raw-sample writer puts each sample on the
// CAN bus as three frames (docs/CAN.md). A downhole tool on CAN has no DDS, so health reports
// go to the service log. It carries nothing else: no other topic, no subscriptions.
//
// Creating the raw-sample writer sends every node's boot-up frame (the tool started). Error
// frames the port receives (the sender enables them) are counted on each write; bus-off and
// error-passive are logged as errors.
//
// What can fail: writer<RawSampleMsg>() fails (kIoError) when a boot-up frame cannot be sent;
// the raw-sample writer refuses (kInvalidArgument) a tool that has no node id
// and a sample the layout cannot carry (sample_conversion.hpp), and fails (kIoError) when the
// port cannot send: a frame that was not sent ends the sample, and the sample counts as not
// published. Any other topic, and every subscription, fails with kInvalidArgument (the
// MessageBus's "does not carry").

#include <memory>

#include <spdlog/logger.h>

#include "mwd/can/frame_port.hpp"
#include "mwd/can/node_map.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::can {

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

// Carries two topics, writing only: raw samples (as frames) and health (to the log).
class CanOutputBus final : public transport::MessageBus {
 public:
  // The port is not owned; logger may be null.
  CanOutputBus(can::FramePort& port, NodeMap nodes, std::shared_ptr<spdlog::logger> logger);
  ~CanOutputBus() override;

 private:
  class SamplePublisher;
  class HealthPublisher;
  std::unique_ptr<SamplePublisher> samples_;
  std::unique_ptr<HealthPublisher> health_;
};

}  // namespace mwd::can
