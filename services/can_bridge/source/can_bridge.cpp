#include "mwd/can_bridge/can_bridge.hpp"

#include <thread>

#include <spdlog/sinks/null_sink.h>

#include "mwd/can/sample_conversion.hpp"

namespace mwd::can_bridge {
namespace {

// Log the 1st, 10th, 100th, ... and then every 1000th occurrence of a repeated problem.
bool worth_logging(std::uint64_t count) {
  if (count >= 1000) return count % 1000 == 0;
  for (std::uint64_t n = 1; n <= count; n *= 10) {
    if (n == count) return true;
  }
  return false;
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void add_counter(can::PortCounters& into, const can::PortCounters& from) {
  into.frames_sent += from.frames_sent;
  into.send_retries += from.send_retries;
  into.send_failures += from.send_failures;
  into.kernel_rx_dropped += from.kernel_rx_dropped;
}

}  // namespace

core::Result<std::unique_ptr<CanBridge>> CanBridge::create(
    BridgeConfig config, PortOpener open_port, transport::Writer<transport::RawSampleMsg>& out,
    transport::Writer<transport::ServiceHealthMsg>* health,
    std::shared_ptr<spdlog::logger> logger) {
  if (config.nodes.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "the bridge has no CAN nodes to read"};
  }
  can::ReassemblerConfig reassembly;
  reassembly.node_ids = config.nodes.node_ids();
  reassembly.reorder_window = config.reorder_window;
  auto reassembler = can::Reassembler::create(reassembly);
  if (!reassembler.ok()) return reassembler.status();
  return std::unique_ptr<CanBridge>(new CanBridge(std::move(config), std::move(open_port),
                                                  std::move(reassembler).value(), out, health,
                                                  std::move(logger)));
}

CanBridge::CanBridge(BridgeConfig config, PortOpener open_port, can::Reassembler reassembler,
                     transport::Writer<transport::RawSampleMsg>& out,
                     transport::Writer<transport::ServiceHealthMsg>* health,
                     std::shared_ptr<spdlog::logger> logger)
    : config_(std::move(config)),
      open_port_(std::move(open_port)),
      reassembler_(std::move(reassembler)),
      out_(out),
      health_(health),
      logger_(logger ? std::move(logger)
                     : std::make_shared<spdlog::logger>(
                           "mwd-can-bridge", std::make_shared<spdlog::sinks::null_sink_mt>())) {}

can::PortCounters CanBridge::port_counters() const {
  can::PortCounters total = closed_port_counters_;
  if (port_) add_counter(total, port_->counters());
  return total;
}

void CanBridge::try_connect() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_connect_attempt_) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        next_connect_attempt_ - now, std::chrono::milliseconds(100)));
    return;
  }
  next_connect_attempt_ = now + config_.reconnect_interval;
  auto opened = open_port_();
  if (!opened.ok()) {
    // Said once per distinct reason, not every attempt.
    if (opened.status().message() != last_connect_error_) {
      last_connect_error_ = opened.status().message();
      logger_->error("CAN port not available, retrying every {} ms: {}",
                     config_.reconnect_interval.count(), last_connect_error_);
    }
    return;
  }
  port_ = std::move(opened).value();
  last_connect_error_.clear();
  if (ever_connected_) {
    ++counters_.reconnects;
    logger_->info("CAN port open again (reconnect {})", counters_.reconnects);
  } else {
    logger_->info("CAN port open");
  }
  ever_connected_ = true;
}

void CanBridge::step(std::chrono::milliseconds timeout) {
  if (!port_) {
    try_connect();
    return;
  }
  auto received = port_->receive(timeout);
  if (!received.ok()) {
    ++counters_.port_failures;
    logger_->error("CAN port failed ({} so far), closing it to reconnect: {}",
                   counters_.port_failures, received.status().message());
    add_counter(closed_port_counters_, port_->counters());
    port_.reset();
    next_connect_attempt_ = std::chrono::steady_clock::now() + config_.reconnect_interval;
    return;
  }
  if (received.value()) handle(*received.value());
}

void CanBridge::handle(const can::ReceivedFrame& received) {
  if (received.error) {
    handle_error_frame(*received.error);
    return;
  }
  if (!received.frame) return;
  if (received.extended_id || received.remote_request) {
    ++counters_.not_classic_frames;
    if (worth_logging(counters_.not_classic_frames)) {
      logger_->warn("ignored {} extended-id or remote frame(s), e.g. id 0x{:X}",
                    counters_.not_classic_frames, received.frame->id);
    }
    return;
  }
  if (const auto node = can::bootup_node_of(*received.frame);
      node && config_.nodes.tool_of(*node)) {
    // The tool restarted: its wire sequence starts again, ours goes on.
    ++counters_.tool_restarts;
    (void)reassembler_.restart_node(*node);
    logger_->info("tool {} (node {}) announced a restart", *config_.nodes.tool_of(*node), *node);
    return;
  }
  const can::ReassemblyCounters before = reassembler_.counters();
  std::optional<can::CanSample> sample = reassembler_.push(*received.frame);
  const can::ReassemblyCounters& after = reassembler_.counters();
  const std::uint64_t rejected_before =
      before.incomplete_samples_dropped + before.duplicate_frames + before.late_frames +
      before.unknown_id_frames + before.wrong_dlc_frames + before.malformed_frames;
  const std::uint64_t rejected_after = after.incomplete_samples_dropped + after.duplicate_frames +
                                       after.late_frames + after.unknown_id_frames +
                                       after.wrong_dlc_frames + after.malformed_frames;
  if (rejected_after > rejected_before && worth_logging(rejected_after)) {
    logger_->warn(
        "CAN frames not used so far: {} incomplete samples, {} duplicate, {} late, {} unknown id, "
        "{} wrong DLC, {} malformed (latest: id 0x{:03X} dlc {})",
        after.incomplete_samples_dropped, after.duplicate_frames, after.late_frames,
        after.unknown_id_frames, after.wrong_dlc_frames, after.malformed_frames, received.frame->id,
        received.frame->dlc);
  }
  if (sample) publish(*sample, received.receive_time_ns);
}

