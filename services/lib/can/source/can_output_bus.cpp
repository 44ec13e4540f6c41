#include "mwd/can/can_output_bus.hpp"

#include "mwd/can/sample_conversion.hpp"

namespace mwd::can {
namespace {

// Health of a CAN-only tool: to the service log, since the bus carries samples only.
class LoggedHealthWriter final : public transport::Writer<transport::ServiceHealthMsg> {
 public:
  explicit LoggedHealthWriter(std::shared_ptr<spdlog::logger> logger)
      : logger_(std::move(logger)) {}
  core::Status write(const transport::ServiceHealthMsg& h) override {
    if (logger_) {
      logger_->info("health: read {} rejected {} sent {} ({})", h.samples_received,
                    h.samples_rejected, h.solutions_published, h.detail);
    }
    return {};
  }
  int matched_readers() const override { return 0; }
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }

 private:
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace

void CanSampleWriter::take_error_frames() {
  // Bounded: a flood of error frames must not stall the sample rate.
  for (int i = 0; i < 16; ++i) {
    auto received = port_.receive(std::chrono::milliseconds(0));
    if (!received.ok() || !received.value()) return;
    if (!received.value()->error) continue;
    const can::BusError& error = *received.value()->error;
    ++counters_.error_frames;
    if (error.bus_off()) ++counters_.bus_off;
    if (logger_ && (error.bus_off() || error.error_passive())) {
      logger_->error("CAN controller {} ({} error frames so far): samples cannot go out",
                     error.bus_off() ? "bus-off" : "error-passive", counters_.error_frames);
    } else if (logger_ && error.restarted()) {
      logger_->info("CAN controller restarted after bus-off");
    }
  }
}

core::Status CanSampleWriter::write(const transport::RawSampleMsg& message) {
  take_error_frames();
  const auto node = nodes_.node_of(message.tool_id);
  if (!node) {
    ++counters_.samples_refused;
    return {core::StatusCode::kInvalidArgument,
            "tool " + message.tool_id + " has no CAN node id in the node map"};
  }
  auto sample = to_can_sample(message, *node);
  if (!sample.ok()) {
    ++counters_.samples_refused;
    return sample.status();
  }
  auto frames = can::encode_sample(sample.value());
  if (!frames.ok()) {
    ++counters_.samples_refused;
    return frames.status();
  }
  for (const can::CanFrame& frame : frames.value()) {
    if (core::Status sent = port_.send(frame); !sent.ok()) {
      // The frames already sent make an incomplete sample the receiver drops and counts.
      ++counters_.send_failures;
      return sent;
    }
  }
  ++counters_.samples_sent;
  return {};
}

class CanOutputBus::SamplePublisher final : public transport::Publisher<transport::RawSampleMsg> {
 public:
  SamplePublisher(can::FramePort& port, NodeMap nodes, std::shared_ptr<spdlog::logger> logger)
      : port_(port), nodes_(std::move(nodes)), logger_(std::move(logger)) {}

  core::Result<std::unique_ptr<transport::Writer<transport::RawSampleMsg>>> make_writer() override {
    // A CANopen device announces itself when it starts, so a receiver restarts its sequence.
    for (std::uint8_t node : nodes_.node_ids()) {
      if (core::Status sent = port_.send(can::bootup_frame(node)); !sent.ok()) return sent;
    }
    return std::unique_ptr<transport::Writer<transport::RawSampleMsg>>(
        new CanSampleWriter(port_, nodes_, logger_));
  }

 private:
  can::FramePort& port_;
  NodeMap nodes_;
  std::shared_ptr<spdlog::logger> logger_;
};

class CanOutputBus::HealthPublisher final
    : public transport::Publisher<transport::ServiceHealthMsg> {
 public:
  explicit HealthPublisher(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}
  core::Result<std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>>> make_writer()
      override {
    return std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>>(
        new LoggedHealthWriter(logger_));
  }

 private:
  std::shared_ptr<spdlog::logger> logger_;
};

CanOutputBus::CanOutputBus(can::FramePort& port, NodeMap nodes,
                           std::shared_ptr<spdlog::logger> logger)
    : MessageBus("the CAN output"),
      samples_(std::make_unique<SamplePublisher>(port, std::move(nodes), logger)),
      health_(std::make_unique<HealthPublisher>(std::move(logger))) {
  add_publisher(*samples_);
  add_publisher(*health_);
}

CanOutputBus::~CanOutputBus() = default;

}  // namespace mwd::can
