#include "mwd/can/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>

namespace mwd::can {
namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

bool BusError::bus_off() const {
  return (error_class & CAN_ERR_BUSOFF) != 0;
}
bool BusError::restarted() const {
  return (error_class & CAN_ERR_RESTARTED) != 0;
}
bool BusError::controller_problem() const {
  return (error_class & CAN_ERR_CRTL) != 0;
}
bool BusError::error_passive() const {
  return controller_problem() &&
         (data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
}

core::Result<std::unique_ptr<SocketCanPort>> SocketCanPort::open(const SocketCanOptions& options) {
  const std::string& name = options.interface;
  if (name.empty() || name.size() >= IFNAMSIZ) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "CAN interface name '" + name + "' is empty or too long"};
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    std::string hint;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      hint = " (this kernel has no SocketCAN: load the can and can-raw modules)";
    }
    return core::Status{core::StatusCode::kIoError,
                        "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errno_text(err) + hint};
  }
  std::unique_ptr<SocketCanPort> port(new SocketCanPort(fd, options));

  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) return port->error("no CAN interface '" + name + "'", errno);

  // Filters before bind, so no frame of another id is ever queued.
  std::vector<can_filter> filters;
  for (const IdFilter& f : options.filters) {
    // EFF and RTR bits in the mask make the kernel compare them too: only standard data frames.
    filters.push_back({f.id & CAN_SFF_MASK, (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  if (!options.receive_data_frames) {
    // No filter at all: the kernel queues no data frame to this socket.
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) != 0) {
      return port->error("setsockopt(CAN_RAW_FILTER, none)", errno);
    }
  } else if (!filters.empty() &&
             setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                        static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
    return port->error("setsockopt(CAN_RAW_FILTER)", errno);
  }
  const can_err_mask_t err_mask = options.receive_error_frames ? CAN_ERR_MASK : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
    return port->error("setsockopt(CAN_RAW_ERR_FILTER)", errno);
  }
  const int own = options.receive_own_frames ? 1 : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    return port->error("setsockopt(CAN_RAW_RECV_OWN_MSGS)", errno);
  }
  const int on = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    return port->error("setsockopt(SO_RXQ_OVFL)", errno);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) != 0) {
    return port->error("setsockopt(SO_TIMESTAMP)", errno);
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    return port->error("bind", errno);
  }
  return port;
}

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) ::close(fd_);
}

core::Status SocketCanPort::error(const std::string& what, int err) const {
  return {core::StatusCode::kIoError,
          "CAN " + options_.interface + ": " + what + ": " + errno_text(err)};
}

core::Status SocketCanPort::send(const CanFrame& frame) {
  if (frame.dlc > CAN_MAX_DLEN || frame.id > CAN_SFF_MASK) {
    return {core::StatusCode::kInvalidArgument,
            "CAN " + options_.interface + ": not a classic 11-bit frame (id " +
                std::to_string(frame.id) + ", dlc " + std::to_string(frame.dlc) + ")"};
  }
  can_frame out{};
  out.can_id = frame.id;
  out.len = frame.dlc;
  std::copy_n(frame.data.begin(), frame.dlc, out.data);

  // A full transmit queue (ENOBUFS from the qdisc, EAGAIN from the socket buffer) drains at
  // the bus rate: wait a little and retry, up to the send timeout, then report it.
  const auto give_up = std::chrono::steady_clock::now() + options_.send_timeout;
  auto backoff = std::chrono::microseconds(100);
  for (;;) {
    const ssize_t n = ::write(fd_, &out, sizeof(out));
    if (n == static_cast<ssize_t>(sizeof(out))) {
      ++counters_.frames_sent;
      return {};
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) continue;
    if (err != ENOBUFS && err != EAGAIN) return error("write", err);
    if (std::chrono::steady_clock::now() >= give_up) {
      ++counters_.send_failures;
      return error("transmit queue still full after " +
                       std::to_string(options_.send_timeout.count()) + " ms",
                   err);
    }
    ++counters_.send_retries;
    if (err == EAGAIN) {
      pollfd pfd{fd_, POLLOUT, 0};
      (void)::poll(&pfd, 1, 1);
    } else {
      std::this_thread::sleep_for(backoff);  // ENOBUFS: POLLOUT may already be set
      backoff = std::min(backoff * 2, std::chrono::microseconds(5000));
    }
  }
}

