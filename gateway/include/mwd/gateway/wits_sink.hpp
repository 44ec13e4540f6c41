#pragma once
// Where WITS records go: a second serial device, or a TCP port that WITS clients (an EDR, a
// rig-floor display) connect to. Both behind one small seam so the WITS output is tested on a
// fake, and each sink on the real thing (a pty, a loopback socket).
//
// What can fail: open() fails (kIoError) for a serial device that cannot be opened or a TCP
// port that cannot be bound (in use, no permission); send() fails (kIoError) when the serial
// line does not take the record. A TCP client that is gone or does not read is dropped and
// counted, never waited for: send() to the server fails only when nobody is connected.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/serial/serial_port.hpp"

namespace mwd::gateway {

class WitsSink {
 public:
  virtual ~WitsSink() = default;
  virtual core::Status send(const std::string& record) = 0;
  virtual std::string describe() const = 0;
};

class SerialWitsSink final : public WitsSink {
 public:
  static core::Result<std::unique_ptr<SerialWitsSink>> open(const serial::SerialPortConfig& line);
  // A record that does not leave within the write timeout fails; the port is reopened on the
  // next send after a failure.
  core::Status send(const std::string& record) override;
  std::string describe() const override { return "serial " + line_.device; }

 private:
  explicit SerialWitsSink(serial::SerialPortConfig line, serial::SerialPort port)
      : line_(std::move(line)), port_(std::move(port)) {}
  serial::SerialPortConfig line_;
  std::optional<serial::SerialPort> port_;
};

struct TcpServerStats {
  std::uint64_t clients_accepted = 0;
  std::uint64_t clients_dropped = 0;  // gone, or not reading (their buffer full)
  std::size_t clients_connected = 0;
};

class TcpWitsServer final : public WitsSink {
 public:
  // port 0 picks a free port (tests read it from port()).
  static core::Result<std::unique_ptr<TcpWitsServer>> open(const std::string& bind_address,
                                                           std::uint16_t port);
  ~TcpWitsServer() override;
  TcpWitsServer(const TcpWitsServer&) = delete;
  TcpWitsServer& operator=(const TcpWitsServer&) = delete;

  // To every connected client, without blocking.
  core::Status send(const std::string& record) override;
  std::string describe() const override;
  std::uint16_t port() const { return port_; }
  TcpServerStats stats() const;

 private:
  TcpWitsServer(int listen_fd, std::string address, std::uint16_t port);
  void accept_loop();

  int listen_fd_ = -1;
  std::string address_;
  std::uint16_t port_ = 0;
  mutable std::mutex mutex_;
  std::vector<int> clients_;
  TcpServerStats stats_;
  std::atomic<bool> stop_{false};
  std::thread acceptor_;
};

}  // namespace mwd::gateway
