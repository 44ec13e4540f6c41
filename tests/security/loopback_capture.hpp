#pragma once
// What goes over the loopback interface to one DDS domain's UDP ports, captured with a raw
// packet socket (needs CAP_NET_RAW): the test then looks for bytes that must not be in clear.

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mwd::test {

class LoopbackCapture {
 public:
  // Captures UDP datagrams from or to the ports of DDS domain `domain` (RTPS's port mapping:
  // 7400 + 250 * domain and the 250 ports after it).
  explicit LoopbackCapture(int domain)
      : low_(7400 + 250 * domain), high_(7400 + 250 * domain + 249) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) {
      error_ = std::string("raw packet socket: ") + std::strerror(errno) +
               " (the capture test needs CAP_NET_RAW, e.g. root)";
      return;
    }
    int size = 8 << 20;
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_ALL);
    where.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    if (where.sll_ifindex == 0 ||
        ::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      error_ = std::string("cannot bind the capture to lo: ") + std::strerror(errno);
      return;
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~LoopbackCapture() {
    stop();
    if (fd_ >= 0) ::close(fd_);
  }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;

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

}  // namespace mwd::test
