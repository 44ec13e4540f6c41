// HistoryCatchUp on an InProcessBus: when it reads the kept attitude history, and that what the
// history brings reaches its handler. (Over Fast DDS, the durable replay and the early end are
// the rig tests': gateway restarts, SIGKILL chaos, cuts of the hosts tests.)
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "mwd/gateway/history_catch_up.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::gateway {
namespace {

using namespace std::chrono_literals;

// Polls until `done` holds; false after 10 s (a failure, not a measured time).
bool eventually(const std::function<bool()>& done) {
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

transport::WriterId writer_of(std::uint8_t n) {
  transport::WriterId id{};
  id[15] = n;
  return id;
}

class HistoryCatchUpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto history = bus_.attitude_history_writer();
    ASSERT_TRUE(history.ok()) << history.status().message();
    history_ = std::move(history).value();
    HistoryCatchUp::Options options;
    // The in-process bus cannot tell matching and replays nothing: a catch-up lasts
    // match_timeout, or hold after the first history sample.
    options.hold = 100ms;
    options.match_timeout = 100ms;
    catch_up_ = std::make_unique<HistoryCatchUp>(
        bus_, [this](const transport::AttitudeMsg&, const transport::ReceiveInfo&) { ++got_; },
        options, spdlog::null_logger_mt("catch-up-" + std::to_string(++instances_)));
  }

  // Waits until `count` catch-ups were made and none is open. A request is made within
  // observe() (its return value), so the negative cases are exact, not timed.
  bool settled(std::uint64_t count) {
    return eventually(
        [&] { return catch_up_->catch_ups() == count && history_->matched_readers() == 0; });
  }

  transport::InProcessBus bus_;
  std::unique_ptr<transport::Writer<transport::AttitudeMsg>> history_;
  std::atomic<int> got_{0};
  std::unique_ptr<HistoryCatchUp> catch_up_;
  static inline int instances_ = 0;
};

TEST_F(HistoryCatchUpTest, reads_the_history_at_start_and_hands_it_to_the_handler) {
  ASSERT_TRUE(eventually([this] { return history_->matched_readers() == 1; }));
  transport::AttitudeMsg attitude;
  attitude.tool_id = "tool-1";
  attitude.sequence = 7;
  ASSERT_TRUE(history_->write(attitude).ok());
  EXPECT_EQ(got_.load(), 1);
  EXPECT_TRUE(settled(1));
  ASSERT_TRUE(history_->write(attitude).ok());  // nobody reads it in steady state
  EXPECT_EQ(got_.load(), 1);
}

TEST_F(HistoryCatchUpTest, a_sequence_jump_reads_it_again_consecutive_sequences_do_not) {
  EXPECT_TRUE(settled(1));
  EXPECT_TRUE(catch_up_->observe("tool-1", writer_of(1), 10, 10));  // a writer not seen: read
  EXPECT_TRUE(settled(2));
  EXPECT_FALSE(catch_up_->observe("tool-1", writer_of(1), 11, 11));
  EXPECT_FALSE(catch_up_->observe("tool-1", writer_of(1), 12, 12));
  EXPECT_TRUE(settled(2));
  EXPECT_TRUE(catch_up_->observe("tool-1", writer_of(1), 15, 15));  // 13 and 14 missed
  EXPECT_TRUE(settled(3));
  EXPECT_EQ(catch_up_->live_gaps(), 1U);
  EXPECT_FALSE(catch_up_->observe("tool-1", writer_of(1), 0, 0));  // its numbering starts again
  EXPECT_FALSE(catch_up_->observe("tool-1", writer_of(1), 1, 1));
  EXPECT_TRUE(settled(3));
}

TEST_F(HistoryCatchUpTest, a_new_writer_reads_it_a_new_tool_of_a_known_writer_does_not) {
  EXPECT_TRUE(settled(1));
  EXPECT_TRUE(catch_up_->observe("tool-1", writer_of(1), 10, 10));
  EXPECT_TRUE(settled(2));
  EXPECT_FALSE(catch_up_->observe("tool-2", writer_of(1), 3, 3));  // the same solver's
  EXPECT_TRUE(settled(2));
  EXPECT_TRUE(
      catch_up_->observe("tool-1", writer_of(2), 11, 11));  // another solver: an owner change
  EXPECT_TRUE(settled(3));
  EXPECT_EQ(catch_up_->owner_changes(), 1U);
  EXPECT_EQ(catch_up_->live_gaps(), 0U);
}

}  // namespace
}  // namespace mwd::gateway
