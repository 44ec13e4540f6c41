// The legacy 7-byte frame: the decoder on good, damaged and split frames.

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

TEST(LegacyFrameDecoderTest, decodes_the_papers_example) {
  // GIVEN the paper's frame
  const Bytes bytes{0xFF, 0x03, 0x00, 0x08, 0x94, 0x13, 0x21};
  // WHEN decoded
  const Decoded decoded = decode(bytes);
  // THEN it reads 30.0 / 89.4 / 132.1
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 30.0);
  EXPECT_DOUBLE_EQ(decoded.values[0].azimuth_deg, 89.4);
  EXPECT_DOUBLE_EQ(decoded.values[0].toolface_deg, 132.1);
  EXPECT_EQ(decoded.stats.frames, 1u);
  EXPECT_EQ(decoded.pending, 0u);
}

TEST(LegacyFrameDecoderTest, round_trips_every_tenth_of_every_field) {
  // GIVEN every tenth of a degree of each field, the others sweeping with it
  Bytes stream;
  std::vector<LegacyFrameValues> sent;
  for (int tenths = 0; tenths < 3600; ++tenths) {
    const LegacyFrameValues values{std::min(tenths, 1800) / 10.0, tenths / 10.0,
                                   (3599 - tenths) / 10.0};
    const Bytes frame = encode(values.inclination_deg, values.azimuth_deg, values.toolface_deg);
    append(stream, frame);
    sent.push_back(values);
  }
  // WHEN the whole stream is decoded
  const Decoded decoded = decode(stream);
  // THEN every value comes back exactly, and nothing is rejected
  ASSERT_EQ(decoded.values.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    ASSERT_TRUE(same_values(decoded.values[i], sent[i])) << i;
  }
  EXPECT_EQ(decoded.stats.rejected_frames, 0u);
  EXPECT_EQ(decoded.stats.bad_bytes, 0u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, round_trips_a_dense_random_sample_of_attitudes) {
  // GIVEN many random attitudes with values between the tenths
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> inclination(0.0, 180.0);
  std::uniform_real_distribution<double> circle(0.0, 360.0);
  Bytes stream;
  std::vector<LegacyFrameValues> sent;
  for (int i = 0; i < 20000; ++i) {
    const LegacyFrameValues values{inclination(rng), circle(rng), circle(rng)};
    append(stream, encode(values.inclination_deg, values.azimuth_deg, values.toolface_deg));
    sent.push_back(values);
  }
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN each is within half a tenth (on the circle) of what was sent
  ASSERT_EQ(decoded.values.size(), sent.size());
  const auto circle_error = [](double a, double b) {
    const double d = std::fabs(a - b);
    return std::min(d, 360.0 - d);
  };
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_LE(std::fabs(decoded.values[i].inclination_deg - sent[i].inclination_deg), 0.05 + 1e-9);
    EXPECT_LE(circle_error(decoded.values[i].azimuth_deg, sent[i].azimuth_deg), 0.05 + 1e-9);
    EXPECT_LE(circle_error(decoded.values[i].toolface_deg, sent[i].toolface_deg), 0.05 + 1e-9);
  }
}

TEST(LegacyFrameDecoderTest, accepts_exactly_the_bcd_values_in_range) {
  // GIVEN every 4-digit BCD value in each field
  for (int field = 0; field < 3; ++field) {
    for (int value = 0; value <= 9999; ++value) {
      Bytes frame{0xFF, 0, 0, 0, 0, 0, 0};
      frame[1 + 2 * field] = static_cast<std::uint8_t>((value / 1000) << 4 | (value / 100 % 10));
      frame[2 + 2 * field] = static_cast<std::uint8_t>((value / 10 % 10) << 4 | (value % 10));
      // WHEN decoded
      const Decoded decoded = decode(frame);
      // THEN it is a frame exactly when in range, else an out-of-range rejection
      const bool in_range = field == 0 ? value <= 1800 : value < 3600;
      ASSERT_EQ(decoded.stats.frames, in_range ? 1u : 0u) << field << " " << value;
      ASSERT_EQ(decoded.stats.out_of_range, in_range ? 0u : 1u);
      ASSERT_EQ(decoded.stats.rejected_frames, in_range ? 0u : 1u);
      if (in_range) {
        // AND re-encoding the decoded values gives the bytes back
        const LegacyFrameValues& v = decoded.values[0];
        ASSERT_EQ(encode(v.inclination_deg, v.azimuth_deg, v.toolface_deg), frame);
      }
    }
  }
}