void CanBridge::handle_error_frame(const can::BusError& error) {
  ++counters_.error_frames;
  if (error.bus_off()) {
    ++counters_.bus_off;
    logger_->error("CAN bus-off: the controller stopped sending and receiving ({} so far)",
                   counters_.bus_off);
  }
  if (error.error_passive()) {
    ++counters_.error_passive;
    logger_->error("CAN controller error-passive ({} so far)", counters_.error_passive);
  }
  if (error.restarted()) {
    ++counters_.controller_restarts;
    logger_->info("CAN controller restarted after bus-off ({} so far)",
                  counters_.controller_restarts);
  }
  if (!error.bus_off() && !error.error_passive() && !error.restarted() &&
      worth_logging(counters_.error_frames)) {
    logger_->warn("CAN error frame class 0x{:X} ({} error frames so far)", error.error_class,
                  counters_.error_frames);
  }
}

void CanBridge::publish(const can::CanSample& sample, std::int64_t receive_time_ns) {
  const auto tool = config_.nodes.tool_of(sample.node_id);
  if (!tool) return;  // the reassembler only takes configured nodes
  if (auto last = last_sequence_.find(sample.node_id);
      last != last_sequence_.end() && sample.sequence > last->second + 1) {
    counters_.sequence_gaps += sample.sequence - last->second - 1;
  }
  last_sequence_[sample.node_id] = sample.sequence;
  const transport::RawSampleMsg message = can::to_raw_sample(sample, *tool, receive_time_ns);
  if (core::Status written = out_.write(message); !written.ok()) {
    ++counters_.publish_failures;
    if (worth_logging(counters_.publish_failures)) {
      logger_->warn("tool {} sample {} not published ({} so far): {}", *tool, sample.sequence,
                    counters_.publish_failures, written.message());
    }
    return;
  }
  ++counters_.samples_published;
}

std::string CanBridge::health_detail() const {
  const can::ReassemblyCounters& r = reassembler_.counters();
  const can::PortCounters p = port_counters();
  const BridgeCounters& c = counters_;
  return "connected=" + std::to_string(connected() ? 1 : 0) +
         " frames=" + std::to_string(r.frames_received) +
         " incomplete=" + std::to_string(r.incomplete_samples_dropped) +
         " duplicate=" + std::to_string(r.duplicate_frames) +
         " out_of_order=" + std::to_string(r.out_of_order_frames) +
         " late=" + std::to_string(r.late_frames) +
         " unknown_id=" + std::to_string(r.unknown_id_frames) +
         " wrong_dlc=" + std::to_string(r.wrong_dlc_frames) +
         " malformed=" + std::to_string(r.malformed_frames) +
         " sequence_gaps=" + std::to_string(c.sequence_gaps) +
         " not_classic=" + std::to_string(c.not_classic_frames) +
         " error_frames=" + std::to_string(c.error_frames) +
         " bus_off=" + std::to_string(c.bus_off) +
         " error_passive=" + std::to_string(c.error_passive) +
         " restarts=" + std::to_string(c.controller_restarts) +
         " tool_restarts=" + std::to_string(c.tool_restarts) +
         " port_failures=" + std::to_string(c.port_failures) +
         " reconnects=" + std::to_string(c.reconnects) +
         " kernel_rx_dropped=" + std::to_string(p.kernel_rx_dropped) +
         " publish_failures=" + std::to_string(c.publish_failures);
}

void CanBridge::publish_health(std::int64_t now_ns) {
  if (!health_) return;
  transport::ServiceHealthMsg health;
  health.service = config_.service_name;
  health.t_report_ns = now_ns;
  const can::ReassemblyCounters& r = reassembler_.counters();
  health.samples_received = r.samples_emitted;
  health.samples_rejected = r.incomplete_samples_dropped + counters_.publish_failures;
  health.solutions_published = counters_.samples_published;
  health.detail = health_detail();
  if (core::Status written = health_->write(health); !written.ok()) {
    logger_->warn("health report not published: {}", written.message());
  }
}

void CanBridge::run(const std::function<bool()>& stop_requested) {
  auto next_health = std::chrono::steady_clock::now() + config_.health_interval;
  while (!(stop_requested && stop_requested())) {
    step(std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_health) {
      publish_health(wall_ns());
      next_health = now + config_.health_interval;
    }
  }
  publish_health(wall_ns());
  logger_->info("stopped: {} samples published; {}", counters_.samples_published, health_detail());
}

}  // namespace mwd::can_bridge
