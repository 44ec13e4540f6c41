// The legacy 7-byte frame: encoding, rounding and range rules, and a decoder that survives any
// corruption and any chunking of the byte stream.

#include "mwd/core/legacy_frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace mwd::core {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Decoded {
  std::vector<LegacyFrameValues> values;
  LegacyDecoderStats stats;
  std::size_t pending = 0;
};

// Feeds bytes in chunks of the given sizes, cycling through them (0 means a zero-length push).
Decoded decode(const Bytes& bytes, const std::vector<std::size_t>& chunks = {},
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

Bytes encode(double inclination_deg, double azimuth_deg, double toolface_deg,
             std::uint8_t header = kDefaultLegacyHeader) {
  const Result<LegacyFrameBytes> frame =
      encode_legacy_frame({inclination_deg, azimuth_deg, toolface_deg}, header);
  EXPECT_TRUE(frame.ok()) << frame.status().message();
  if (!frame.ok()) return {};
  return Bytes(frame->begin(), frame->end());
}

void append(Bytes& to, const Bytes& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Every pushed byte is accounted for exactly once.
void expect_counts_add_up(const Decoded& decoded, std::size_t bytes_pushed) {
  const LegacyDecoderStats& s = decoded.stats;
  EXPECT_EQ(bytes_pushed,
            kLegacyFrameSize * s.frames + s.bad_bytes + s.rejected_bytes + decoded.pending);
  EXPECT_LT(decoded.pending, kLegacyFrameSize);
  EXPECT_GE(s.rejected_frames, s.truncated_frames + s.out_of_range);
  const std::uint64_t non_bcd_frames = s.rejected_frames - s.truncated_frames - s.out_of_range;
  EXPECT_GE(s.non_bcd_digits, non_bcd_frames);
  EXPECT_LE(s.non_bcd_digits, 2 * non_bcd_frames);
}

bool same_values(const LegacyFrameValues& a, const LegacyFrameValues& b) {
  return a.inclination_deg == b.inclination_deg && a.azimuth_deg == b.azimuth_deg &&
         a.toolface_deg == b.toolface_deg;
}

bool same_results(const Decoded& a, const Decoded& b) {
  const LegacyDecoderStats& x = a.stats;
  const LegacyDecoderStats& y = b.stats;
  return a.values.size() == b.values.size() &&
         std::equal(a.values.begin(), a.values.end(), b.values.begin(), same_values) &&
         x.frames == y.frames && x.bad_bytes == y.bad_bytes &&
         x.non_bcd_digits == y.non_bcd_digits && x.rejected_frames == y.rejected_frames &&
         x.out_of_range == y.out_of_range && x.truncated_frames == y.truncated_frames &&
         x.rejected_bytes == y.rejected_bytes && a.pending == b.pending;
}

// ---------------------------------------------------------------------------------------------
// Encoding

TEST(LegacyFrameEncoderTest, encodes_the_papers_example) {
  // GIVEN the attitude of the paper's figure 7
  // WHEN it is encoded with the default header
  const Bytes frame = encode(30.0, 89.4, 132.1);
  // THEN the bytes are those printed in the paper
  EXPECT_EQ(frame, (Bytes{0xFF, 0x03, 0x00, 0x08, 0x94, 0x13, 0x21}));
}

TEST(LegacyFrameEncoderTest, uses_a_configured_header) {
  // GIVEN the header the OCR'd paper seems to show ("FT" read as 0xF7)
  // WHEN a frame is encoded with it
  const Bytes frame = encode(0.0, 0.0, 0.0, 0xF7);
  // THEN it leads the frame
  EXPECT_EQ(frame, (Bytes{0xF7, 0, 0, 0, 0, 0, 0}));
}

TEST(LegacyFrameEncoderTest, rounds_half_tenths_away_from_zero) {
  // GIVEN values exactly on and just beside the 0.05 rounding boundaries
  // WHEN they are encoded
  // THEN .x5 rounds up and anything below it rounds down
  EXPECT_EQ(encode(0.05, 0.0, 0.0)[2], 0x01);
  EXPECT_EQ(encode(0.0499, 0.0, 0.0)[2], 0x00);
  EXPECT_EQ(encode(0.0, 0.15, 0.0)[4], 0x02);
  EXPECT_EQ(encode(0.0, 0.1499, 0.0)[4], 0x01);
  EXPECT_EQ(encode(0.0, 0.0, 89.45)[5], 0x08);
  EXPECT_EQ(encode(0.0, 0.0, 89.45)[6], 0x95);
  EXPECT_EQ(encode(0.0, 0.0, 89.4499)[6], 0x94);
  EXPECT_EQ(encode(179.95, 0.0, 0.0), (Bytes{0xFF, 0x18, 0x00, 0, 0, 0, 0}));
}

TEST(LegacyFrameEncoderTest, rounds_every_written_half_tenth_up) {
  // GIVEN every decimal k.k5 from 0.05 to 359.95, as a parser would read it from text
  for (int hundredths = 5; hundredths < 36000; hundredths += 10) {
    char text[16];
    std::snprintf(text, sizeof text, "%d.%02d", hundredths / 100, hundredths % 100);
    const double value = std::strtod(text, nullptr);
    // WHEN it is encoded as a toolface
    const Bytes frame = encode(0.0, 0.0, value);
    // THEN it lands on the tenth above it (360.0 wrapping to 0.0)
    const int want = (hundredths + 5) / 10 % 3600;
    const int got =
        (frame[5] >> 4) * 1000 + (frame[5] & 0xF) * 100 + (frame[6] >> 4) * 10 + (frame[6] & 0xF);
    ASSERT_EQ(got, want) << text;
  }
}

TEST(LegacyFrameEncoderTest, wraps_azimuth_and_toolface_that_round_to_360) {
  // GIVEN azimuth and toolface that round to 360.0
  // WHEN encoded
  const Bytes frame = encode(0.0, 359.96, 359.95);
  // THEN both read 0.0, the same direction on the circle
  EXPECT_EQ(frame, (Bytes{0xFF, 0, 0, 0, 0, 0, 0}));
  // AND 359.94 stays 359.9
  EXPECT_EQ(encode(0.0, 359.94, 0.0), (Bytes{0xFF, 0, 0, 0x35, 0x99, 0, 0}));
}

TEST(LegacyFrameEncoderTest, accepts_the_range_limits) {
  // GIVEN the largest inclination and the smallest values
  // WHEN encoded
  // THEN they succeed
  EXPECT_EQ(encode(180.0, 0.0, 0.0), (Bytes{0xFF, 0x18, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(encode(-0.0, 0.0, 0.0), (Bytes{0xFF, 0, 0, 0, 0, 0, 0}));
}

TEST(LegacyFrameEncoderTest, rejects_values_out_of_range) {
  // GIVEN values outside [0, 180] and [0, 360)
  const LegacyFrameValues cases[] = {
      {180.05, 0.0, 0.0}, {180.01, 0.0, 0.0}, {-0.01, 0.0, 0.0}, {-30.0, 0.0, 0.0},
      {0.0, 360.0, 0.0},  {0.0, -0.04, 0.0},  {0.0, 0.0, 360.0}, {0.0, 0.0, -1.0},
      {0.0, 1e300, 0.0},  {0.0, 0.0, -1e300},
  };
  for (const LegacyFrameValues& values : cases) {
    // WHEN each is encoded
    const Result<LegacyFrameBytes> frame = encode_legacy_frame(values);
    // THEN it fails as an invalid argument
    ASSERT_FALSE(frame.ok());
    EXPECT_EQ(frame.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST(LegacyFrameEncoderTest, names_the_rejected_value_in_the_message) {
  // GIVEN an inclination just above 180
  // WHEN encoded
  const Result<LegacyFrameBytes> frame = encode_legacy_frame({180.05, 10.0, 10.0});
  // THEN the message names the field and the value
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.status().message().find("inclination"), std::string::npos);
  EXPECT_NE(frame.status().message().find("180.05"), std::string::npos);
}

TEST(LegacyFrameEncoderTest, rejects_non_finite_values) {
  // GIVEN NaN or infinity in any field
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const LegacyFrameValues cases[] = {{kNan, 0.0, 0.0}, {0.0, kNan, 0.0},  {0.0, 0.0, kNan},
                                     {kInf, 0.0, 0.0}, {0.0, -kInf, 0.0}, {0.0, 0.0, kInf}};
  for (const LegacyFrameValues& values : cases) {
    // WHEN encoded
    const Result<LegacyFrameBytes> frame = encode_legacy_frame(values);
    // THEN it fails, saying which value
    ASSERT_FALSE(frame.ok());
    EXPECT_EQ(frame.status().code(), StatusCode::kInvalidArgument);
    const std::string message = frame.status().message();
    EXPECT_TRUE(message.find("nan") != std::string::npos ||
                message.find("inf") != std::string::npos)
        << message;
  }
}

TEST(LegacyFrameEncoderTest, rejects_a_header_that_is_a_bcd_byte) {
  // GIVEN header bytes whose nibbles are all decimal digits
  for (const std::uint8_t header : {0x00, 0x12, 0x99, 0x90}) {
    // WHEN a frame is encoded with one
    const Result<LegacyFrameBytes> frame = encode_legacy_frame({1.0, 2.0, 3.0}, header);
    // THEN it fails: a reader could not tell it from data
    ASSERT_FALSE(frame.ok());
    EXPECT_EQ(frame.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST(LegacyFrameEncoderTest, classifies_every_byte_as_header_or_bcd) {
  // GIVEN every byte value
  for (int byte = 0; byte < 256; ++byte) {
    // WHEN asked whether it can be a header
    // THEN the answer is yes exactly when a nibble is above 9
    const bool non_bcd = (byte >> 4) > 9 || (byte & 0xF) > 9;
    EXPECT_EQ(is_valid_legacy_header(static_cast<std::uint8_t>(byte)), non_bcd) << byte;
  }
}

// ---------------------------------------------------------------------------------------------
// Decoding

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
