// The legacy 7-byte frame: encoding, rounding and range rules.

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

}  // namespace
}  // namespace mwd::core
