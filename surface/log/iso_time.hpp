#pragma once
// Times on the mwd-log command line: ns since the Unix epoch as an integer, or ISO-8601 UTC.

#include <cstdint>
#include <string>
#include <string_view>

#include "mwd/core/status.hpp"

namespace mwd::log_export {

// Accepts "-123", "1765706400000000000", "2026-12-14", "2026-12-14T10:00:00Z",
// "2026-12-14T10:00:00.25Z" (up to 9 fraction digits; 't'/'z' and a space for 'T' too).
// Fails with kParseError naming the text: anything else, a field out of range (month 13,
// 31 February, hour 24, second 60), or a time outside the ns range of int64 (1677..2262).
core::Result<std::int64_t> parse_time_ns(std::string_view text);

// "2026-12-14T10:00:00.250000000Z": always 9 fraction digits, so it parses back exactly.
std::string format_utc(std::int64_t t_ns);

}  // namespace mwd::log_export
