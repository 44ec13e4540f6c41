#include "mwd/core/legacy_frame.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace mwd::core {
namespace {

// Angles travel as whole tenths of a degree.
constexpr int kInclinationMaxTenths = 1800;  // inclusive
constexpr int kCircleTenths = 3600;          // exclusive for azimuth and toolface

bool is_bcd_nibble(unsigned nibble) {
  return nibble <= 9;
}

int non_bcd_nibbles(std::uint8_t byte) {
  return (is_bcd_nibble(byte >> 4) ? 0 : 1) + (is_bcd_nibble(byte & 0x0F) ? 0 : 1);
}

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

// Checks the value against [0, upper] (or [0, upper) when upper_open) and rounds it to tenths.
Result<int> to_tenths(const char* name, double value_deg, double upper_deg, bool upper_open) {
  if (!std::isfinite(value_deg)) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(name) + " " + format_value(value_deg) + " is not a finite angle");
  }
  if (value_deg < 0.0 || (upper_open ? value_deg >= upper_deg : value_deg > upper_deg)) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(name) + " " + format_value(value_deg) + " deg is outside [0, " +
                      format_value(upper_deg) + (upper_open ? ")" : "]"));
  }
  // std::round rounds half away from zero; value_deg * 10 lands on .5 exactly for every
  // decimal x.x5 in range, so the boundary cases round as written.
  return static_cast<int>(std::round(value_deg * 10.0));
}

void put_bcd(int tenths, std::uint8_t* out) {
  const int d0 = tenths / 1000;
  const int d1 = tenths / 100 % 10;
  const int d2 = tenths / 10 % 10;
  const int d3 = tenths % 10;
  out[0] = static_cast<std::uint8_t>(d0 << 4 | d1);
  out[1] = static_cast<std::uint8_t>(d2 << 4 | d3);
}

// Both bytes must already be known to be BCD.
int get_bcd(const std::uint8_t* in) {
  return (in[0] >> 4) * 1000 + (in[0] & 0x0F) * 100 + (in[1] >> 4) * 10 + (in[1] & 0x0F);
}

}  // namespace

bool is_valid_legacy_header(std::uint8_t header) {
  return non_bcd_nibbles(header) > 0;
}

Result<LegacyFrameBytes> encode_legacy_frame(const LegacyFrameValues& values, std::uint8_t header) {
  if (!is_valid_legacy_header(header)) {
    char text[8];
    std::snprintf(text, sizeof text, "0x%02X", header);
    return Status(
        StatusCode::kInvalidArgument,
        std::string("header ") + text + " is a valid BCD byte; a header needs a nibble above 9");
  }
  const Result<int> inclination = to_tenths("inclination", values.inclination_deg, 180.0, false);
  if (!inclination.ok()) return inclination.status();
  const Result<int> azimuth = to_tenths("azimuth", values.azimuth_deg, 360.0, true);
  if (!azimuth.ok()) return azimuth.status();
  const Result<int> toolface = to_tenths("toolface", values.toolface_deg, 360.0, true);
  if (!toolface.ok()) return toolface.status();

  LegacyFrameBytes frame{};
  frame[0] = header;
  // 359.95 and above round to 360.0, which is 0.0 on the circle.
  put_bcd(*inclination, &frame[1]);
  put_bcd(*azimuth % kCircleTenths, &frame[3]);
  put_bcd(*toolface % kCircleTenths, &frame[5]);
  return frame;
}

void LegacyFrameDecoder::push(const std::uint8_t* data, std::size_t size,
                              std::vector<LegacyFrameValues>& out) {
  for (std::size_t i = 0; i < size; ++i) push_byte(data[i], out);
}

void LegacyFrameDecoder::reject_pending(std::size_t extra_bytes) {
  ++stats_.rejected_frames;
  stats_.rejected_bytes += pending_size_ + extra_bytes;
  pending_size_ = 0;
}

void LegacyFrameDecoder::push_byte(std::uint8_t byte, std::vector<LegacyFrameValues>& out) {
  if (byte == header_) {
    // A header inside a body means bytes were lost: the frame so far is truncated.
    if (pending_size_ > 0) {
      ++stats_.truncated_frames;
      reject_pending(0);
    }
    pending_[pending_size_++] = byte;
    return;
  }
  if (pending_size_ == 0) {
    ++stats_.bad_bytes;
    return;
  }
  const int bad_nibbles = non_bcd_nibbles(byte);
  if (bad_nibbles > 0) {
    // Reject at once: the bytes before it in the body were BCD, hence no header was among them,
    // so hunting resumes with the next byte and nothing is lost.
    stats_.non_bcd_digits += static_cast<std::uint64_t>(bad_nibbles);
    reject_pending(1);
    return;
  }
  if (pending_size_ < kLegacyFrameSize - 1) {
    pending_[pending_size_++] = byte;
    return;
  }

  // The last byte of a frame whose body is all BCD.
  const std::uint8_t toolface_bytes[2] = {pending_[5], byte};
  const int inclination = get_bcd(&pending_[1]);
  const int azimuth = get_bcd(&pending_[3]);
  const int toolface = get_bcd(toolface_bytes);
  if (inclination > kInclinationMaxTenths || azimuth >= kCircleTenths ||
      toolface >= kCircleTenths) {
    ++stats_.out_of_range;
    reject_pending(1);
    return;
  }
  out.push_back({inclination / 10.0, azimuth / 10.0, toolface / 10.0});
  ++stats_.frames;
  pending_size_ = 0;
}

}  // namespace mwd::core
