#pragma once
// Helpers of the legacy frame tests: decode a byte stream in chunks, encode one attitude, and
// check that every pushed byte is accounted for exactly once.

#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "mwd/core/legacy_frame.hpp"

namespace mwd::core::legacy_test {

using Bytes = std::vector<std::uint8_t>;

struct Decoded {
  std::vector<LegacyFrameValues> values;
  LegacyDecoderStats stats;
  std::size_t pending = 0;
};

// Feeds bytes in chunks of the given sizes, cycling through them (0 means a zero-length push).
inline Decoded decode(const Bytes& bytes, const std::vector<std::size_t>& chunks = {},
                      std::uint8_t header = kDefaultLegacyHeader) {
  LegacyFrameDecoder decoder(header);
  Decoded result;
  if (chunks.empty()) {
    decoder.push(bytes.data(), bytes.size(), result.values);
  } else {
    std::size_t offset = 0;
    for (std::size_t i = 0; offset < bytes.size(); ++i) {
      const std::size_t size = std::min(chunks[i % chunks.size()], bytes.size() - offset);
      decoder.push(bytes.data() + offset, size, result.values);
      offset += size;
    }
  }
  result.stats = decoder.stats();
  result.pending = decoder.pending_bytes();
  return result;
}

inline Bytes encode(double inclination_deg, double azimuth_deg, double toolface_deg,
                    std::uint8_t header = kDefaultLegacyHeader) {
  const Result<LegacyFrameBytes> frame =
      encode_legacy_frame({inclination_deg, azimuth_deg, toolface_deg}, header);
  EXPECT_TRUE(frame.ok()) << frame.status().message();
  if (!frame.ok()) return {};
  return Bytes(frame->begin(), frame->end());
}

inline void append(Bytes& to, const Bytes& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Every pushed byte is accounted for exactly once.
inline void expect_counts_add_up(const Decoded& decoded, std::size_t bytes_pushed) {
  const LegacyDecoderStats& s = decoded.stats;
  EXPECT_EQ(bytes_pushed,
            kLegacyFrameSize * s.frames + s.bad_bytes + s.rejected_bytes + decoded.pending);
  EXPECT_LT(decoded.pending, kLegacyFrameSize);
  EXPECT_GE(s.rejected_frames, s.truncated_frames + s.out_of_range);
  const std::uint64_t non_bcd_frames = s.rejected_frames - s.truncated_frames - s.out_of_range;
  EXPECT_GE(s.non_bcd_digits, non_bcd_frames);
  EXPECT_LE(s.non_bcd_digits, 2 * non_bcd_frames);
}

inline bool same_values(const LegacyFrameValues& a, const LegacyFrameValues& b) {
  return a.inclination_deg == b.inclination_deg && a.azimuth_deg == b.azimuth_deg &&
         a.toolface_deg == b.toolface_deg;
}

inline bool same_results(const Decoded& a, const Decoded& b) {
  const LegacyDecoderStats& x = a.stats;
  const LegacyDecoderStats& y = b.stats;
  return a.values.size() == b.values.size() &&
         std::equal(a.values.begin(), a.values.end(), b.values.begin(), same_values) &&
         x.frames == y.frames && x.bad_bytes == y.bad_bytes &&
         x.non_bcd_digits == y.non_bcd_digits && x.rejected_frames == y.rejected_frames &&
         x.out_of_range == y.out_of_range && x.truncated_frames == y.truncated_frames &&
         x.rejected_bytes == y.rejected_bytes && a.pending == b.pending;
}

}  // namespace mwd::core::legacy_test
