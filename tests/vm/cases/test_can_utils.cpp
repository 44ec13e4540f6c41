// can-utils on the guest's vcan0: the tools the project records and replays CAN traffic with
// (cangen, candump -L / -l, canplayer, cansend) and their log format. Runs inside the VM.

#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <regex>
#include <string>
#include <vector>

#include "mwd/test/process.hpp"
#include "vm_support.hpp"

namespace mwd::vm {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// A frame no case sends otherwise: candump shows it once it is listening.
constexpr const char* kProbeFrame = "7FF#50524F4245";
// Sent after the traffic under test: once candump shows it, it has seen everything before it.
constexpr const char* kEndFrame = "7FE#454E44";

// The part of a candump -L / -l line after "(timestamp) interface ", or "" for other lines.
std::string compact_of_log_line(const std::string& line) {
  static const std::regex kLogLine(R"(^\(\d+\.\d{6}\) (\w+) (\S+)$)");
  std::smatch match;
  if (!std::regex_match(line, match, kLogLine)) return "";
  return match[2].str();
}

class CanUtilsTest : public ::testing::Test {
 protected:
  // Sends probe frames until candump prints one: then it is bound and listening.
  static bool wait_until_listening(test::ChildProcess& candump) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const auto probe = test::run_process({can_util("cansend"), kInterface, kProbeFrame});
      if (probe.exit_code != 0) return false;
      if (candump.wait_for_output(kProbeFrame, milliseconds(200))) return true;
    }
    return false;
  }

  // Sends the end frame and waits until candump has printed it.
  static bool wait_until_caught_up(test::ChildProcess& candump) {
    const auto end = test::run_process({can_util("cansend"), kInterface, kEndFrame});
    return end.exit_code == 0 && candump.wait_for_output(kEndFrame, seconds(10));
  }
};

TEST_F(CanUtilsTest, candump_sees_every_frame_cangen_sends) {
  // GIVEN candump -L listening on vcan0
  test::ChildProcess candump({can_util("candump"), "-L", kInterface});
  ASSERT_TRUE(candump.started());
  ASSERT_TRUE(wait_until_listening(candump)) << "candump never showed the probe: " << candump.err();

  // WHEN cangen sends 100 frames with id 0x181 and 8 data bytes, 1 ms apart
  const auto cangen = test::run_process(
      {can_util("cangen"), kInterface, "-n", "100", "-g", "1", "-I", "181", "-L", "8"});
  ASSERT_EQ(cangen.exit_code, 0) << cangen.err;
  ASSERT_TRUE(wait_until_caught_up(candump)) << candump.err();
  candump.send(SIGINT);
  EXPECT_EQ(candump.wait_for_exit(seconds(10)), 0) << candump.err();

  // THEN candump printed exactly 100 lines "(timestamp) vcan0 181#<16 hex digits>"
  static const std::regex kGenerated(R"(^181#[0-9A-F]{16}$)");
  int generated = 0;
  for (const std::string& line : lines_of(candump.out())) {
    const std::string compact = compact_of_log_line(line);
    ASSERT_FALSE(compact.empty()) << "not a log line: '" << line << "'";
    if (compact.rfind("181#", 0) == 0) {
      EXPECT_TRUE(std::regex_match(compact, kGenerated)) << line;
      EXPECT_NE(line.find(") vcan0 181#"), std::string::npos) << line;
      ++generated;
    }
  }
  EXPECT_EQ(generated, 100);
}

TEST_F(CanUtilsTest, canplayer_replays_what_candump_logged) {
  // GIVEN candump -l writing its log file in a directory of its own, and ending by itself after
  // the five frames under test (-n 5: a SIGINT could end it before it read the last ones)
  const std::vector<std::string> sent{"123#DEADBEEF", "12345678#0011", "321#R", "456#",
                                      "7F0#0102030405060708"};
  char directory_template[] = "/tmp/candump-XXXXXX";
  const char* directory = mkdtemp(directory_template);
  ASSERT_NE(directory, nullptr) << std::strerror(errno);
  char previous_directory[4096];
  ASSERT_NE(getcwd(previous_directory, sizeof previous_directory), nullptr);
  ASSERT_EQ(chdir(directory), 0);  // candump -l writes candump-<date>.log in its working directory
  const int receivers_before = kernel_can_receivers(kInterface);
  ASSERT_GE(receivers_before, 0) << "no /proc/net/can/rcvlist_all";
  test::ChildProcess candump(
      {can_util("candump"), "-l", "-n", std::to_string(sent.size()), kInterface});
  ASSERT_EQ(chdir(previous_directory), 0);
  ASSERT_TRUE(candump.started());
  // It prints nothing while logging: its socket in the kernel's receive list says it listens.
  ASSERT_TRUE(test::eventually([&] { return kernel_can_receivers(kInterface) > receivers_before; },
                               seconds(10)))
      << "candump -l never bound to vcan0: " << candump.err();

  // WHEN frames of every kind go out: standard, extended, remote, empty, full
  for (const std::string& frame : sent) {
    const auto send = test::run_process({can_util("cansend"), kInterface, frame});
    ASSERT_EQ(send.exit_code, 0) << frame << ": " << send.err;
  }
  ASSERT_EQ(candump.wait_for_exit(seconds(10)), 0) << candump.err();

  // THEN the log has one "(timestamp) vcan0 <frame>" line per frame sent, in order
  std::string log_path;
  DIR* listing = opendir(directory);
  ASSERT_NE(listing, nullptr);
  while (dirent* entry = readdir(listing)) {
    const std::string name = entry->d_name;
    if (name.rfind("candump-", 0) == 0 && name.size() > 4 &&
        name.compare(name.size() - 4, 4, ".log") == 0) {
      log_path = std::string(directory) + "/" + name;
    }
  }
  closedir(listing);
  ASSERT_FALSE(log_path.empty()) << "candump -l wrote no candump-*.log in " << directory;
  const std::string log_text = read_text(log_path);
  std::vector<std::string> logged;
  for (const std::string& line : lines_of(log_text)) {
    static const std::regex kFormat(R"(^\(\d+\.\d{6}\) vcan0 ([0-9A-F]{3}|[0-9A-F]{8})#\S*$)");
    EXPECT_TRUE(std::regex_match(line, kFormat)) << "'" << line << "'";
    logged.push_back(compact_of_log_line(line));
  }
  EXPECT_EQ(logged, sent);

  // WHEN canplayer replays the log onto vcan0
  RawCanSocket listener;
  ASSERT_TRUE(listener.ok()) << listener.error();
  const auto player = test::run_process({can_util("canplayer"), "-I", log_path, "vcan0=vcan0"});
  ASSERT_EQ(player.exit_code, 0) << player.err;

  // THEN the bus carries the logged frames again, every one, in order
  std::vector<std::string> replayed;
  while (replayed.size() < logged.size()) {
    const std::optional<can_frame> frame = listener.receive(seconds(5));
    if (!frame.has_value()) break;
    replayed.push_back(to_compact(*frame));
  }
  EXPECT_EQ(replayed, logged);
  EXPECT_FALSE(listener.receive(milliseconds(200)).has_value()) << "more frames than logged";
}

}  // namespace
}  // namespace mwd::vm
