#pragma once
// The CAN-to-DDS bridge: reads frames from a port, reassembles samples (can::Reassembler) and
// publishes each as a RawSampleMsg on the rig's raw-sample writer, so the solver does not care
// which bus a sample came by.
//
// It survives and reports, never joins halves of two samples:
// - a missing, duplicated, reordered, late, unknown-id, wrong-DLC or malformed frame: counted
//   by the reassembler under its reason (docs/CAN.md); a sample with a missing frame is dropped;
// - whole samples missing (a gap in a node's sequence): counted as sequence gaps;
// - a tool's boot-up frame (it restarted, its wire sequence starts again): the node's
//   sequence is restarted in the reassembler, so the published sequence goes on increasing;
// - error frames: counted by kind; bus-off and error-passive are logged as errors, a controller
//   restart as a recovery;
// - the port failing (interface down, removed): the port is closed and reopened every
//   `reconnect_interval` until it works again; each loss and recovery is logged and counted.
//
// What can fail: create() refuses (kInvalidArgument) an empty node map and a bad reorder
// window. run() returns only when stopped; it never fails on bus trouble.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "mwd/can/frame_port.hpp"
#include "mwd/can/node_map.hpp"
#include "mwd/can/reassembler.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::can_bridge {

struct BridgeConfig {
  can::NodeMap nodes;
  std::uint32_t reorder_window = 2;
  std::chrono::milliseconds reconnect_interval{500};
  std::chrono::milliseconds health_interval{5000};
  std::string service_name = "mwd-can-bridge";
};

struct BridgeCounters {
  std::uint64_t samples_published = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t sequence_gaps = 0;  // samples never seen at all (a jump in a node's sequence)
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t controller_restarts = 0;
  std::uint64_t tool_restarts = 0;       // boot-up frames of a configured node
  std::uint64_t not_classic_frames = 0;  // extended-id or remote frames
  std::uint64_t port_failures = 0;       // the port failed (interface down or gone)
  std::uint64_t reconnects = 0;          // the port was opened again after a failure
};

using PortOpener = std::function<core::Result<std::unique_ptr<can::FramePort>>()>;

class CanBridge {
 public:
  // The writers are not owned; health may be null. logger may be null.
  static core::Result<std::unique_ptr<CanBridge>> create(
      BridgeConfig config, PortOpener open_port, transport::Writer<transport::RawSampleMsg>& out,
      transport::Writer<transport::ServiceHealthMsg>* health,
      std::shared_ptr<spdlog::logger> logger);

  // Runs until stop_requested() returns true (asked at least every 100 ms).
  void run(const std::function<bool()>& stop_requested);

  // One step, for tests and run(): waits up to `timeout` for one frame and handles it, or
  // handles a port failure / reconnect attempt.
  void step(std::chrono::milliseconds timeout);
  void publish_health(std::int64_t now_ns);

  bool connected() const { return port_ != nullptr; }
  const BridgeCounters& counters() const { return counters_; }
  const can::ReassemblyCounters& reassembly() const { return reassembler_.counters(); }
  can::PortCounters port_counters() const;
  std::string health_detail() const;

 private:
  CanBridge(BridgeConfig config, PortOpener open_port, can::Reassembler reassembler,
            transport::Writer<transport::RawSampleMsg>& out,
            transport::Writer<transport::ServiceHealthMsg>* health,
            std::shared_ptr<spdlog::logger> logger);
  void try_connect();
  void handle(const can::ReceivedFrame& received);
  void handle_error_frame(const can::BusError& error);
  void publish(const can::CanSample& sample, std::int64_t receive_time_ns);

  BridgeConfig config_;
  PortOpener open_port_;
  can::Reassembler reassembler_;
  transport::Writer<transport::RawSampleMsg>& out_;
  transport::Writer<transport::ServiceHealthMsg>* health_;
  std::shared_ptr<spdlog::logger> logger_;

  std::unique_ptr<can::FramePort> port_;
  can::PortCounters closed_port_counters_;  // of ports closed after a failure
  std::chrono::steady_clock::time_point next_connect_attempt_{};
  bool ever_connected_ = false;
  std::string last_connect_error_;
  std::map<std::uint8_t, std::uint64_t> last_sequence_;  // per node, of the last published
  BridgeCounters counters_;
};

}  // namespace mwd::can_bridge
