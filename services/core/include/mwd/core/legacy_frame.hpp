#pragma once
// The legacy 7-byte serial frame (the paper, section 5 and figure 7):
//   byte 0    header (default 0xFF, configurable; must have a nibble above 9)
//   bytes 1-2 inclination, 4 packed BCD digits, tenths of a degree ("03 00" = 30.0)
//   bytes 3-4 magnetic azimuth, same encoding
//   bytes 5-6 toolface, same encoding
// A header byte can never be a BCD byte, so a reader resynchronises on it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core {

inline constexpr std::size_t kLegacyFrameSize = 7;
inline constexpr std::uint8_t kDefaultLegacyHeader = 0xFF;

using LegacyFrameBytes = std::array<std::uint8_t, kLegacyFrameSize>;

struct LegacyFrameValues {
  double inclination_deg = 0.0;  // [0, 180]
  double azimuth_deg = 0.0;      // [0, 360)
  double toolface_deg = 0.0;     // [0, 360)
};

// True when the byte can serve as a header (not a valid packed-BCD byte).
bool is_valid_legacy_header(std::uint8_t header);

// Rounds to 0.1 deg (azimuth and toolface 359.95 and above wrap to 0.0). Fails with
// kInvalidArgument on a non-finite or out-of-range value or an unusable header.
Result<LegacyFrameBytes> encode_legacy_frame(const LegacyFrameValues& values,
                                             std::uint8_t header = kDefaultLegacyHeader);

struct LegacyDecoderStats {
  std::uint64_t frames = 0;            // good frames decoded
  std::uint64_t bad_bytes = 0;         // bytes discarded while hunting for a header
  std::uint64_t non_bcd_digits = 0;    // digits above 9 seen in frame bodies
  std::uint64_t rejected_frames = 0;   // frame bodies rejected (non-BCD digit or out of range)
  std::uint64_t out_of_range = 0;      // frames whose BCD values are outside the angle ranges
};

// A streaming decoder: feed it bytes as they arrive, in any chunking.
class LegacyFrameDecoder {
 public:
  explicit LegacyFrameDecoder(std::uint8_t header = kDefaultLegacyHeader) : header_(header) {}

  // Appends every complete good frame in data to out.
  void push(const std::uint8_t* data, std::size_t size, std::vector<LegacyFrameValues>& out);
  const LegacyDecoderStats& stats() const { return stats_; }
  // Bytes held waiting for the rest of a frame.
  std::size_t pending_bytes() const { return pending_.size(); }

 private:
  std::uint8_t header_;
  std::vector<std::uint8_t> pending_;
  LegacyDecoderStats stats_;
};

}  // namespace mwd::core
