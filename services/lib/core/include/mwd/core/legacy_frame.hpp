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

// Rounds to 0.1 deg, half away from zero (azimuth and toolface 359.95 and above wrap to 0.0).
// Fails with kInvalidArgument, naming the value, on a non-finite value, one outside its range
// (checked before rounding: inclination [0, 180], azimuth and toolface [0, 360)), or a header
// that is_valid_legacy_header() refuses.
Result<LegacyFrameBytes> encode_legacy_frame(const LegacyFrameValues& values,
                                             std::uint8_t header = kDefaultLegacyHeader);

// Every byte pushed ends up in exactly one place, so that
//   bytes pushed == kLegacyFrameSize * frames + bad_bytes + rejected_bytes + pending_bytes().
// A rejected frame is its header and the body bytes that arrived after it up to and including
// the byte that condemned it; a header that cuts a frame short is not part of the frame it
// cuts, it starts the next one. Bytes after a condemning non-BCD byte are hunted through again
// (bad_bytes until the next header). Every rejected frame has exactly one reason:
//   rejected_frames == non-BCD frames + truncated_frames + out_of_range,
// and a non-BCD frame holds one or two of the non_bcd_digits.
struct LegacyDecoderStats {
  std::uint64_t frames = 0;            // good frames decoded
  std::uint64_t bad_bytes = 0;         // bytes discarded while hunting for a header
  std::uint64_t non_bcd_digits = 0;    // digits above 9 in body bytes (not headers)
  std::uint64_t rejected_frames = 0;   // frames rejected, for whatever reason
  std::uint64_t out_of_range = 0;      // frames whose BCD values are outside the angle ranges
  std::uint64_t truncated_frames = 0;  // frames cut short by a header byte inside the body
  std::uint64_t rejected_bytes = 0;    // bytes of rejected frames, headers included
};

// A streaming decoder: feed it bytes as they arrive, in any chunking; the results do not
// depend on how the stream is cut. It hunts for the header, then checks each body byte as it
// arrives: a byte with a nibble above 9 rejects the frame at once (if that byte is the header,
// the frame was truncated and a new one starts at it), so a real header is never swallowed by
// a bad frame. A complete frame with a value out of range is rejected too. Nothing here fails:
// faults are counted in stats(). The header should satisfy is_valid_legacy_header(); with any
// other byte the counts still add up but resynchronisation is no longer guaranteed.
class LegacyFrameDecoder {
 public:
  explicit LegacyFrameDecoder(std::uint8_t header = kDefaultLegacyHeader) : header_(header) {}

  // Appends every complete good frame in data to out.
  void push(const std::uint8_t* data, std::size_t size, std::vector<LegacyFrameValues>& out);
  const LegacyDecoderStats& stats() const { return stats_; }
  // Bytes held waiting for the rest of a frame (0 to kLegacyFrameSize - 1).
  std::size_t pending_bytes() const { return pending_size_; }

 private:
  void push_byte(std::uint8_t byte, std::vector<LegacyFrameValues>& out);
  void reject_pending(std::size_t extra_bytes);

  std::uint8_t header_;
  // The header and the body bytes so far; a frame completes on its last byte, so 6 suffice.
  std::array<std::uint8_t, kLegacyFrameSize - 1> pending_{};
  std::size_t pending_size_ = 0;
  LegacyDecoderStats stats_;
};

}  // namespace mwd::core
