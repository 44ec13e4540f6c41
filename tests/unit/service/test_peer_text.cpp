// Peer text on its way into a log line: escaped; tool ids checked where they enter.
#include <string>

#include <gtest/gtest.h>

#include "mwd/runtime/peer_text.hpp"

namespace mwd::runtime {
namespace {

TEST(EscapeForLogTest, printable_ascii_passes_unchanged) {
  EXPECT_EQ(escape_for_log("tool-1 A_b.9 ~!"), "tool-1 A_b.9 ~!");
  EXPECT_EQ(escape_for_log(""), "");
}

TEST(EscapeForLogTest, line_breaks_controls_and_high_bytes_become_escapes) {
  EXPECT_EQ(escape_for_log("a\nb\rc\td"), "a\\nb\\rc\\td");
  EXPECT_EQ(escape_for_log(std::string("\x1b[31m\0x", 7)), "\\x1B[31m\\x00x");
  EXPECT_EQ(escape_for_log("\xC3\xA9\x7F\xFF"), "\\xC3\\xA9\\x7F\\xFF");
  // The backslash itself is escaped, so an escape in the output always means one byte.
  EXPECT_EQ(escape_for_log("a\\nb"), "a\\\\nb");
}

TEST(EscapeForLogTest, the_result_is_one_line_of_printable_ascii_for_every_byte) {
  std::string every;
  for (int c = 0; c < 256; ++c) every += static_cast<char>(c);
  const std::string escaped = escape_for_log(every);
  for (const char c : escaped) {
    EXPECT_TRUE(c >= 0x20 && c <= 0x7E) << static_cast<int>(static_cast<unsigned char>(c));
  }
  // 95 printable bytes, of which the backslash takes 2; \n \r \t take 2; the other 158 take 4.
  EXPECT_EQ(escaped.size(), 94u + 2u + 3u * 2u + 158u * 4u);
}

TEST(CheckToolIdTest, accepts_printable_ids_up_to_the_limit) {
  EXPECT_TRUE(check_tool_id("tool-1").ok());
  EXPECT_TRUE(check_tool_id("MWD 4.75in #2").ok());
  EXPECT_TRUE(check_tool_id(std::string(kMaxToolIdLength, 'x')).ok());
}

TEST(CheckToolIdTest, refuses_empty_long_and_unprintable_ids_quoting_them_escaped) {
  const core::Status empty = check_tool_id("");
  EXPECT_EQ(empty.code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(empty.message(), "empty tool id");

  const core::Status long_id = check_tool_id(std::string(kMaxToolIdLength + 1, 'x'));
  EXPECT_EQ(long_id.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(long_id.message().find("65 bytes (at most 64)"), std::string::npos)
      << long_id.message();

  const core::Status forged = check_tool_id("tool-1\n2026-12-17T00:00:00.000 error [mwd-solver] x");
  EXPECT_EQ(forged.code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(forged.message(),
            "tool id with a byte that is not printable ASCII: "
            "'tool-1\\n2026-12-17T00:00:00.000 error [mwd-solver] x'");
  EXPECT_FALSE(check_tool_id("t\xC3\xA9").ok());
  EXPECT_FALSE(check_tool_id(std::string("t\0", 2)).ok());
}

}  // namespace
}  // namespace mwd::runtime
