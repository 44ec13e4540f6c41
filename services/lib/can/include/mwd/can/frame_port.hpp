#pragma once
// The seam between CAN code and the bus it runs on: the SocketCAN port implements it, unit
// tests give a fake. One frame at a time, classic CAN only.
//
// What can fail: send() and receive() return a Status naming the interface and the errno
// text (kIoError); an interface that went down is reported as such so the caller reconnects.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>

#include "mwd/can/frame_codec.hpp"
#include "mwd/core/status.hpp"

namespace mwd::can {

// What an error frame (CAN_ERR_FLAG) said, decoded from its class bits and data bytes.
struct BusError {
  std::uint32_t error_class = 0;  // CAN_ERR_* class bits of the id (linux/can/error.h)
  std::array<std::uint8_t, 8> data{};
  bool bus_off() const;
  bool restarted() const;
  bool controller_problem() const;  // data[1]: rx/tx overflow, warning, passive
  bool error_passive() const;
};

// A received data frame or error frame, with the kernel's receive time (CLOCK_REALTIME ns).
struct ReceivedFrame {
  std::optional<CanFrame> frame;  // a data frame
  std::optional<BusError> error;  // an error frame
  std::int64_t receive_time_ns = 0;
  bool remote_request = false;  // an RTR frame (never ours; the caller counts it)
  bool extended_id = false;     // a 29-bit frame (never ours; the caller counts it)
};

struct PortCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_retries = 0;       // ENOBUFS / EAGAIN, waited and retried
  std::uint64_t send_failures = 0;      // given up after the send timeout
  std::uint64_t kernel_rx_dropped = 0;  // SO_RXQ_OVFL: frames the socket queue overflowed
};

class FramePort {
 public:
  virtual ~FramePort() = default;
  // Sends one data frame. Fails after the port's send timeout when the queue stays full.
  virtual core::Status send(const CanFrame& frame) = 0;
  // Waits up to `timeout` for a frame; nullopt when none came.
  virtual core::Result<std::optional<ReceivedFrame>> receive(std::chrono::milliseconds timeout) = 0;
  virtual PortCounters counters() const = 0;
};

}  // namespace mwd::can
