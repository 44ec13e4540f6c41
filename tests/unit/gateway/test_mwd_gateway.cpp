// mwd-gateway as a real process: attitudes published on a private DDS domain (loopback
// profile) come out as frames on a real pty and rows in a real SQLite file; bad configs and a
// missing device stop it at start-up with a message.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd {
namespace {

using namespace std::chrono_literals;
using serial::test_support::PtyPair;

constexpr int kTestDomain = 91;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "mwd_gateway_" + std::to_string(::getpid()) + "_" + name;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

void remove_store(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
}

transport::AttitudeMsg attitude(const std::string& tool, std::uint64_t sequence, double inc,
                                double az, double tf, std::uint32_t qc = 0) {
  transport::AttitudeMsg msg;
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence);
  msg.inclination_deg = inc;
  msg.azimuth_magnetic_deg = az;
  msg.toolface_deg = tf;
  msg.qc = qc;
  msg.model = "exact";
  return msg;
}

class MwdGatewayTest : public ::testing::Test {};

TEST_F(MwdGatewayTest, missing_serial_device_is_a_clear_error_at_startup) {
  const std::string store = temp_path("missing.sqlite");
  const auto result = test::run_process({MWD_GATEWAY_BIN, "--device", "/dev/mwd-no-such-tty",
                                         "--tool-id", "tool-1", "--log-store", store});
  EXPECT_EQ(result.exit_code, 3);  // a device that could not be opened
  EXPECT_NE(result.err.find("serial device /dev/mwd-no-such-tty does not exist"), std::string::npos)
      << result.err;
  remove_store(store);
}

TEST_F(MwdGatewayTest, malformed_yaml_config_exits_non_zero_naming_the_line) {
  const std::string config = write_file("malformed.yaml", "serial:\n  device: [unclosed\n");
  const auto result = test::run_process({MWD_GATEWAY_BIN, "--config", config});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find(config), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line "), std::string::npos) << result.err;
  std::remove(config.c_str());
}

TEST_F(MwdGatewayTest, bad_config_values_exit_non_zero_with_the_key) {
  struct Case {
    std::string yaml;
    std::string expected;
  };
  for (const Case& c :
       {Case{"serial: {device: /dev/null, tool_id: t, baud: 9601}\n", "9601"},
        Case{"serial: {tool_id: t}\nlog_store: {path: x}\nbogus: 1\n", "bogus"},
        Case{"serial: {device: /dev/null, tool_id: ''}\nlog_store: {path: x}\n", "tool id"},
        Case{"serial: {device: /dev/null}\n", "log store"},
        Case{"serial: {device: /dev/null}\nlog_store: {path: x, max_backlog: 0}\n",
             "log_store.max_backlog: must be at least 1"},
        Case{"serial: {device: /dev/null}\nlog_store: {path: x, max_backlog: 100}\n",
             "max_backlog / --log-max-backlog (100) is below log_store.batch_size (256)"},
        Case{"bus: {domain_id: 999}\n", "domain_id"}}) {
    const std::string config = write_file("bad.yaml", c.yaml);
    const auto result = test::run_process({MWD_GATEWAY_BIN, "--config", config});
    EXPECT_EQ(result.exit_code, 2) << c.yaml;
    EXPECT_NE(result.err.find(c.expected), std::string::npos) << c.yaml << result.err;
    std::remove(config.c_str());
  }
}

