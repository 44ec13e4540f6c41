// SerialPort on a real pseudo-terminal: bytes cross the line unchanged, timeouts return what
// was done, and every configuration error says what is wrong.

#include "mwd/serial/serial_port.hpp"

#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <vector>

#include "mwd/serial/test_support/pty_pair.hpp"

namespace mwd::serial {
namespace {

using test_support::PtyPair;
using namespace std::chrono_literals;

class SerialPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto pty = PtyPair::open();
    ASSERT_TRUE(pty.ok()) << pty.status().message();
    pty_.emplace(std::move(pty).value());
    config_.device = pty_->slave_path();
  }

  std::optional<PtyPair> pty_;
  SerialPortConfig config_;
};

TEST_F(SerialPortTest, bytes_written_arrive_unchanged_at_the_far_end) {
  // GIVEN a port open on the pty slave
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok()) << port.status().message();
  // WHEN every byte value, CR, LF and XON/XOFF included, is written
  std::vector<std::uint8_t> bytes(256);
  for (int i = 0; i < 256; ++i) bytes[i] = static_cast<std::uint8_t>(i);
  const auto written = port.value().write(bytes.data(), bytes.size(), 1000ms);
  ASSERT_TRUE(written.ok()) << written.status().message();
  EXPECT_EQ(*written, bytes.size());
  // THEN the master reads exactly those bytes (raw mode: nothing cooked)
  EXPECT_EQ(pty_->read_master(bytes.size(), 2000ms), bytes);
}

TEST_F(SerialPortTest, bytes_sent_by_the_far_end_are_read) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok()) << port.status().message();
  // GIVEN the far end sends a frame with bytes a cooked line would alter
  const std::vector<std::uint8_t> sent{0xFF, 0x0D, 0x0A, 0x11, 0x13, 0x03, 0x7F};
  ASSERT_TRUE(pty_->write_master(sent).ok());
  // WHEN the port reads until it has them
  std::vector<std::uint8_t> received;
  for (int attempt = 0; attempt < 50 && received.size() < sent.size(); ++attempt) {
    std::uint8_t buffer[64];
    const auto got = port.value().read(buffer, sizeof buffer, 100ms);
    ASSERT_TRUE(got.ok()) << got.status().message();
    received.insert(received.end(), buffer, buffer + *got);
  }
  // THEN they are the same bytes
  EXPECT_EQ(received, sent);
}

TEST_F(SerialPortTest, read_returns_zero_on_timeout) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok());
  std::uint8_t buffer[8];
  const auto got = port.value().read(buffer, sizeof buffer, 20ms);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(*got, 0u);
}

TEST_F(SerialPortTest, applies_baud_stop_bits_and_raw_mode_to_the_line) {
  // GIVEN 19200 8N2 (a pty forces CS8 without parity whatever is asked, so data bits and
  // parity cannot be observed on one; a UART keeps them)
  config_.baud = 19200;
  config_.stop_bits = 2;
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok()) << port.status().message();
  // THEN the terminal's settings say so, in raw mode
  termios tio{};
  ASSERT_EQ(tcgetattr(port.value().native_handle(), &tio), 0);
  EXPECT_EQ(cfgetospeed(&tio), static_cast<speed_t>(B19200));
  EXPECT_EQ(cfgetispeed(&tio), static_cast<speed_t>(B19200));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_TRUE(tio.c_cflag & CSTOPB);
  EXPECT_FALSE(tio.c_lflag & ICANON);
  EXPECT_FALSE(tio.c_lflag & ECHO);
  EXPECT_FALSE(tio.c_lflag & ISIG);
  EXPECT_FALSE(tio.c_iflag & IXON);
  EXPECT_FALSE(tio.c_iflag & ICRNL);
  EXPECT_FALSE(tio.c_oflag & OPOST);
}

TEST_F(SerialPortTest, write_fails_after_the_far_end_hangs_up) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok());
  // GIVEN the master end is gone (a pulled USB adapter)
  pty_->close_master();
  // WHEN a frame is written
  const std::uint8_t frame[7] = {0xFF, 0, 0, 0, 0, 0, 0};
  const auto written = port.value().write(frame, sizeof frame, 100ms);
  // THEN it fails as an I/O error rather than hanging or pretending success
  EXPECT_FALSE(written.ok());
  EXPECT_EQ(written.status().code(), core::StatusCode::kIoError);
}

