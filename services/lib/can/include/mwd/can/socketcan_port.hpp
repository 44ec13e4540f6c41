#pragma once
// A Linux SocketCAN raw socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface.
//
// - Non-blocking: send() waits (poll + short backoff) while the kernel says ENOBUFS or EAGAIN,
//   up to `send_timeout`, then fails; receive() polls with the caller's timeout.
// - Kernel filters (CAN_RAW_FILTER): only the ids given are queued to the socket, so a busy
//   bus costs the reader nothing for other devices' frames. No filters: every frame.
// - Error frames (CAN_RAW_ERR_FILTER) are received when `receive_error_frames` is set.
// - SO_RXQ_OVFL counts frames the kernel dropped because the socket queue was full;
//   SO_TIMESTAMP gives each frame its kernel receive time.
//
// What can fail: open() returns kIoError for a kernel without SocketCAN ("address family not
// supported"), an interface that does not exist, or a socket option refused; send()/receive()
// return kIoError naming errno (ENETDOWN when the interface went down: close and reopen).

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "mwd/can/frame_port.hpp"

namespace mwd::can {

struct IdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0x7FF;  // standard-id bits compared; RTR and EFF frames never pass
};

struct SocketCanOptions {
  std::string interface = "vcan0";
  std::vector<IdFilter> filters;    // empty: receive every frame
  bool receive_data_frames = true;  // false: a send-only socket (no filter passes anything)
  bool receive_error_frames = true;
  bool receive_own_frames = false;  // CAN_RAW_RECV_OWN_MSGS (tests of a single socket)
  std::chrono::milliseconds send_timeout{100};
};

class SocketCanPort final : public FramePort {
 public:
  static core::Result<std::unique_ptr<SocketCanPort>> open(const SocketCanOptions& options);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  core::Status send(const CanFrame& frame) override;
  core::Result<std::optional<ReceivedFrame>> receive(std::chrono::milliseconds timeout) override;
  PortCounters counters() const override { return counters_; }
  const std::string& interface() const { return options_.interface; }

 private:
  SocketCanPort(int fd, SocketCanOptions options) : fd_(fd), options_(std::move(options)) {}
  core::Status error(const std::string& what, int err) const;

  int fd_ = -1;
  SocketCanOptions options_;
  PortCounters counters_;
  std::uint32_t last_rx_dropped_ = 0;  // SO_RXQ_OVFL is a running total per socket
};

// Whether `interface` exists and is administratively and operationally up (IFF_UP and
// IFF_RUNNING). Fails with kIoError when it does not exist.
core::Result<bool> interface_is_up(const std::string& interface);

// The kernel filters that pass exactly the three sample frames and the boot-up frame of each
// node id (1..127).
std::vector<IdFilter> filters_for_nodes(const std::vector<std::uint8_t>& node_ids);

}  // namespace mwd::can
