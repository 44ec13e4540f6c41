// The CAN frame layout of a raw sample: round trips at the edges of every field, the exact
// bytes on the wire, and the values the encoder and decoder refuse.

#include "mwd/can/frame_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mwd::can {
namespace {

CanSample make_sample() {
  CanSample s;
  s.node_id = 5;
  s.sequence = 1234;
  s.alpha_x_deg = 12.5;
  s.alpha_y_deg = -33.275;
  s.inclinometer_status = 0x0001;
  s.mag_counts = {512, -700, 1023};
  s.gain_code = 1;
  s.temperature_c = 85.3;
  s.magnetometer_status = 0x0002;
  return s;
}

CanSample decode_all(const std::array<CanFrame, kFrameKindCount>& frames) {
  CanSample out;
  for (const CanFrame& f : frames) {
    const auto fields = decode_frame(f);
    EXPECT_TRUE(fields.ok()) << fields.status().message();
    if (!fields.ok()) continue;
    EXPECT_EQ(fields->node_id, node_id_of(f.id));
    out.node_id = fields->node_id;
    out.sequence = fields->sequence;
    merge_fields(fields->kind, fields->values, out);
  }
  return out;
}

class FrameCodecTest : public ::testing::Test {};

TEST_F(FrameCodecTest, encodes_three_frames_with_pdo_ids_and_little_endian_bytes) {
  // GIVEN a sample of node 5
  const CanSample s = make_sample();
  // WHEN it is encoded
  const auto frames = encode_sample(s);
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  // THEN the ids are 0x180/0x280/0x380 + node, DLC 8, and the bytes are little-endian counts
  EXPECT_EQ((*frames)[0].id, 0x185u);
  EXPECT_EQ((*frames)[1].id, 0x285u);
  EXPECT_EQ((*frames)[2].id, 0x385u);
  for (const CanFrame& f : *frames) EXPECT_EQ(f.dlc, 8);
  // 1234 = 0x04D2; 12.5 deg = 500 = 0x01F4; -33.275 deg = -1331 = 0xFACD; status 0x0001
  const std::array<std::uint8_t, 8> inc{0xD2, 0x04, 0xF4, 0x01, 0xCD, 0xFA, 0x01, 0x00};
  EXPECT_EQ((*frames)[0].data, inc);
  // 512 = 0x0200, -700 = 0xFD44, 1023 = 0x03FF
  const std::array<std::uint8_t, 8> mag{0xD2, 0x04, 0x00, 0x02, 0x44, 0xFD, 0xFF, 0x03};
  EXPECT_EQ((*frames)[1].data, mag);
  // gain 1, reserved 0, 85.3 degC = 853 = 0x0355, status 0x0002
  const std::array<std::uint8_t, 8> sta{0xD2, 0x04, 0x01, 0x00, 0x55, 0x03, 0x02, 0x00};
  EXPECT_EQ((*frames)[2].data, sta);
}

TEST_F(FrameCodecTest, round_trips_a_sample_at_the_field_edges) {
  // GIVEN samples at +-90 deg, the -4096 overflow code, int16 extremes, gain 7, sequence 65535
  CanSample s = make_sample();
  s.node_id = 127;
  s.sequence = 65535;
  s.alpha_x_deg = 90.0;
  s.alpha_y_deg = -90.0;
  s.inclinometer_status = 0xFFFF;
  s.mag_counts = {-4096, 32767, -32768};
  s.gain_code = 7;
  s.temperature_c = -3276.7;
  s.magnetometer_status = 0xFFFF;
  // WHEN encoded and decoded
  const auto frames = encode_sample(s);
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  const CanSample d = decode_all(*frames);
  // THEN every value survives exactly
  EXPECT_EQ(d.node_id, 127);
  EXPECT_EQ(d.sequence, 65535u);
  EXPECT_DOUBLE_EQ(d.alpha_x_deg, 90.0);
  EXPECT_DOUBLE_EQ(d.alpha_y_deg, -90.0);
  EXPECT_EQ(d.inclinometer_status, 0xFFFF);
  EXPECT_EQ(d.mag_counts[0], -4096);
  EXPECT_EQ(d.mag_counts[1], 32767);
  EXPECT_EQ(d.mag_counts[2], -32768);
  EXPECT_EQ(d.gain_code, 7);
  ASSERT_TRUE(d.temperature_c.has_value());
  EXPECT_NEAR(*d.temperature_c, -3276.7, 1e-9);
  EXPECT_EQ(d.magnetometer_status, 0xFFFF);
}

TEST_F(FrameCodecTest, sends_the_low_16_bits_of_the_sequence_so_65536_becomes_0) {
  // GIVEN sequence 65536 (one past the wrap)
  CanSample s = make_sample();
  s.sequence = 65536;
  const auto frames = encode_sample(s);
  ASSERT_TRUE(frames.ok());
  // THEN every frame carries 0
  for (const CanFrame& f : *frames) {
    EXPECT_EQ(f.data[0], 0);
    EXPECT_EQ(f.data[1], 0);
  }
}

TEST_F(FrameCodecTest, rounds_angles_to_the_nearest_0_025_deg) {
  CanSample s = make_sample();
  s.alpha_x_deg = 0.0374;  // 1.496 LSB -> 1
  s.alpha_y_deg = 0.0376;  // 1.504 LSB -> 2
  const auto frames = encode_sample(s);
  ASSERT_TRUE(frames.ok());
  const CanSample d = decode_all(*frames);
  EXPECT_DOUBLE_EQ(d.alpha_x_deg, 0.025);
  EXPECT_DOUBLE_EQ(d.alpha_y_deg, 0.05);
}

TEST_F(FrameCodecTest, round_trips_a_missing_temperature_as_not_available) {
  // GIVEN a sample without a temperature
  CanSample s = make_sample();
  s.temperature_c.reset();
  const auto frames = encode_sample(s);
  ASSERT_TRUE(frames.ok());
  // THEN the wire carries 0x8000 and the decoder gives no temperature
  EXPECT_EQ((*frames)[2].data[4], 0x00);
  EXPECT_EQ((*frames)[2].data[5], 0x80);
  EXPECT_FALSE(decode_all(*frames).temperature_c.has_value());
}

TEST_F(FrameCodecTest, refuses_values_that_do_not_fit_the_frames) {
  struct Case {
    const char* what;
    void (*mutate)(CanSample&);
  };
  const Case cases[] = {
      {"node 0", [](CanSample& s) { s.node_id = 0; }},
      {"node 128", [](CanSample& s) { s.node_id = 128; }},
      {"alpha_x 90.001", [](CanSample& s) { s.alpha_x_deg = 90.001; }},
      {"alpha_y -90.1", [](CanSample& s) { s.alpha_y_deg = -90.1; }},
      {"alpha_x NaN",
       [](CanSample& s) { s.alpha_x_deg = std::numeric_limits<double>::quiet_NaN(); }},
      {"alpha_y inf",
       [](CanSample& s) { s.alpha_y_deg = std::numeric_limits<double>::infinity(); }},
      {"mag 32768", [](CanSample& s) { s.mag_counts[0] = 32768; }},
      {"mag -32769", [](CanSample& s) { s.mag_counts[2] = -32769; }},
      {"gain 8", [](CanSample& s) { s.gain_code = 8; }},
      {"temperature NaN",
       [](CanSample& s) { s.temperature_c = std::numeric_limits<double>::quiet_NaN(); }},
      {"temperature 3300", [](CanSample& s) { s.temperature_c = 3300.0; }},
      {"temperature -3276.8 (the n/a code)", [](CanSample& s) { s.temperature_c = -3276.8; }},
  };
  for (const Case& c : cases) {
    // GIVEN a valid sample with one field out of its range
    CanSample s = make_sample();
    c.mutate(s);
    // WHEN encoded THEN it is refused with kInvalidArgument
    const auto frames = encode_sample(s);
    ASSERT_FALSE(frames.ok()) << c.what;
    EXPECT_EQ(frames.status().code(), core::StatusCode::kInvalidArgument) << c.what;
    EXPECT_FALSE(frames.status().message().empty()) << c.what;
  }
}

TEST_F(FrameCodecTest, decoder_refuses_foreign_ids_wrong_dlc_and_impossible_values) {
  const auto frames = encode_sample(make_sample());
  ASSERT_TRUE(frames.ok());
  // a foreign function code (0x200 = RPDO1), the broadcast node 0, an id above 11 bits
  for (const std::uint32_t id : {0x205u, 0x180u, 0x985u}) {
    CanFrame f = (*frames)[0];
    f.id = id;
    EXPECT_FALSE(decode_frame(f).ok()) << id;
  }
  CanFrame short_frame = (*frames)[1];
  short_frame.dlc = 6;
  EXPECT_FALSE(decode_frame(short_frame).ok());
  CanFrame angle = (*frames)[0];
  angle.data[2] = 0x11;  // alpha_x = 0x0E11 = 3601 LSB > 90 deg
  angle.data[3] = 0x0E;
  EXPECT_FALSE(decode_frame(angle).ok());
  CanFrame gain = (*frames)[2];
  gain.data[2] = 8;
  EXPECT_FALSE(decode_frame(gain).ok());
}

TEST_F(FrameCodecTest, classifies_ids_by_function_code_and_node) {
  EXPECT_EQ(frame_kind_of(0x181), FrameKind::kInclinometer);
  EXPECT_EQ(frame_kind_of(0x2FF), FrameKind::kMagnetometer);
  EXPECT_EQ(frame_kind_of(0x3FF), FrameKind::kStatus);
  EXPECT_FALSE(frame_kind_of(0x080).has_value());  // SYNC/EMCY range
  EXPECT_FALSE(frame_kind_of(0x37F).has_value());  // 0x300 + 127: RPDO2 of node 127
  EXPECT_FALSE(frame_kind_of(0x701).has_value());  // heartbeat
  EXPECT_FALSE(frame_kind_of(0x280).has_value());  // node 0
  EXPECT_EQ(frame_id(FrameKind::kStatus, 42), 0x3AAu);
}

}  // namespace
}  // namespace mwd::can