core::Result<std::optional<ReceivedFrame>> SocketCanPort::receive(
    std::chrono::milliseconds timeout) {
  pollfd pfd{fd_, POLLIN, 0};
  const int ready = ::poll(&pfd, 1, static_cast<int>(std::max<long long>(timeout.count(), 0)));
  if (ready < 0) {
    if (errno == EINTR) return std::optional<ReceivedFrame>{};
    return error("poll", errno);
  }
  if (ready == 0) return std::optional<ReceivedFrame>{};

  can_frame in{};
  iovec iov{&in, sizeof(in)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return std::optional<ReceivedFrame>{};
    return error(errno == ENETDOWN ? "interface went down" : "recvmsg", errno);
  }
  if (n != static_cast<ssize_t>(sizeof(in))) {
    // A CAN FD frame (the socket does not ask for them) or a short read: not a classic frame.
    return error("received " + std::to_string(n) + " bytes, not a classic CAN frame", EPROTO);
  }

  ReceivedFrame received;
  received.receive_time_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof(tv));
      received.receive_time_ns =
          static_cast<std::int64_t>(tv.tv_sec) * 1'000'000'000 + tv.tv_usec * 1000;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t dropped = 0;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
      counters_.kernel_rx_dropped += dropped - last_rx_dropped_;  // unsigned wrap is fine
      last_rx_dropped_ = dropped;
    }
  }
  if (received.receive_time_ns == 0) received.receive_time_ns = realtime_ns();

  if ((in.can_id & CAN_ERR_FLAG) != 0) {
    BusError bus_error;
    bus_error.error_class = in.can_id & CAN_ERR_MASK;
    std::copy_n(in.data, CAN_ERR_DLC, bus_error.data.begin());
    received.error = bus_error;
    return std::optional<ReceivedFrame>{received};
  }
  received.extended_id = (in.can_id & CAN_EFF_FLAG) != 0;
  received.remote_request = (in.can_id & CAN_RTR_FLAG) != 0;
  CanFrame frame;
  frame.id = in.can_id & (received.extended_id ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.dlc = std::min<std::uint8_t>(in.len, CAN_MAX_DLEN);
  std::copy_n(in.data, frame.dlc, frame.data.begin());
  received.frame = frame;
  return std::optional<ReceivedFrame>{received};
}

core::Result<bool> interface_is_up(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "interface name '" + interface + "' is empty or too long"};
  }
  // Any socket serves for SIOCGIFFLAGS; a datagram socket exists on every kernel.
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return core::Status{core::StatusCode::kIoError, "socket(AF_INET): " + errno_text(errno)};
  }
  ifreq request{};
  std::strncpy(request.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  const int rc = ::ioctl(fd, SIOCGIFFLAGS, &request);
  const int err = errno;
  ::close(fd);
  if (rc != 0) {
    return core::Status{core::StatusCode::kIoError,
                        "interface " + interface + ": " + errno_text(err)};
  }
  const auto flags = static_cast<unsigned>(request.ifr_flags);
  return (flags & IFF_UP) != 0 && (flags & IFF_RUNNING) != 0;
}

std::vector<IdFilter> filters_for_nodes(const std::vector<std::uint8_t>& node_ids) {
  std::vector<IdFilter> filters;
  for (std::uint8_t node : node_ids) {
    for (std::uint32_t function : kFunctionCodes) filters.push_back({function | node, 0x7FF});
    filters.push_back({kFunctionHeartbeat | node, 0x7FF});  // its boot-up
  }
  return filters;
}

}  // namespace mwd::can