TEST_F(MwdGatewayTest, has_help_and_version) {
  const auto help = test::run_process({MWD_GATEWAY_BIN, "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--tool-id"), std::string::npos);
  const auto version = test::run_process({MWD_GATEWAY_BIN, "--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("mwd-gateway "), std::string::npos);
}

TEST_F(MwdGatewayTest, frames_attitudes_from_the_bus_and_logs_every_tool) {
  // GIVEN a gateway on a pty, configured by file with a flag overriding the tool
  auto pty = PtyPair::open();
  ASSERT_TRUE(pty.ok()) << pty.status().message();
  const std::string store = temp_path("run.sqlite");
  remove_store(store);
  const std::string config = write_file(
      "run.yaml", "log_level: info\nhealth_interval_ms: 200\nbus:\n  domain_id: " +
                      std::to_string(kTestDomain) + "\n  qos_file: " + MWD_QOS_TEST_FILE +
                      "\nserial:\n  device: " + pty.value().slave_path() +
                      "\n  baud: 9600\n  tool_id: wrong-tool\nlog_store:\n  path: " + store +
                      "\n  flush_interval_ms: 20\n");
  test::ChildProcess gateway({MWD_GATEWAY_BIN, "--config", config, "--tool-id", "tool-1"});
  ASSERT_TRUE(gateway.started());

  transport::FastDdsBusConfig bus_config;
  bus_config.domain_id = kTestDomain;
  bus_config.qos_file = MWD_QOS_TEST_FILE;
  bus_config.participant_name = "gateway-test";
  auto bus = transport::make_fastdds_bus(bus_config);
  ASSERT_TRUE(bus.ok()) << bus.status().message();
  auto writer = bus.value()->writer<transport::AttitudeMsg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();

  core::LegacyFrameDecoder decoder;
  std::vector<core::LegacyFrameValues> frames;
  auto read_frames = [&](std::chrono::milliseconds timeout) {
    const auto bytes = pty.value().read_master(7, timeout);
    decoder.push(bytes.data(), bytes.size(), frames);
  };

  // WHEN probe attitudes are published until the gateway has matched and framed one
  std::uint64_t sequence = 0;
  for (int i = 0; i < 200 && frames.empty(); ++i) {
    ASSERT_TRUE((*writer)->write(attitude("tool-1", ++sequence, 1.0, 2.0, 3.0)).ok());
    read_frames(50ms);
  }
  ASSERT_FALSE(frames.empty()) << gateway.err();
  while (!pty.value().read_master(7, 100ms).empty()) {
  }
  // AND then an invalid attitude, another tool's, and a valid one
  frames.clear();
  ASSERT_TRUE(
      (*writer)->write(attitude("tool-1", ++sequence, 5.0, 6.0, 7.0, core::kQcNonFinite)).ok());
  ASSERT_TRUE((*writer)->write(attitude("tool-2", 1, 8.0, 9.0, 10.0)).ok());
  ASSERT_TRUE((*writer)->write(attitude("tool-1", ++sequence, 30.0, 89.4, 132.1)).ok());
  for (int i = 0; i < 50 && frames.empty(); ++i) read_frames(100ms);
  // THEN the one frame that follows is the valid attitude of the line's tool
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_DOUBLE_EQ(frames[0].inclination_deg, 30.0);
  EXPECT_DOUBLE_EQ(frames[0].azimuth_deg, 89.4);
  EXPECT_DOUBLE_EQ(frames[0].toolface_deg, 132.1);
  EXPECT_EQ(decoder.stats().rejected_frames, 0u);
  EXPECT_EQ(decoder.stats().bad_bytes, 0u);

  // WHEN it is stopped with SIGTERM
  gateway.send(SIGTERM);
  // THEN it exits 0, logs its counters, and the log store holds every attitude of every tool
  EXPECT_EQ(gateway.wait_for_exit(20000ms), 0) << gateway.err();
  EXPECT_NE(gateway.err().find("at shutdown: attitudes_received="), std::string::npos)
      << gateway.err();
  EXPECT_NE(gateway.err().find("rejected=1"), std::string::npos) << gateway.err();
  EXPECT_NE(gateway.err().find("other_tools=1"), std::string::npos) << gateway.err();
  log_store::LogStoreConfig read_config{store};
  read_config.read_only = true;
  auto log = log_store::LogStore::open(read_config);
  ASSERT_TRUE(log.ok()) << log.status().message();
  // (probes written before the gateway matched never reached it: count what it received)
  const std::string key = "at shutdown: attitudes_received=";
  const auto at = gateway.err().find(key);
  ASSERT_NE(at, std::string::npos);
  const std::uint64_t received = std::stoull(gateway.err().substr(at + key.size()));
  EXPECT_EQ(*log.value()->count(), received);
  EXPECT_EQ(*log.value()->count("tool-2"), 1u);
  log_store::LogStore::Query last_two;
  last_two.tool_id = "tool-1";
  last_two.t_from_ns = static_cast<std::int64_t>(sequence - 1);
  const auto rows = log.value()->query(last_two);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows.value().size(), 2u);
  EXPECT_EQ(rows.value()[0].attitude.qc, core::kQcNonFinite);
  EXPECT_DOUBLE_EQ(rows.value()[1].attitude.azimuth_magnetic_deg, 89.4);
  std::remove(config.c_str());
  remove_store(store);
}

}  // namespace
}  // namespace mwd
