// A repeated log line collapsed into its first line and a count.
#include <chrono>

#include <gtest/gtest.h>

#include "mwd/service/log_repeats.hpp"

namespace mwd::service {
namespace {

using namespace std::chrono_literals;

class LogRepeatsTest : public ::testing::Test {
 protected:
  LogRepeats repeats{10s};
  LogRepeats::Clock::time_point t0{};
};

TEST_F(LogRepeatsTest, a_run_of_one_line_prints_once_and_counts_the_rest) {
  const auto first = repeats.on_line("a", t0);
  EXPECT_TRUE(first.print);
  EXPECT_EQ(first.earlier_repeats, 0u);
  for (int n = 1; n <= 299; ++n) {
    const auto again = repeats.on_line("a", t0 + n * 1ms);
    EXPECT_FALSE(again.print) << n;
    EXPECT_EQ(again.earlier_repeats, 0u) << n;
  }
  EXPECT_EQ(repeats.take_repeats(), 299u);
  EXPECT_EQ(repeats.take_repeats(), 0u);  // reported once
}

TEST_F(LogRepeatsTest, another_line_reports_the_count_of_the_run_before_it) {
  repeats.on_line("a", t0);
  repeats.on_line("a", t0 + 1ms);
  repeats.on_line("a", t0 + 2ms);
  const auto other = repeats.on_line("b", t0 + 3ms);
  EXPECT_TRUE(other.print);
  EXPECT_EQ(other.earlier_repeats, 2u);
  // and a line that alternates is never collapsed
  const auto back = repeats.on_line("a", t0 + 4ms);
  EXPECT_TRUE(back.print);
  EXPECT_EQ(back.earlier_repeats, 0u);
}

TEST_F(LogRepeatsTest, a_line_repeated_longer_than_the_window_is_printed_again_with_its_count) {
  repeats.on_line("a", t0);
  for (int n = 1; n <= 9; ++n) EXPECT_FALSE(repeats.on_line("a", t0 + n * 1s).print) << n;
  const auto after_window = repeats.on_line("a", t0 + 10s);
  EXPECT_TRUE(after_window.print);
  EXPECT_EQ(after_window.earlier_repeats, 9u);
  // a new run starts there
  EXPECT_FALSE(repeats.on_line("a", t0 + 19s).print);
  EXPECT_TRUE(repeats.on_line("a", t0 + 20s).print);
}

TEST_F(LogRepeatsTest, the_first_line_ever_prints_even_when_empty) {
  const auto empty = repeats.on_line("", t0);
  EXPECT_TRUE(empty.print);
  EXPECT_FALSE(repeats.on_line("", t0 + 1ms).print);
  EXPECT_EQ(repeats.take_repeats(), 1u);
}

}  // namespace
}  // namespace mwd::service
