#pragma once
// A real pseudo-terminal pair (openpty) for tests: the code under test opens slave_path() as
// its serial device; the test reads and writes the master end. The line is put in raw mode at
// once, so bytes written before the code under test opens it are not cooked (no echo, no CR/LF
// translation, no XON/XOFF).

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::serial::test_support {

class PtyPair {
 public:
  // Fails (kIoError) when no pty can be allocated.
  static core::Result<PtyPair> open();

  PtyPair(PtyPair&& other) noexcept;
  PtyPair& operator=(PtyPair&& other) noexcept;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  ~PtyPair();

  const std::string& slave_path() const { return slave_path_; }
  int master_fd() const { return master_fd_; }

  // Writes every byte to the master end (what the far end of the line sends).
  core::Status write_master(const std::vector<std::uint8_t>& bytes);
  // Reads from the master end until `count` bytes arrived or `timeout` passed without one.
  std::vector<std::uint8_t> read_master(std::size_t count, std::chrono::milliseconds timeout);
  // Closes the master: the slave side sees a hang-up (EIO), as when a USB adapter is pulled.
  void close_master();
  // Closes the slave descriptor this pair holds (the code under test keeps its own).
  void close_slave();

 private:
  PtyPair(int master_fd, int slave_fd, std::string slave_path)
      : master_fd_(master_fd), slave_fd_(slave_fd), slave_path_(std::move(slave_path)) {}

  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace mwd::serial::test_support
