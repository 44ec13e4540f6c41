#include "mwd/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace mwd::serial {
namespace {

core::Status io_error(std::string message) {
  return core::Status{core::StatusCode::kIoError, std::move(message)};
}

std::string errno_text(int error) {
  return std::string(std::strerror(error));
}

speed_t speed_constant(int baud) {
  switch (baud) {
    case 300:
      return B300;
    case 600:
      return B600;
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

tcflag_t size_flag(int data_bits) {
  switch (data_bits) {
    case 5:
      return CS5;
    case 6:
      return CS6;
    case 7:
      return CS7;
    default:
      return CS8;
  }
}

int remaining_ms(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

}  // namespace

core::Result<SerialPort> SerialPort::open(const SerialPortConfig& config) {
  if (config.device.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "no serial device given"};
  }
  const core::Status valid = validate(config);
  if (!valid.ok()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "serial device " + config.device + ": " + valid.message()};
  }
  struct stat info {};
  if (::stat(config.device.c_str(), &info) != 0) {
    const int error = errno;
    if (error == ENOENT) return io_error("serial device " + config.device + " does not exist");
    return io_error("serial device " + config.device + ": " + errno_text(error));
  }
  // O_NONBLOCK: open must not wait for carrier (DCD) on a modem line; reads and writes wait
  // through poll() with their own timeouts instead.
  const int fd = ::open(config.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    return io_error("cannot open serial device " + config.device + ": " + errno_text(error));
  }
  SerialPort port(fd, config);  // closes fd on every failure below
  if (!::isatty(fd)) {
    return io_error("serial device " + config.device + " is not a terminal (tty)");
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int error = errno;
    return io_error("cannot read the line settings of " + config.device + ": " + errno_text(error));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  tio.c_cflag |= size_flag(config.data_bits) | CLOCAL | CREAD;
  if (config.parity != Parity::kNone) tio.c_cflag |= PARENB;
  if (config.parity == Parity::kOdd) tio.c_cflag |= PARODD;
  if (config.stop_bits == 2) tio.c_cflag |= CSTOPB;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t speed = speed_constant(config.baud);
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int error = errno;
    return io_error("cannot set " + std::to_string(config.baud) + " " + framing_name(config) +
                    " raw mode on " + config.device + ": " + errno_text(error));
  }
  return core::Result<SerialPort>(std::move(port));
}

core::Result<SerialPort> SerialPort::adopt(int fd, SerialPortConfig config) {
  SerialPort port(fd, std::move(config));  // closes fd on failure
  if (fd < 0 || !::isatty(fd)) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        port.config_.device + " is not a terminal (tty)"};
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    return io_error("cannot make " + port.config_.device + " non-blocking: " + errno_text(errno));
  }
  return core::Result<SerialPort>(std::move(port));
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(other.fd_), config_(std::move(other.config_)) {
  other.fd_ = -1;
}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    config_ = std::move(other.config_);
    other.fd_ = -1;
  }
  return *this;
}

SerialPort::~SerialPort() {
  close();
}

void SerialPort::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

core::Result<std::size_t> SerialPort::write(const std::uint8_t* data, std::size_t size,
                                            std::chrono::milliseconds timeout) {
  if (fd_ < 0) return io_error("serial port is closed");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t written = 0;
  while (written < size) {
    const ssize_t put = ::write(fd_, data + written, size - written);
    if (put > 0) {
      written += static_cast<std::size_t>(put);
      continue;
    }
    const int error = errno;
    if (put < 0 && error == EINTR) continue;
    if (put < 0 && error != EAGAIN) {
      return io_error("write to " + config_.device + " failed: " + errno_text(error));
    }
    const int wait_ms = remaining_ms(deadline);
    if (wait_ms == 0) break;
    pollfd pfd{fd_, POLLOUT, 0};
    const int ready = ::poll(&pfd, 1, wait_ms);
    if (ready < 0 && errno != EINTR) {
      return io_error("poll on " + config_.device + " failed: " + errno_text(errno));
    }
    if (ready > 0 && (pfd.revents & (POLLERR | POLLHUP | POLLNVAL))) {
      return io_error("serial device " + config_.device + " hung up");
    }
  }
  return written;
}

core::Result<std::size_t> SerialPort::read(std::uint8_t* buffer, std::size_t capacity,
                                           std::chrono::milliseconds timeout) {
  if (fd_ < 0) return io_error("serial port is closed");
  if (capacity == 0) return std::size_t{0};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool hung_up = false;
  for (;;) {
    const ssize_t got = ::read(fd_, buffer, capacity);
    if (got > 0) return static_cast<std::size_t>(got);
    const int error = errno;
    if (got < 0 && error == EINTR) continue;
    if (got < 0 && error != EAGAIN) {
      return io_error("read from " + config_.device + " failed: " + errno_text(error));
    }
    // With VMIN = VTIME = 0, read returns 0 both for "no byte yet" and, on a pty whose far end
    // closed, for a hang-up: poll tells them apart, and bytes that preceded the hang-up are
    // read first.
    if (hung_up) return io_error("serial device " + config_.device + " hung up");
    const int wait_ms = remaining_ms(deadline);
    if (wait_ms == 0) return std::size_t{0};
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, wait_ms);
    if (ready < 0 && errno != EINTR) {
      return io_error("poll on " + config_.device + " failed: " + errno_text(errno));
    }
    if (ready > 0 && (pfd.revents & (POLLERR | POLLHUP | POLLNVAL))) hung_up = true;
  }
}

core::Status SerialPort::drain() {
  if (fd_ < 0) return io_error("serial port is closed");
  while (::tcdrain(fd_) != 0) {
    if (errno != EINTR)
      return io_error("drain of " + config_.device + " failed: " + errno_text(errno));
  }
  return {};
}

core::Status SerialPort::flush() {
  if (fd_ < 0) return io_error("serial port is closed");
  if (::tcflush(fd_, TCIOFLUSH) != 0) {
    return io_error("flush of " + config_.device + " failed: " + errno_text(errno));
  }
  return {};
}

core::Status SerialPort::discard_output() {
  if (fd_ < 0) return io_error("serial port is closed");
  if (::tcflush(fd_, TCOFLUSH) != 0) {
    return io_error("discarding output of " + config_.device + " failed: " + errno_text(errno));
  }
  return {};
}

}  // namespace mwd::serial
