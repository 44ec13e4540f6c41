#pragma once
// What goes over one interface to one DDS domain's UDP ports, captured with a raw packet socket
// (needs CAP_NET_RAW): the loopback interface of this host, or an interface of another network
// namespace (the hosts harness's bridge). The test then looks for bytes that must not be in
// clear.

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mwd::test {

class PacketCapture {
 public:
  // Captures UDP datagrams from or to the ports of DDS domain `domain` (RTPS's port mapping:
  // 7400 + 250 * domain and the 250 ports after it) on `interface` ("": every interface, as a
  // switch's mirror port sees a bridge's ports); of the network namespace `netns` (a path such
  // as /var/run/netns/NAME) when given.
  explicit PacketCapture(int domain, const std::string& interface = "lo",
                         const std::string& netns = "")
      : low_(7400 + 250 * domain), high_(7400 + 250 * domain + 249) {
    // The capture thread enters the namespace itself and stays there: it owns the socket.
    std::promise<std::string> opened;
    std::future<std::string> ready = opened.get_future();
    thread_ = std::thread([this, interface, netns, &opened] {
      if (!netns.empty()) {
        const int target = ::open(netns.c_str(), O_RDONLY | O_CLOEXEC);
        const bool entered = target >= 0 && ::setns(target, CLONE_NEWNET) == 0;
        const int why = errno;
        if (target >= 0) ::close(target);
        if (!entered) {
          opened.set_value("cannot enter the network namespace " + netns + ": " +
                           std::strerror(why));
          return;
        }
      }
      const std::string error = open_socket(interface);
      opened.set_value(error);  // `opened` is gone once the constructor returns
      if (error.empty()) loop();
    });
    error_ = ready.get();
    if (!error_.empty()) stop();
  }
  ~PacketCapture() {
    stop();
    if (fd_ >= 0) ::close(fd_);
  }
  PacketCapture(const PacketCapture&) = delete;
  PacketCapture& operator=(const PacketCapture&) = delete;

  const std::string& error() const { return error_; }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::size_t datagrams() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return payloads_.size();
  }
  // How many captured payloads hold `needle`.
  std::size_t count(const std::string& needle) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& p : payloads_) n += p.find(needle) != std::string::npos ? 1 : 0;
    return n;
  }

 private:
  // The socket on `interface`; "" when open, else why not.
  std::string open_socket(const std::string& interface) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    if (fd_ < 0) {
      return std::string("raw packet socket: ") + std::strerror(errno) +
             " (the capture test needs CAP_NET_RAW, e.g. root)";
    }
    int size = 8 << 20;
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_ALL);
    where.sll_ifindex =
        interface.empty() ? 0 : static_cast<int>(::if_nametoindex(interface.c_str()));
    if ((!interface.empty() && where.sll_ifindex == 0) ||
        ::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      return "cannot bind the capture to " + (interface.empty() ? "every interface" : interface) +
             ": " + std::strerror(errno);
    }
    return "";
  }

  void loop() {
    std::vector<unsigned char> buffer(65536 + 64);
    while (!stop_) {
      pollfd fd{fd_, POLLIN, 0};
      if (::poll(&fd, 1, 50) <= 0) continue;
      const ssize_t got = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (got < static_cast<ssize_t>(ETH_HLEN + sizeof(iphdr) + sizeof(udphdr))) continue;
      const auto* eth = reinterpret_cast<const ethhdr*>(buffer.data());
      if (ntohs(eth->h_proto) != ETH_P_IP) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buffer.data() + ETH_HLEN);
      if (ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ip_len = static_cast<std::size_t>(ip->ihl) * 4;
      const std::size_t udp_at = ETH_HLEN + ip_len;
      if (static_cast<std::size_t>(got) < udp_at + sizeof(udphdr)) continue;
      const auto* udp = reinterpret_cast<const udphdr*>(buffer.data() + udp_at);
      const int source = ntohs(udp->source), dest = ntohs(udp->dest);
      if (!((source >= low_ && source <= high_) || (dest >= low_ && dest <= high_))) continue;
      const std::size_t payload_at = udp_at + sizeof(udphdr);
      const std::lock_guard<std::mutex> lock(mutex_);
      payloads_.emplace_back(reinterpret_cast<const char*>(buffer.data() + payload_at),
                             static_cast<std::size_t>(got) - payload_at);
    }
  }

  int low_, high_;
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::string> payloads_;
  std::thread thread_;
};

// The 8 bytes of a double as CDR carries it on this (little-endian) host: what to look for in
// captured payloads.
inline std::string bytes_of(double value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  return bytes;
}

// Whether a value's eight bytes say it and nothing else: a round value such as 30.0 is
// 00 00 00 00 00 00 3E 40, which a protocol's own fields (a zero word beside a small number)
// make too, so finding it proves nothing.
inline bool distinctive(double value) {
  const std::string bytes = bytes_of(value);
  std::size_t zeros = 0;
  for (const char byte : bytes) zeros += byte == '\0' ? 1 : 0;
  return zeros <= 2;
}

}  // namespace mwd::test
