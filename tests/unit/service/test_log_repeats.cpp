// A repeated log line collapsed into its first line and a count.
#include <chrono>

#include <gtest/gtest.h>

#include "mwd/service/log_repeats.hpp"

namespace mwd::service {
namespace {

using namespace std::chrono_literals;

class LogRepeatsTest : public ::testing::Test {
 protected:
  LogRepeats repeats_{10s};
  LogRepeats::Clock::time_point t0_{};
};

TEST_F(LogRepeatsTest, a_run_of_one_line_prints_once_and_counts_the_rest) {
  const auto first = repeats_.on_line("a", t0_);
  EXPECT_TRUE(first.print);
  EXPECT_EQ(first.earlier_repeats, 0u);
  for (int n = 1; n <= 299; ++n) {
    const auto again = repeats_.on_line("a", t0_ + n * 1ms);
    EXPECT_FALSE(again.print) << n;
    EXPECT_EQ(again.earlier_repeats, 0u) << n;
  }
  EXPECT_EQ(repeats_.take_repeats(), 299u);
  EXPECT_EQ(repeats_.take_repeats(), 0u);  // reported once
}

TEST_F(LogRepeatsTest, another_line_reports_the_count_of_the_run_before_it) {
  repeats_.on_line("a", t0_);
  repeats_.on_line("a", t0_ + 1ms);
  repeats_.on_line("a", t0_ + 2ms);
  const auto other = repeats_.on_line("b", t0_ + 3ms);
  EXPECT_TRUE(other.print);
  EXPECT_EQ(other.earlier_repeats, 2u);
  // and a line that alternates is never collapsed
  const auto back = repeats_.on_line("a", t0_ + 4ms);
  EXPECT_TRUE(back.print);
  EXPECT_EQ(back.earlier_repeats, 0u);
}

TEST_F(LogRepeatsTest, a_line_repeated_longer_than_the_window_is_printed_again_with_its_count) {
  repeats_.on_line("a", t0_);
  for (int n = 1; n <= 9; ++n) EXPECT_FALSE(repeats_.on_line("a", t0_ + n * 1s).print) << n;
  const auto after_window = repeats_.on_line("a", t0_ + 10s);
  EXPECT_TRUE(after_window.print);
  EXPECT_EQ(after_window.earlier_repeats, 9u);
  // a new run starts there
  EXPECT_FALSE(repeats_.on_line("a", t0_ + 19s).print);
  EXPECT_TRUE(repeats_.on_line("a", t0_ + 20s).print);
}

TEST_F(LogRepeatsTest, the_first_line_ever_prints_even_when_empty) {
  const auto empty = repeats_.on_line("", t0_);
  EXPECT_TRUE(empty.print);
  EXPECT_FALSE(repeats_.on_line("", t0_ + 1ms).print);
  EXPECT_EQ(repeats_.take_repeats(), 1u);
}

}  // namespace
}  // namespace mwd::service