TEST(LegacyFrameDecoderTest, skips_leading_garbage) {
  // GIVEN noise (BCD and non-BCD bytes, none the header) before a good frame
  Bytes stream{0x00, 0x12, 0xAB, 0xFE, 0x99, 0x0F};
  append(stream, encode(30.0, 89.4, 132.1));
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the frame is found and the noise counted as bad bytes
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].toolface_deg, 132.1);
  EXPECT_EQ(decoded.stats.bad_bytes, 6u);
  EXPECT_EQ(decoded.stats.rejected_frames, 0u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, recovers_the_frame_after_a_truncated_one) {
  // GIVEN a frame that lost its last three bytes, followed by a good frame
  Bytes stream = encode(10.0, 20.0, 30.0);
  stream.resize(4);
  append(stream, encode(40.0, 50.0, 60.0));
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the good frame is decoded and the truncated one rejected as such
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 40.0);
  EXPECT_EQ(decoded.stats.rejected_frames, 1u);
  EXPECT_EQ(decoded.stats.truncated_frames, 1u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 4u);
  EXPECT_EQ(decoded.stats.non_bcd_digits, 0u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, rejects_frame_with_non_bcd_digit) {
  // GIVEN a frame whose azimuth byte has one digit above 9, then a good frame
  Bytes stream = encode(10.0, 20.0, 30.0);
  stream[3] = 0x0A;
  append(stream, encode(40.0, 50.0, 60.0));
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the bad frame is rejected at the bad byte; its remaining bytes are hunted through
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 40.0);
  EXPECT_EQ(decoded.stats.non_bcd_digits, 1u);
  EXPECT_EQ(decoded.stats.rejected_frames, 1u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 4u);
  EXPECT_EQ(decoded.stats.bad_bytes, 3u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, counts_both_non_bcd_digits_of_a_byte) {
  // GIVEN a body byte with both digits above 9 (but not the header)
  Bytes stream = encode(10.0, 20.0, 30.0);
  stream[6] = 0xAB;
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN both digits are counted, in one rejected frame
  EXPECT_EQ(decoded.values.size(), 0u);
  EXPECT_EQ(decoded.stats.non_bcd_digits, 2u);
  EXPECT_EQ(decoded.stats.rejected_frames, 1u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 7u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, restarts_at_a_header_inside_a_frame_body) {
  // GIVEN a frame cut short after two body bytes by the header of a good frame
  Bytes stream{0xFF, 0x01, 0x23};
  append(stream, encode(1.0, 2.0, 3.0));
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the header inside the body starts the good frame, which is not lost
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].toolface_deg, 3.0);
  EXPECT_EQ(decoded.stats.truncated_frames, 1u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 3u);
  // AND the header is not a digit of the body it cut
  EXPECT_EQ(decoded.stats.non_bcd_digits, 0u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, treats_repeated_headers_as_truncated_frames) {
  // GIVEN three headers in a row, then a good frame body
  const Bytes stream{0xFF, 0xFF, 0xFF, 0x00, 0x10, 0x00, 0x20, 0x00, 0x30};
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the last header starts the frame, the first two are one-byte truncated frames
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 1.0);
  EXPECT_EQ(decoded.stats.truncated_frames, 2u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 2u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, rejects_frames_with_values_out_of_range) {
  // GIVEN BCD frames with inclination 180.1, azimuth 360.0 and toolface 999.9, then a good one
  Bytes stream{0xFF, 0x18, 0x01, 0x00, 0x00, 0x00, 0x00,   //
               0xFF, 0x00, 0x00, 0x36, 0x00, 0x00, 0x00,   //
               0xFF, 0x00, 0x00, 0x00, 0x00, 0x99, 0x99};  //
  append(stream, encode(180.0, 359.9, 359.9));
  // WHEN decoded
  const Decoded decoded = decode(stream);
  // THEN the three are rejected as out of range and the limits themselves pass
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 180.0);
  EXPECT_DOUBLE_EQ(decoded.values[0].azimuth_deg, 359.9);
  EXPECT_EQ(decoded.stats.out_of_range, 3u);
  EXPECT_EQ(decoded.stats.rejected_frames, 3u);
  EXPECT_EQ(decoded.stats.rejected_bytes, 21u);
  expect_counts_add_up(decoded, stream.size());
}

TEST(LegacyFrameDecoderTest, holds_a_partial_frame_until_the_rest_arrives) {
  // GIVEN a frame split in two pushes
  const Bytes frame = encode(12.3, 45.6, 78.9);
  LegacyFrameDecoder decoder;
  std::vector<LegacyFrameValues> out;
  // WHEN the first five bytes arrive
  decoder.push(frame.data(), 5, out);
  // THEN nothing is decoded yet and five bytes are pending
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(decoder.pending_bytes(), 5u);
  // WHEN the rest arrives
  decoder.push(frame.data() + 5, 2, out);
  // THEN the frame is decoded and nothing is pending
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].azimuth_deg, 45.6);
  EXPECT_EQ(decoder.pending_bytes(), 0u);
}

TEST(LegacyFrameDecoderTest, decodes_with_a_configured_header) {
  // GIVEN a decoder for header 0xF7 and a stream holding frames under both headers
  Bytes stream = encode(1.0, 2.0, 3.0, 0xFF);
  append(stream, encode(4.0, 5.0, 6.0, 0xF7));
  // WHEN decoded
  const Decoded decoded = decode(stream, {}, 0xF7);
  // THEN only the 0xF7 frame counts; 0xFF is a non-header byte to it
  ASSERT_EQ(decoded.values.size(), 1u);
  EXPECT_DOUBLE_EQ(decoded.values[0].inclination_deg, 4.0);
  EXPECT_EQ(decoded.stats.bad_bytes, 7u);
  expect_counts_add_up(decoded, stream.size());
}

}  // namespace
}  // namespace mwd::core
