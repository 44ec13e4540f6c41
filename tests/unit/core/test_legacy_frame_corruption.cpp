// The legacy 7-byte frame: a decoder that survives any corruption and any chunking of the
// byte stream.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "legacy_frame_test_support.hpp"
#include "mwd/core/legacy_frame.hpp"

namespace mwd::core {
namespace {

using namespace legacy_test;  // NOLINT(google-build-using-namespace): the tests' own helpers

// A stream of good frames with every kind of damage a serial line does, at a fixed seed.
struct DamagedStream {
  Bytes bytes;
  std::vector<LegacyFrameValues> intact;  // frames that reached the stream whole, in order
};

DamagedStream make_damaged_stream(std::uint64_t seed, int frame_count) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> tenths(0, 3599);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> percent(0, 99);
  DamagedStream stream;
  for (int i = 0; i < frame_count; ++i) {
    const LegacyFrameValues values{std::min(tenths(rng), 1800) / 10.0, tenths(rng) / 10.0,
                                   tenths(rng) / 10.0};
    Bytes frame = encode(values.inclination_deg, values.azimuth_deg, values.toolface_deg);
    bool damaged = false;
    const int roll = percent(rng);
    if (roll < 5) {  // a flipped bit
      frame[std::uniform_int_distribution<std::size_t>(0, 6)(rng)] ^=
          static_cast<std::uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
      damaged = true;
    } else if (roll < 10) {  // a random byte
      frame[std::uniform_int_distribution<std::size_t>(0, 6)(rng)] =
          static_cast<std::uint8_t>(byte(rng));
      damaged = true;
    } else if (roll < 15) {  // lost bytes at the end
      frame.resize(std::uniform_int_distribution<std::size_t>(0, 6)(rng));
      damaged = true;
    } else if (roll < 20) {  // noise before the frame
      const int noise = std::uniform_int_distribution<int>(1, 10)(rng);
      for (int n = 0; n < noise; ++n) stream.bytes.push_back(static_cast<std::uint8_t>(byte(rng)));
    }
    // A damaged frame may still be good by chance; only undamaged ones are promised.
    if (!damaged) stream.intact.push_back(values);
    append(stream.bytes, frame);
  }
  return stream;
}

TEST(LegacyFrameDecoderTest, survives_a_random_corruption_soak) {
  // GIVEN ten thousand frames with bit flips, random bytes, losses and noise (fixed seed)
  const DamagedStream stream = make_damaged_stream(0x5eed, 10000);
  // WHEN decoded
  const Decoded decoded = decode(stream.bytes);
  // THEN every byte is accounted for
  expect_counts_add_up(decoded, stream.bytes.size());
  // AND every decoded value is in range
  for (const LegacyFrameValues& v : decoded.values) {
    ASSERT_GE(v.inclination_deg, 0.0);
    ASSERT_LE(v.inclination_deg, 180.0);
    ASSERT_GE(v.azimuth_deg, 0.0);
    ASSERT_LT(v.azimuth_deg, 360.0);
    ASSERT_GE(v.toolface_deg, 0.0);
    ASSERT_LT(v.toolface_deg, 360.0);
  }
  // AND every intact frame came through, in order (a header always starts a frame, so damage
  // before an intact frame cannot swallow it)
  std::size_t next = 0;
  for (const LegacyFrameValues& v : decoded.values) {
    if (next < stream.intact.size() && same_values(v, stream.intact[next])) ++next;
  }
  EXPECT_EQ(next, stream.intact.size());
  // AND each kind of damage was seen
  EXPECT_GT(decoded.stats.bad_bytes, 0u);
  EXPECT_GT(decoded.stats.non_bcd_digits, 0u);
  EXPECT_GT(decoded.stats.truncated_frames, 0u);
  EXPECT_GT(decoded.stats.out_of_range, 0u);
}

TEST(LegacyFrameDecoderTest, decodes_the_same_whatever_the_chunking) {
  // GIVEN a damaged stream
  const DamagedStream stream = make_damaged_stream(42, 3000);
  const Decoded whole = decode(stream.bytes);
  // WHEN it is pushed a byte at a time, in frame-sized and odd chunks, and with empty pushes
  const std::vector<std::vector<std::size_t>> chunkings = {
      {1}, {2}, {3}, {6}, {7}, {8}, {13}, {1000}, {0, 1, 0, 5}, {7, 1, 6, 2, 5, 3, 4}};
  for (const std::vector<std::size_t>& chunks : chunkings) {
    const Decoded chunked = decode(stream.bytes, chunks);
    // THEN the frames and the counts are those of the whole buffer at once
    EXPECT_TRUE(same_results(whole, chunked)) << "first chunk size " << chunks.front();
  }
  // AND so they are for random chunk sizes
  std::mt19937 rng(7);
  std::vector<std::size_t> random_chunks(500);
  for (std::size_t& size : random_chunks)
    size = std::uniform_int_distribution<std::size_t>(0, 20)(rng);
  EXPECT_TRUE(same_results(whole, decode(stream.bytes, random_chunks)));
}

TEST(LegacyFrameDecoderTest, never_holds_more_than_a_frame_less_one_byte) {
  // GIVEN a decoder fed a damaged stream a byte at a time
  const DamagedStream stream = make_damaged_stream(99, 500);
  LegacyFrameDecoder decoder;
  std::vector<LegacyFrameValues> out;
  for (const std::uint8_t byte : stream.bytes) {
    // WHEN each byte arrives
    decoder.push(&byte, 1, out);
    // THEN at most six bytes are pending
    ASSERT_LT(decoder.pending_bytes(), kLegacyFrameSize);
  }
}

}  // namespace
}  // namespace mwd::core
