#pragma once
// A serial device in raw mode over termios, owned RAII-style: the descriptor closes with the
// object. Reads and writes never block beyond the timeout they are given.
//
// Failures (core::Status, kIoError unless noted):
//   open:  the device does not exist; it is not a terminal (e.g. a regular file or /dev/null);
//          it cannot be opened (permission, busy) or configured (tcgetattr/tcsetattr);
//          kInvalidArgument for an unsupported baud (the message lists the supported ones),
//          data bits or stop bits, or an empty device name.
//   write/read: the device failed or went away (EIO, ENXIO, hang-up): the port should be
//          closed and reopened. A timeout is not a failure: it returns what was done.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "mwd/core/status.hpp"
#include "mwd/serial/serial_config.hpp"

namespace mwd::serial {

class SerialPort {
 public:
  static core::Result<SerialPort> open(const SerialPortConfig& config);
  // Takes ownership of an open terminal descriptor (e.g. a pty master the caller made with
  // openpty), makes it non-blocking and leaves its line settings alone. Fails
  // (kInvalidArgument) when fd is not a terminal; the descriptor is closed then too.
  // config.device names it in messages.
  static core::Result<SerialPort> adopt(int fd, SerialPortConfig config);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  // Writes up to `size` bytes, waiting at most `timeout` for the device to take them (zero:
  // only what it takes at once). Returns the count written; fewer than size only on timeout.
  core::Result<std::size_t> write(const std::uint8_t* data, std::size_t size,
                                  std::chrono::milliseconds timeout);
  // Waits at most `timeout` for at least one byte, then returns what is there (up to
  // capacity); 0 on timeout.
  core::Result<std::size_t> read(std::uint8_t* buffer, std::size_t capacity,
                                 std::chrono::milliseconds timeout);
  // Blocks until everything written has left the port (tcdrain). On a pty whose other end is
  // not read this can wait indefinitely; the gateway paces its writes instead of draining.
  core::Status drain();
  // Discards bytes received but not read, and bytes written but not sent.
  core::Status flush();
  // Discards bytes written but not sent only: after a stall, what waits in the driver is stale.
  core::Status discard_output();

  bool is_open() const { return fd_ >= 0; }
  void close();
  int native_handle() const { return fd_; }
  const SerialPortConfig& config() const { return config_; }

 private:
  SerialPort(int fd, SerialPortConfig config) : fd_(fd), config_(std::move(config)) {}

  int fd_ = -1;
  SerialPortConfig config_;
};

}  // namespace mwd::serial
