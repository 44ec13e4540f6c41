#pragma once
// What the cases running inside the VM share: where things are in the guest, a raw CAN socket,
// the ip command, and can-utils' log line format. The guest is set up by tests/vm/run-vm.sh:
// vcan0 exists and is up when the cases start; every case that changes it restores it.

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/test/process.hpp"

namespace mwd::vm {

inline constexpr const char* kInterface = "vcan0";

// The guest's root of the project's files (/mwd): bin/ holds the cases and every project
// executable the build had, deploy/ the data files at their repository paths.
inline std::string root() {
  const char* value = std::getenv("MWD_VM_ROOT");
  return value != nullptr ? value : "/mwd";
}
inline std::string project_binary(const std::string& name) {
  return root() + "/bin/" + name;
}
inline std::string deploy_file(const std::string& relative) {
  return root() + "/deploy/" + relative;
}
inline bool is_executable(const std::string& path) {
  return access(path.c_str(), X_OK) == 0;
}
// can-utils (cangen, candump, canplayer, cansend) are in /usr/bin in the guest.
inline std::string can_util(const std::string& name) {
  return "/usr/bin/" + name;
}

// Runs `ip <args...>`; the result carries its exit status and output.
inline test::ProcessResult ip(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/sbin/ip"};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv);
}

// Whether the interface exists and has IFF_UP set; nothing when it does not exist.
inline std::optional<bool> interface_is_up(const std::string& name) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return std::nullopt;
  ifreq request{};
  std::snprintf(request.ifr_name, IFNAMSIZ, "%s", name.c_str());
  const int rc = ioctl(fd, SIOCGIFFLAGS, &request);
  close(fd);
  if (rc != 0) return std::nullopt;
  return (request.ifr_flags & IFF_UP) != 0;
}

// Brings an interface back up when a case that took it down ends, even when it fails.
class LinkRestorer {
 public:
  explicit LinkRestorer(std::string name) : name_(std::move(name)) {}
  ~LinkRestorer() { ip({"link", "set", name_, "up"}); }
  LinkRestorer(const LinkRestorer&) = delete;
  LinkRestorer& operator=(const LinkRestorer&) = delete;

 private:
  std::string name_;
};

// A raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface. Every call reports
// failure as its return value with errno set, so cases can assert on the errno.
class RawCanSocket {
 public:
  explicit RawCanSocket(const std::string& interface = kInterface) {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) {
      error_ = "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + std::string(std::strerror(errno));
      return;
    }
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(if_nametoindex(interface.c_str()));
    if (address.can_ifindex == 0) {
      error_ = "if_nametoindex(" + interface + "): " + std::strerror(errno);
      return;
    }
    if (bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      error_ = "bind(" + interface + "): " + std::strerror(errno);
      return;
    }
    bound_ = true;
  }
  ~RawCanSocket() {
    if (fd_ >= 0) close(fd_);
  }
  RawCanSocket(const RawCanSocket&) = delete;
  RawCanSocket& operator=(const RawCanSocket&) = delete;

  bool ok() const { return bound_; }
  const std::string& error() const { return error_; }
  int fd() const { return fd_; }

  bool set_receive_own_messages(bool on) {
    const int value = on ? 1 : 0;
    return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &value, sizeof value) == 0;
  }
  bool set_filters(const std::vector<can_filter>& filters) {
    return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                      static_cast<socklen_t>(filters.size() * sizeof(can_filter))) == 0;
  }
  // false with errno set (ENETDOWN while the link is down, ENOBUFS when the queue is full).
  bool send(const can_frame& frame) {
    return write(fd_, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame);
  }
  // The next frame, or nothing when none came within timeout (a bound on waiting, not a
  // measurement: cases never assert on how long it took) or when the read failed: then
  // last_error() is its errno (e.g. ENETDOWN pending after the link went down), else 0.
  std::optional<can_frame> receive(std::chrono::milliseconds timeout) {
    last_error_ = 0;
    pollfd pending{fd_, POLLIN, 0};
    if (poll(&pending, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    can_frame frame{};
    const ssize_t got = read(fd_, &frame, sizeof frame);
    if (got != static_cast<ssize_t>(sizeof frame)) {
      last_error_ = got < 0 ? errno : EIO;
      return std::nullopt;
    }
    return frame;
  }
  int last_error() const { return last_error_; }

 private:
  int fd_ = -1;
  bool bound_ = false;
  int last_error_ = 0;
  std::string error_;
};

inline can_frame make_frame(canid_t id, const std::vector<std::uint8_t>& data) {
  can_frame frame{};
  frame.can_id = id;
  frame.can_dlc = static_cast<std::uint8_t>(data.size());
  std::memcpy(frame.data, data.data(), data.size() < 8 ? data.size() : 8);
  return frame;
}

// A frame in can-utils' compact notation ("123#DEADBEEF", "12345678#", "123#R"), as candump -L
// and -l write it after "(timestamp) interface ".
inline std::string to_compact(const can_frame& frame) {
  char text[64];
  int used = 0;
  if (frame.can_id & CAN_EFF_FLAG) {
    used = std::snprintf(text, sizeof text, "%08X#", frame.can_id & CAN_EFF_MASK);
  } else {
    used = std::snprintf(text, sizeof text, "%03X#", frame.can_id & CAN_SFF_MASK);
  }
  if (frame.can_id & CAN_RTR_FLAG) {
    std::snprintf(text + used, sizeof text - static_cast<std::size_t>(used), "R");
  } else {
    for (int i = 0; i < frame.can_dlc && i < 8; ++i) {
      used += std::snprintf(text + used, sizeof text - static_cast<std::size_t>(used), "%02X",
                            frame.data[i]);
    }
  }
  return text;
}

// A whole file's text ("" when it cannot be read).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The lines of a text, without their newline.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// How many CAN receivers (one per filter of each bound socket) the kernel has registered on an
// interface, from /proc/net/can/rcvlist_all; -1 when that file cannot be read. A process that
// binds a raw socket raises it: the way to know a tool such as candump -l, which prints
// nothing, is listening.
inline int kernel_can_receivers(const std::string& interface) {
  const std::string text = read_text("/proc/net/can/rcvlist_all");
  if (text.empty()) return -1;
  int receivers = 0;
  for (const std::string& line : lines_of(text)) {
    // Entries read "   vcan0     000    00000000  ..." (8 id digits for extended ids); an
    // empty list reads "(vcan0: no entry)".
    std::istringstream fields(line);
    std::string device, can_id;
    if (fields >> device >> can_id && device == interface &&
        can_id.find_first_not_of("0123456789abcdef") == std::string::npos) {
      ++receivers;
    }
  }
  return receivers;
}

}  // namespace mwd::vm
