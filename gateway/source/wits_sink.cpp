#include "mwd/gateway/wits_sink.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace mwd::gateway {
namespace {

constexpr std::chrono::milliseconds kSerialWriteTimeout{500};

core::Status io_error(const std::string& message) {
  return {core::StatusCode::kIoError, message};
}

}  // namespace

core::Result<std::unique_ptr<SerialWitsSink>> SerialWitsSink::open(
    const serial::SerialPortConfig& line) {
  auto port = serial::SerialPort::open(line);
  if (!port.ok()) return core::Status{port.status().code(), "WITS " + port.status().message()};
  return std::unique_ptr<SerialWitsSink>(new SerialWitsSink(line, std::move(port).value()));
}

core::Status SerialWitsSink::send(const std::string& record) {
  if (!port_) {
    auto reopened = serial::SerialPort::open(line_);
    if (!reopened.ok()) return reopened.status();
    port_.emplace(std::move(reopened).value());
  }
  auto written = port_->write(reinterpret_cast<const std::uint8_t*>(record.data()), record.size(),
                              kSerialWriteTimeout);
  if (!written.ok()) {
    port_.reset();
    return written.status();
  }
  if (*written < record.size()) {
    // Half a record would confuse the receiver's framing more than none: drop what is queued.
    (void)port_->discard_output();
    return io_error("WITS serial " + line_.device + ": record not taken within " +
                    std::to_string(kSerialWriteTimeout.count()) + " ms");
  }
  return {};
}

core::Result<std::unique_ptr<TcpWitsServer>> TcpWitsServer::open(const std::string& bind_address,
                                                                 std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  if (inet_pton(AF_INET, bind_address.c_str(), &address.sin_addr) != 1) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "WITS TCP: '" + bind_address + "' is not an IPv4 address"};
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return io_error(std::string("WITS TCP: socket: ") + std::strerror(errno));
  const int on = 1;
  (void)setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(fd, 8) != 0) {
    const int err = errno;
    ::close(fd);
    return io_error("WITS TCP: cannot listen on " + bind_address + ":" + std::to_string(port) +
                    ": " + std::strerror(err));
  }
  socklen_t length = sizeof address;
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  return std::unique_ptr<TcpWitsServer>(
      new TcpWitsServer(fd, bind_address, ntohs(address.sin_port)));
}

TcpWitsServer::TcpWitsServer(int listen_fd, std::string address, std::uint16_t port)
    : listen_fd_(listen_fd), address_(std::move(address)), port_(port) {
  acceptor_ = std::thread([this] { accept_loop(); });
}

TcpWitsServer::~TcpWitsServer() {
  stop_ = true;
  if (acceptor_.joinable()) acceptor_.join();
  ::close(listen_fd_);
  for (int fd : clients_) ::close(fd);
}

void TcpWitsServer::accept_loop() {
  while (!stop_) {
    pollfd pending{listen_fd_, POLLIN, 0};
    if (::poll(&pending, 1, 100) <= 0) continue;
    const int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (client < 0) continue;
    const std::lock_guard<std::mutex> lock(mutex_);
    clients_.push_back(client);
    ++stats_.clients_accepted;
  }
}

core::Status TcpWitsServer::send(const std::string& record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<int> kept;
  for (int fd : clients_) {
    const ssize_t n = ::send(fd, record.data(), record.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    // A client that cannot take a whole record now is not reading: drop it rather than let it
    // hold the gateway back or receive half a record.
    if (n == static_cast<ssize_t>(record.size())) {
      kept.push_back(fd);
    } else {
      ::close(fd);
      ++stats_.clients_dropped;
    }
  }
  clients_ = std::move(kept);
  stats_.clients_connected = clients_.size();
  if (clients_.empty()) return io_error("WITS TCP: no client connected");
  return {};
}

std::string TcpWitsServer::describe() const {
  return "tcp " + address_ + ":" + std::to_string(port_);
}

TcpServerStats TcpWitsServer::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  TcpServerStats s = stats_;
  s.clients_connected = clients_.size();
  return s;
}

}  // namespace mwd::gateway
