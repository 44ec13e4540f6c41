#pragma once
// A WITS level 0 client for the rig tests: connects to the gateway's TCP port on loopback and
// decodes what arrives with a decoder written here from the format (not the project's encoder).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <optional>
#include <regex>
#include <sstream>

#include "mwd/test/wits_decoder.hpp"
#include "rig_fixture.hpp"

namespace mwd::test {

using Record = WitsRecord;

// A WITS client: connects to 127.0.0.1:port and collects what arrives on a thread.
class WitsClient {
 public:
  explicit WitsClient(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    if (connected_) reader_ = std::thread([this] { read_loop(); });
  }
  ~WitsClient() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    close(fd_);
  }
  bool connected() const { return connected_; }
  std::vector<Record> records() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return decode_wits(bytes_);
  }

 private:
  void read_loop() {
    char buffer[4096];
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = read(fd_, buffer, sizeof buffer);
      if (n <= 0) break;
      const std::lock_guard<std::mutex> lock(mutex_);
      bytes_.append(buffer, static_cast<std::size_t>(n));
    }
  }
  int fd_ = -1;
  bool connected_ = false;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::string bytes_;
  std::thread reader_;
};

// The port the gateway listens on, from its log line "WITS level 0 on tcp ADDRESS:PORT".
inline int wits_port_of(ChildProcess& gateway) {
  static const std::regex listening(R"(WITS level 0 on tcp [0-9.]+:(\d+))");
  int port = -1;
  eventually(
      [&] {
        const std::string err = gateway.err();
        std::smatch match;
        if (!std::regex_search(err, match, listening)) return false;
        port = std::stoi(match[1].str());
        return true;
      },
      std::chrono::seconds(20), std::chrono::milliseconds(50));
  return port;
}

}  // namespace mwd::test
