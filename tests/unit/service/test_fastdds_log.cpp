// Fast DDS's own log in the service's logger: one format, levels mapped, text escaped.
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/log/Log.hpp>

#include "mwd/service/fastdds_log.hpp"

namespace mwd::service {
namespace {

namespace fdds = eprosima::fastdds::dds;

// Fast DDS's log routed into a logger at info that writes "level [name] text" to a string.
class FastDdsLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    logger_->set_pattern("%l [%n] %v");
    logger_->set_level(spdlog::level::info);
    route_fastdds_log(logger_);
  }
  // Fast DDS keeps its consumer: it must not write to out_ after the case.
  void TearDown() override { route_fastdds_log(std::make_shared<spdlog::logger>("mwd-test-off")); }
  std::ostringstream out_;
  std::shared_ptr<spdlog::logger> logger_ = std::make_shared<spdlog::logger>(
      "mwd-test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out_));
};

TEST_F(FastDdsLogTest, entries_reach_the_logger_escaped_with_their_level) {
  EXPECT_EQ(fdds::Log::GetVerbosity(), fdds::Log::Kind::Warning);
  // WHEN Fast DDS logs an error quoting a peer's text with a line break, and a warning
  fdds::Log::QueueLog("participant 'x\nerror [mwd-test] forged' refused",
                      fdds::Log::Context{__FILE__, __LINE__, __func__, "RTPS_PDP"},
                      fdds::Log::Kind::Error);
  fdds::Log::QueueLog("port in use", fdds::Log::Context{__FILE__, __LINE__, __func__, "SHM"},
                      fdds::Log::Kind::Warning);
  flush_fastdds_log();
  // THEN each is one line of the logger's, at its level, the line break escaped
  EXPECT_EQ(out_.str(),
            "error [mwd-test] fastdds RTPS_PDP: participant 'x\\nerror [mwd-test] forged' "
            "refused\n"
            "warning [mwd-test] fastdds SHM: port in use\n");
}

TEST_F(FastDdsLogTest, a_run_of_one_repeated_entry_is_its_first_line_and_a_count) {
  // WHEN a secured handshake's warning comes 300 times, then another, then the first 5 times
  const auto warn = [](const char* message) {
    fdds::Log::QueueLog(message,
                        fdds::Log::Context{__FILE__, __LINE__, __func__, "SECURITY_CRYPTO"},
                        fdds::Log::Kind::Warning);
  };
  for (int n = 0; n < 300; ++n) warn("No key material yet");
  warn("other {} text");
  for (int n = 0; n < 5; ++n) warn("No key material yet");
  flush_fastdds_log();
  // THEN each run is its first line and the count of the rest, the last counted at the flush
  EXPECT_EQ(out_.str(),
            "warning [mwd-test] fastdds SECURITY_CRYPTO: No key material yet\n"
            "warning [mwd-test] fastdds SECURITY_CRYPTO: No key material yet (299 more times)\n"
            "warning [mwd-test] fastdds SECURITY_CRYPTO: other {} text\n"
            "warning [mwd-test] fastdds SECURITY_CRYPTO: No key material yet\n"
            "warning [mwd-test] fastdds SECURITY_CRYPTO: No key material yet (4 more times)\n");
}

TEST_F(FastDdsLogTest, fast_dds_verbosity_follows_the_logger_level) {
  auto logger = std::make_shared<spdlog::logger>("mwd-test-level");
  logger->set_level(spdlog::level::debug);
  route_fastdds_log(logger);
  EXPECT_EQ(fdds::Log::GetVerbosity(), fdds::Log::Kind::Info);
  logger->set_level(spdlog::level::err);
  route_fastdds_log(logger);
  EXPECT_EQ(fdds::Log::GetVerbosity(), fdds::Log::Kind::Error);
}

}  // namespace
}  // namespace mwd::service