TEST_F(SerialPortTest, read_reports_a_hang_up_when_the_far_end_closes) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok());
  // GIVEN the far end went away (closing a pty master hangs up the slave, discarding its
  // unread input, so no bytes are expected first)
  pty_->close_master();
  // WHEN the port reads
  std::vector<std::uint8_t> received;
  core::Status failure;
  for (int attempt = 0; attempt < 20 && failure.ok(); ++attempt) {
    std::uint8_t buffer[16];
    const auto got = port.value().read(buffer, sizeof buffer, 100ms);
    if (got.ok()) {
      received.insert(received.end(), buffer, buffer + *got);
    } else {
      failure = got.status();
    }
  }
  // THEN it fails with an I/O error that says hung up, rather than reading "no data" forever
  EXPECT_TRUE(received.empty());
  EXPECT_EQ(failure.code(), core::StatusCode::kIoError);
  EXPECT_NE(failure.message().find("hung up"), std::string::npos) << failure.message();
}

TEST_F(SerialPortTest, drain_returns_once_the_far_end_has_the_bytes) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok());
  const std::uint8_t frame[7] = {0xFF, 0x03, 0x00, 0x08, 0x94, 0x13, 0x21};
  ASSERT_TRUE(port.value().write(frame, sizeof frame, 1000ms).ok());
  ASSERT_EQ(pty_->read_master(7, 2000ms).size(), 7u);
  EXPECT_TRUE(port.value().drain().ok());
}

TEST_F(SerialPortTest, adopts_a_pty_master_and_reads_what_the_slave_side_writes) {
  // GIVEN the master end of the pair, adopted (a copy of the descriptor: the pair keeps its own)
  SerialPortConfig master_config;
  master_config.device = "pty master";
  auto master = SerialPort::adopt(::dup(pty_->master_fd()), master_config);
  ASSERT_TRUE(master.ok()) << master.status().message();
  // WHEN a port on the slave writes a frame
  auto slave = SerialPort::open(config_);
  ASSERT_TRUE(slave.ok());
  const std::uint8_t frame[7] = {0xFF, 0x03, 0x00, 0x08, 0x94, 0x13, 0x21};
  ASSERT_TRUE(slave.value().write(frame, sizeof frame, 1000ms).ok());
  // THEN the adopted master reads it
  std::vector<std::uint8_t> received;
  for (int attempt = 0; attempt < 50 && received.size() < sizeof frame; ++attempt) {
    std::uint8_t buffer[16];
    const auto got = master.value().read(buffer, sizeof buffer, 100ms);
    ASSERT_TRUE(got.ok()) << got.status().message();
    received.insert(received.end(), buffer, buffer + *got);
  }
  EXPECT_EQ(received, std::vector<std::uint8_t>(frame, frame + sizeof frame));
}

TEST_F(SerialPortTest, adopting_a_non_terminal_fails) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const auto port = SerialPort::adopt(pipe_fds[0], {});
  EXPECT_FALSE(port.ok());
  EXPECT_NE(port.status().message().find("not a terminal"), std::string::npos);
  ::close(pipe_fds[1]);
}

TEST_F(SerialPortTest, open_of_a_missing_device_says_it_does_not_exist) {
  config_.device = "/dev/mwd-no-such-tty";
  const auto port = SerialPort::open(config_);
  ASSERT_FALSE(port.ok());
  EXPECT_EQ(port.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(port.status().message().find("/dev/mwd-no-such-tty does not exist"), std::string::npos)
      << port.status().message();
}

TEST_F(SerialPortTest, open_of_a_non_terminal_says_it_is_not_a_tty) {
  // GIVEN a regular file and /dev/null, neither a terminal
  const std::string path = ::testing::TempDir() + "serial_port_not_a_tty.txt";
  std::ofstream(path) << "x";
  for (const std::string& device : {path, std::string("/dev/null")}) {
    config_.device = device;
    const auto port = SerialPort::open(config_);
    ASSERT_FALSE(port.ok()) << device;
    EXPECT_NE(port.status().message().find("not a terminal"), std::string::npos)
        << port.status().message();
  }
  std::remove(path.c_str());
}

TEST_F(SerialPortTest, open_with_unsupported_baud_lists_the_supported_ones) {
  config_.baud = 14400;
  const auto port = SerialPort::open(config_);
  ASSERT_FALSE(port.ok());
  EXPECT_EQ(port.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(port.status().message().find("14400"), std::string::npos);
  EXPECT_NE(port.status().message().find("4800, 9600, 19200"), std::string::npos);
}

TEST_F(SerialPortTest, closed_port_reports_errors_instead_of_touching_a_descriptor) {
  auto port = SerialPort::open(config_);
  ASSERT_TRUE(port.ok());
  SerialPort moved = std::move(port).value();
  moved.close();
  EXPECT_FALSE(moved.is_open());
  const std::uint8_t byte = 0xFF;
  EXPECT_FALSE(moved.write(&byte, 1, 0ms).ok());
}

}  // namespace
}  // namespace mwd::serial
