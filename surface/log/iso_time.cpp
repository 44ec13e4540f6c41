#include "iso_time.hpp"

#include <cctype>
#include <cstdio>
#include <limits>

namespace mwd::log_export {
namespace {

constexpr std::int64_t kNsPerSecond = 1000000000;
constexpr std::int64_t kSecondsPerDay = 86400;

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0);
}

bool is_leap(std::int64_t y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

unsigned days_in_month(std::int64_t y, unsigned m) {
  static constexpr unsigned kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap(y) ? 29 : kDays[m - 1];
}

// Reads exactly `width` digits at `pos`.
bool read_digits(std::string_view text, std::size_t& pos, std::size_t width, unsigned& out) {
  if (pos + width > text.size()) return false;
  out = 0;
  for (std::size_t i = 0; i < width; ++i) {
    const char c = text[pos + i];
    if (c < '0' || c > '9') return false;
    out = out * 10 + static_cast<unsigned>(c - '0');
  }
  pos += width;
  return true;
}

core::Status bad_time(std::string_view text, const std::string& why) {
  return core::Status{core::StatusCode::kParseError,
                      "bad time '" + std::string(text) + "': " + why +
                          " (expected ns since the epoch, or UTC like 2026-12-14T10:00:00Z)"};
}

core::Result<std::int64_t> parse_integer_ns(std::string_view text) {
  std::size_t pos = 0;
  const bool negative = text[0] == '-';
  if (negative || text[0] == '+') pos = 1;
  if (pos == text.size()) return bad_time(text, "no digits");
  // Accumulate negatively so that INT64_MIN parses too.
  std::int64_t value = 0;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (c < '0' || c > '9') return bad_time(text, "not an integer");
    const int digit = c - '0';
    if (value < (std::numeric_limits<std::int64_t>::min() + digit) / 10) {
      return bad_time(text, "outside the 64-bit ns range");
    }
    value = value * 10 - digit;
  }
  if (!negative) {
    if (value == std::numeric_limits<std::int64_t>::min()) {
      return bad_time(text, "outside the 64-bit ns range");
    }
    value = -value;
  }
  return value;
}

}  // namespace

core::Result<std::int64_t> parse_time_ns(std::string_view text) {
  if (text.empty()) return bad_time(text, "empty");
  const bool looks_like_date = text.size() >= 5 && text.find('-', 1) == 4;
  if (!looks_like_date) return parse_integer_ns(text);

  std::size_t pos = 0;
  unsigned year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (!read_digits(text, pos, 4, year) || pos >= text.size() || text[pos++] != '-' ||
      !read_digits(text, pos, 2, month) || pos >= text.size() || text[pos++] != '-' ||
      !read_digits(text, pos, 2, day)) {
    return bad_time(text, "date not in the form YYYY-MM-DD");
  }
  std::int64_t fraction_ns = 0;
  if (pos < text.size()) {
    const char sep = text[pos++];
    if (sep != 'T' && sep != 't' && sep != ' ')
      return bad_time(text, "expected 'T' after the date");
    if (!read_digits(text, pos, 2, hour) || pos >= text.size() || text[pos++] != ':' ||
        !read_digits(text, pos, 2, minute) || pos >= text.size() || text[pos++] != ':' ||
        !read_digits(text, pos, 2, second)) {
      return bad_time(text, "time not in the form HH:MM:SS");
    }
    if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
      ++pos;
      std::size_t digits = 0;
      std::int64_t scale = kNsPerSecond;
      while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
        if (++digits > 9) return bad_time(text, "more than 9 fraction digits");
        scale /= 10;
        fraction_ns += (text[pos] - '0') * scale;
        ++pos;
      }
      if (digits == 0) return bad_time(text, "no digits after the decimal point");
    }
    if (pos >= text.size() || (text[pos] != 'Z' && text[pos] != 'z')) {
      return bad_time(text, "a UTC time must end in 'Z'");
    }
    ++pos;
  }
  if (pos != text.size()) return bad_time(text, "trailing characters");
  if (month < 1 || month > 12) return bad_time(text, "month out of range");
  if (day < 1 || day > days_in_month(year, month)) return bad_time(text, "day out of range");
  if (hour > 23 || minute > 59 || second > 59) return bad_time(text, "time of day out of range");

  const std::int64_t seconds =
      days_from_civil(year, month, day) * kSecondsPerDay + hour * 3600 + minute * 60 + second;
  // int64 ns span 1677-09-21T00:12:43.145224192Z .. 2262-04-11T23:47:16.854775807Z.
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  if (seconds > (kMax - fraction_ns) / kNsPerSecond || seconds < kMin / kNsPerSecond) {
    return bad_time(text, "outside the 64-bit ns range (1677..2262)");
  }
  return seconds * kNsPerSecond + fraction_ns;
}

std::string format_utc(std::int64_t t_ns) {
  std::int64_t seconds = t_ns / kNsPerSecond;
  std::int64_t fraction = t_ns % kNsPerSecond;
  if (fraction < 0) {
    fraction += kNsPerSecond;
    seconds -= 1;
  }
  std::int64_t days = seconds / kSecondsPerDay;
  std::int64_t second_of_day = seconds % kSecondsPerDay;
  if (second_of_day < 0) {
    second_of_day += kSecondsPerDay;
    days -= 1;
  }
  std::int64_t year = 0;
  unsigned month = 0, day = 0;
  civil_from_days(days, year, month, day);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04lld-%02u-%02uT%02lld:%02lld:%02lld.%09lldZ",
                static_cast<long long>(year), month, day,
                static_cast<long long>(second_of_day / 3600),
                static_cast<long long>(second_of_day / 60 % 60),
                static_cast<long long>(second_of_day % 60), static_cast<long long>(fraction));
  return buffer;
}

}  // namespace mwd::log_export
