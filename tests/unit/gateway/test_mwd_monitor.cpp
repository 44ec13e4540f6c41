// mwd-monitor as a real process on a real pty: it decodes the frames written at the far end,
// resynchronises after corrupt bytes and reports them with --stats, and stops on a signal.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/null_sink.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/gateway/gateway_service.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/serial/serial_port.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;
using serial::test_support::PtyPair;

Bytes frame(double inc, double az, double tf, std::uint8_t header = core::kDefaultLegacyHeader) {
  const auto bytes = core::encode_legacy_frame({inc, az, tf}, header);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  return bytes.ok() ? Bytes(bytes->begin(), bytes->end()) : Bytes{};
}

void append(Bytes& to, const Bytes& from) {
  to.insert(to.end(), from.begin(), from.end());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The value of `key=` in the --stats line.
long long stat(const std::string& err, const std::string& key) {
  const auto at = err.find(key + "=");
  if (at == std::string::npos) return -1;
  return std::stoll(err.substr(at + key.size() + 1));
}

class MwdMonitorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto pty = PtyPair::open();
    ASSERT_TRUE(pty.ok()) << pty.status().message();
    pty_.emplace(std::move(pty).value());
  }
  std::optional<PtyPair> pty_;
};

TEST_F(MwdMonitorTest, decodes_frames_and_reports_corrupt_bytes_in_stats) {
  // GIVEN a line carrying a good frame, noise, a frame with a non-BCD digit, a frame cut short
  // by the next header, and two good frames
  Bytes line = frame(30.0, 89.4, 132.1);
  append(line, {0x12, 0xAB, 0x34});                          // 3 bytes of noise
  append(line, {0xFF, 0x01, 0x2A, 0x00, 0x00, 0x00, 0x00});  // non-BCD digit 'A'
  append(line, {0xFF, 0x01, 0x23});                          // truncated by the next header
  append(line, frame(0.0, 359.9, 0.1));
  append(line, frame(180.0, 0.0, 270.5));
  ASSERT_TRUE(pty_->write_master(line).ok());
  // WHEN mwd-monitor reads it as CSV, for three frames
  const auto result = test::run_process({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--csv",
                                         "--count", "3", "--stats", "--seconds", "20"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // THEN it prints the header and the three good frames in order
  const auto lines = lines_of(result.out);
  ASSERT_EQ(lines.size(), 4u) << result.out;
  EXPECT_EQ(lines[0], "frame,t_received_ns,inc_deg,azi_deg,tf_deg");
  auto fields = [](const std::string& row) {
    std::vector<std::string> out;
    std::istringstream in(row);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::vector<std::string>> expected{
      {"1", "30.0", "89.4", "132.1"}, {"2", "0.0", "359.9", "0.1"}, {"3", "180.0", "0.0", "270.5"}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto row = fields(lines[i + 1]);
    ASSERT_EQ(row.size(), 5u) << lines[i + 1];
    EXPECT_EQ(row[0], expected[i][0]);
    EXPECT_GT(std::stoll(row[1]), 1500000000000000000LL);  // wall clock ns, after 2017
    EXPECT_EQ(row[2], expected[i][1]);
    EXPECT_EQ(row[3], expected[i][2]);
    EXPECT_EQ(row[4], expected[i][3]);
  }
  // AND --stats accounts for every corrupt byte
  EXPECT_EQ(stat(result.err, "frames"), 3) << result.err;
  EXPECT_EQ(stat(result.err, "bad_bytes"), 3 + 4);  // the noise, and 00 00 00 00 after 'A'
  EXPECT_EQ(stat(result.err, "non_bcd_digits"), 1);
  EXPECT_EQ(stat(result.err, "rejected"), 2);
  EXPECT_EQ(stat(result.err, "truncated"), 1);
  EXPECT_EQ(stat(result.err, "out_of_range"), 0);
}

TEST_F(MwdMonitorTest, prints_a_human_line_per_frame_with_a_configured_header) {
  // GIVEN frames with header 0xF7, and a 0xFF-headed frame the monitor must not take
  Bytes line = frame(12.3, 45.6, 78.9, 0xF7);
  append(line, frame(1.0, 2.0, 3.0));
  append(line, frame(99.9, 199.9, 299.9, 0xF7));
  ASSERT_TRUE(pty_->write_master(line).ok());
  const auto result = test::run_process({MWD_MONITOR_BIN, "--device", pty_->slave_path(),
                                         "--header", "0xF7", "--count", "2", "--seconds", "20"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out,
            "frame 1: inc  12.3 deg  az  45.6 deg  tf  78.9 deg\n"
            "frame 2: inc  99.9 deg  az 199.9 deg  tf 299.9 deg\n");
}

TEST_F(MwdMonitorTest, reads_the_line_from_a_config_file) {
  const std::string config = ::testing::TempDir() + "mwd_monitor_config.yaml";
  std::ofstream(config) << "log_level: warn\nserial:\n  device: " << pty_->slave_path()
                        << "\n  baud: 19200\n  header: 0xFE\n";
  ASSERT_TRUE(pty_->write_master(frame(5.0, 6.0, 7.0, 0xFE)).ok());
  const auto result = test::run_process(
      {MWD_MONITOR_BIN, "--config", config, "--csv", "--count", "1", "--seconds", "20"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto lines = lines_of(result.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find(",5.0,6.0,7.0"), std::string::npos) << lines[1];
  std::remove(config.c_str());
}

TEST_F(MwdMonitorTest, stops_cleanly_on_sigterm_and_sigint) {
  for (int sig : {SIGTERM, SIGINT}) {
    // GIVEN a monitor that has printed one frame and waits for more
    test::ChildProcess monitor({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--stats"});
    ASSERT_TRUE(monitor.started());
    ASSERT_TRUE(pty_->write_master(frame(1.0, 2.0, 3.0)).ok());
    ASSERT_TRUE(monitor.wait_for_output("frame 1:", 10000ms)) << monitor.out() << monitor.err();
    // WHEN it is signalled
    monitor.send(sig);
    // THEN it exits 0 and still prints its stats
    EXPECT_EQ(monitor.wait_for_exit(10000ms), 0) << monitor.err();
    EXPECT_EQ(stat(monitor.err(), "frames"), 1) << monitor.err();
  }
}

TEST_F(MwdMonitorTest, a_line_that_goes_away_is_exit_1_with_a_message) {
  // GIVEN a monitor reading a line
  test::ChildProcess monitor({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--stats"});
  ASSERT_TRUE(monitor.started());
  ASSERT_TRUE(pty_->write_master(frame(1.0, 2.0, 3.0)).ok());
  ASSERT_TRUE(monitor.wait_for_output("frame 1:", 10000ms)) << monitor.err();
  // WHEN the far end disappears (a pulled adapter)
  pty_->close_master();
  // THEN it stops with status 1, says why, and still reports its counts
  EXPECT_EQ(monitor.wait_for_exit(10000ms), 1) << monitor.err();
  EXPECT_NE(monitor.err().find(pty_->slave_path()), std::string::npos) << monitor.err();
  EXPECT_EQ(stat(monitor.err(), "frames"), 1) << monitor.err();
}

TEST_F(MwdMonitorTest, seconds_limit_ends_the_run_and_a_missed_count_is_exit_4) {
  ASSERT_TRUE(pty_->write_master(frame(1.0, 2.0, 3.0)).ok());
  const auto enough =
      test::run_process({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--seconds", "0.5"});
  EXPECT_EQ(enough.exit_code, 0) << enough.err;
  EXPECT_EQ(lines_of(enough.out).size(), 1u);
  const auto missed = test::run_process(
      {MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--count", "5", "--seconds", "0.3"});
  EXPECT_EQ(missed.exit_code, 4);
}

TEST_F(MwdMonitorTest, decodes_what_the_gateway_writes_across_a_relayed_line) {
  // GIVEN the gateway writing to one pty and mwd-monitor reading another, the test copying
  // bytes from the one line to the other as a null-modem cable would
  auto gateway_line = PtyPair::open();
  ASSERT_TRUE(gateway_line.ok());
  const std::string store_path =
      ::testing::TempDir() + "mwd_monitor_relay_" + std::to_string(::getpid()) + ".sqlite";
  auto store = log_store::LogStore::open({store_path});
  ASSERT_TRUE(store.ok()) << store.status().message();
  auto logger = std::make_shared<spdlog::logger>("relay-test",
                                                 std::make_shared<spdlog::sinks::null_sink_mt>());
  transport::InProcessBus bus;
  {
    log_store::LogWriter log_writer(std::move(store).value(), {}, logger);
    gateway::GatewayConfig config;
    config.line.device = gateway_line.value().slave_path();
    config.tool_id = "tool-1";
    gateway::GatewayService service(bus, log_writer, config, logger);
    ASSERT_TRUE(service.start().ok());
    std::atomic<bool> relaying{true};
    std::thread relay([&] {
      while (relaying.load()) {
        const auto bytes = gateway_line.value().read_master(7, 20ms);
        if (!bytes.empty()) {
          EXPECT_TRUE(pty_->write_master(bytes).ok());
        }
      }
    });
    test::ChildProcess monitor(
        {MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--csv", "--count", "3", "--stats"});
    ASSERT_TRUE(monitor.wait_for_output("frame,", 10000ms)) << monitor.err();
    // WHEN three attitudes are published, each after the previous one was shown
    auto writer = bus.writer<transport::AttitudeMsg>();
    ASSERT_TRUE(writer.ok());
    const std::vector<std::array<double, 3>> values{
        {30.0, 89.4, 132.1}, {45.06, 180.0, 0.04}, {179.96, 359.9, 12.3}};
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto& [inc, az, tf] = values[i];
      transport::AttitudeMsg msg;
      msg.tool_id = "tool-1";
      msg.sequence = i + 1;
      msg.inclination_deg = inc;
      msg.azimuth_magnetic_deg = az;
      msg.toolface_deg = tf;
      ASSERT_TRUE((*writer)->write(msg).ok());
      ASSERT_TRUE(monitor.wait_for_output("\n" + std::to_string(i + 1) + ",", 10000ms))
          << monitor.out();
    }
    // THEN the monitor shows them, rounded to tenths, and counts nothing corrupt
    EXPECT_EQ(monitor.wait_for_exit(10000ms), 0) << monitor.err();
    relaying = false;
    relay.join();
    const auto lines = lines_of(monitor.out());
    ASSERT_EQ(lines.size(), 4u) << monitor.out();
    EXPECT_NE(lines[1].find(",30.0,89.4,132.1"), std::string::npos) << lines[1];
    EXPECT_NE(lines[2].find(",45.1,180.0,0.0"), std::string::npos) << lines[2];
    EXPECT_NE(lines[3].find(",180.0,359.9,12.3"), std::string::npos) << lines[3];
    EXPECT_EQ(stat(monitor.err(), "bad_bytes"), 0) << monitor.err();
    EXPECT_EQ(stat(monitor.err(), "rejected"), 0);
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((store_path + suffix).c_str());
}

TEST_F(MwdMonitorTest, pty_link_gives_the_writer_a_line_that_survives_its_restarts) {
  // GIVEN a monitor that makes its own pseudo-terminal, linked where the gateway will look
  const std::string link = ::testing::TempDir() + "mwd_monitor_link_" + std::to_string(::getpid());
  std::remove(link.c_str());
  test::ChildProcess monitor(
      {MWD_MONITOR_BIN, "--pty-link", link, "--csv", "--count", "2", "--stats"});
  ASSERT_TRUE(monitor.wait_for_output("frame,", 10000ms)) << monitor.err();
  char target[256] = {};
  ASSERT_GT(::readlink(link.c_str(), target, sizeof target - 1), 0) << "no link at " << link;
  EXPECT_EQ(std::string(target).rfind("/dev/pts/", 0), 0u) << target;
  // WHEN a writer opens the link, sends a frame and closes, then another does the same
  serial::SerialPortConfig config;
  config.device = link;
  const std::vector<Bytes> frames{frame(10.0, 20.0, 30.0), frame(40.0, 50.0, 60.0)};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Bytes& bytes = frames[i];
    auto writer = serial::SerialPort::open(config);
    ASSERT_TRUE(writer.ok()) << writer.status().message();
    const auto written = writer.value().write(bytes.data(), bytes.size(), 1000ms);
    ASSERT_TRUE(written.ok());
    ASSERT_EQ(*written, bytes.size());
    ASSERT_TRUE(monitor.wait_for_output("\n" + std::to_string(i + 1) + ",", 10000ms))
        << monitor.out() << monitor.err();
  }
  // THEN both frames were read, the monitor ends cleanly and removes its link
  EXPECT_EQ(monitor.wait_for_exit(10000ms), 0) << monitor.err();
  const auto lines = lines_of(monitor.out());
  ASSERT_EQ(lines.size(), 3u) << monitor.out();
  EXPECT_NE(lines[1].find(",10.0,20.0,30.0"), std::string::npos);
  EXPECT_NE(lines[2].find(",40.0,50.0,60.0"), std::string::npos);
  EXPECT_EQ(stat(monitor.err(), "bad_bytes"), 0);
  struct stat info {};
  EXPECT_NE(::lstat(link.c_str(), &info), 0) << "link left behind";
}

TEST_F(MwdMonitorTest, pty_link_refuses_to_replace_a_regular_file) {
  const std::string path = ::testing::TempDir() + "mwd_monitor_not_a_link";
  std::ofstream(path) << "keep me";
  const auto result = test::run_process({MWD_MONITOR_BIN, "--pty-link", path});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("not a symbolic link"), std::string::npos) << result.err;
  std::ifstream kept(path);
  std::string text;
  std::getline(kept, text);
  EXPECT_EQ(text, "keep me");
  std::remove(path.c_str());
}

TEST_F(MwdMonitorTest, missing_device_is_a_clear_error_and_exit_3) {
  const auto result = test::run_process({MWD_MONITOR_BIN, "--device", "/dev/mwd-no-such-tty"});
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.err.find("/dev/mwd-no-such-tty does not exist"), std::string::npos)
      << result.err;
}

TEST_F(MwdMonitorTest, rejects_bad_line_settings_and_bcd_headers) {
  const auto baud =
      test::run_process({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--baud", "12345"});
  EXPECT_EQ(baud.exit_code, 2);
  EXPECT_NE(baud.err.find("supported: 300"), std::string::npos) << baud.err;
  const auto header =
      test::run_process({MWD_MONITOR_BIN, "--device", pty_->slave_path(), "--header", "0x42"});
  EXPECT_EQ(header.exit_code, 2);
  EXPECT_NE(header.err.find("valid BCD byte"), std::string::npos) << header.err;
}

TEST_F(MwdMonitorTest, has_help_and_version) {
  const auto help = test::run_process({MWD_MONITOR_BIN, "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--csv"), std::string::npos);
  const auto version = test::run_process({MWD_MONITOR_BIN, "--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("mwd-monitor "), std::string::npos);
}

}  // namespace
}  // namespace mwd
