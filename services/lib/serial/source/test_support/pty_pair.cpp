#include "mwd/serial/test_support/pty_pair.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mwd::serial::test_support {

core::Result<PtyPair> PtyPair::open() {
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    return core::Status{core::StatusCode::kIoError,
                        std::string("openpty failed: ") + std::strerror(errno)};
  }
  PtyPair pair(master, slave, name);
  termios tio{};
  if (::tcgetattr(slave, &tio) != 0) {
    return core::Status{core::StatusCode::kIoError, "tcgetattr on pty slave failed"};
  }
  ::cfmakeraw(&tio);
  if (::tcsetattr(slave, TCSANOW, &tio) != 0) {
    return core::Status{core::StatusCode::kIoError, "tcsetattr on pty slave failed"};
  }
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  return core::Result<PtyPair>(std::move(pair));
}

PtyPair::PtyPair(PtyPair&& other) noexcept
    : master_fd_(other.master_fd_),
      slave_fd_(other.slave_fd_),
      slave_path_(std::move(other.slave_path_)) {
  other.master_fd_ = -1;
  other.slave_fd_ = -1;
}

PtyPair& PtyPair::operator=(PtyPair&& other) noexcept {
  if (this != &other) {
    close_master();
    close_slave();
    master_fd_ = other.master_fd_;
    slave_fd_ = other.slave_fd_;
    slave_path_ = std::move(other.slave_path_);
    other.master_fd_ = -1;
    other.slave_fd_ = -1;
  }
  return *this;
}

PtyPair::~PtyPair() {
  close_master();
  close_slave();
}

core::Status PtyPair::write_master(const std::vector<std::uint8_t>& bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t put = ::write(master_fd_, bytes.data() + written, bytes.size() - written);
    if (put < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return core::Status{core::StatusCode::kIoError,
                          std::string("write to pty master failed: ") + std::strerror(errno)};
    }
    written += static_cast<std::size_t>(put);
  }
  return {};
}

std::vector<std::uint8_t> PtyPair::read_master(std::size_t count,
                                               std::chrono::milliseconds timeout) {
  std::vector<std::uint8_t> bytes;
  while (bytes.size() < count) {
    pollfd pfd{master_fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(timeout.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0 || !(pfd.revents & POLLIN)) break;
    std::uint8_t buffer[4096];
    const std::size_t want = std::min(sizeof buffer, count - bytes.size());
    const ssize_t got = ::read(master_fd_, buffer, want);
    if (got <= 0) break;
    bytes.insert(bytes.end(), buffer, buffer + got);
  }
  return bytes;
}

void PtyPair::close_master() {
  if (master_fd_ >= 0) {
    ::close(master_fd_);
    master_fd_ = -1;
  }
}

void PtyPair::close_slave() {
  if (slave_fd_ >= 0) {
    ::close(slave_fd_);
    slave_fd_ = -1;
  }
}

}  // namespace mwd::serial::test_support
