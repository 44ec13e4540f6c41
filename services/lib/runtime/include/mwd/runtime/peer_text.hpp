#pragma once
// Text that came from a peer (a tool id, a string from the bus, bytes from a serial line or a
// CAN frame) on its way into a log line or a record: escaped, so it cannot forge a log line or
// drive a terminal, and tool ids checked where they enter.

#include <cstddef>
#include <string>
#include <string_view>

#include "mwd/core/status.hpp"

namespace mwd::runtime {

// The longest tool id accepted (bytes).
inline constexpr std::size_t kMaxToolIdLength = 64;

// text with every byte outside printable ASCII (0x20..0x7E) and the backslash written as an
// escape: \n, \r, \t, \\ and \xHH for the rest. Printable ASCII text comes back unchanged;
// the result is always one line of printable ASCII.
std::string escape_for_log(std::string_view text);

// A tool id is 1..kMaxToolIdLength bytes of printable ASCII (0x20..0x7E). Fails with
// kInvalidArgument naming the problem and quoting the id escaped.
core::Status check_tool_id(std::string_view tool_id);

}  // namespace mwd::runtime
