// The one conversion file, both ways, for every message: nothing lost, NaN kept, and through a
// real CDR serialization with the generated type support.
#include <cmath>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "mwd/transport/idl_convert.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

using test::expect_same;

// Message -> IDL -> CDR bytes -> IDL -> message.
template <typename Msg>
Msg through_cdr(const Msg& message) {
  using Traits = fastdds::TopicTraits<Msg>;
  typename Traits::Idl sent;
  EXPECT_TRUE(fastdds::to_idl(message, sent).ok());
  typename Traits::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sent)());
  EXPECT_TRUE(type.serialize(&sent, &payload));
  typename Traits::Idl received;
  EXPECT_TRUE(type.deserialize(&payload, &received));
  Msg out;
  EXPECT_TRUE(fastdds::from_idl(received, out).ok());
  return out;
}

class ConvertTest : public ::testing::Test {};

TEST_F(ConvertTest, raw_sample_survives_round_trip_with_nan) {
  // GIVEN samples of both gravity sensors, one with an undefined temperature
  for (std::uint64_t n : {1ULL, 2ULL}) {
    const RawSampleMsg sent = test::make_raw_sample("tool-7", n);
    ASSERT_TRUE(std::isnan(sent.temperature_c));
    // WHEN converted to the IDL type, serialized and back
    const RawSampleMsg got = through_cdr(sent);
    // THEN every field is the same
    expect_same(sent, got);
  }
}

TEST_F(ConvertTest, attitude_survives_round_trip_with_nan) {
  const AttitudeMsg sent = test::make_attitude("tool-7", 3);
  expect_same(sent, through_cdr(sent));
}

TEST_F(ConvertTest, calibration_survives_round_trip_with_nan) {
  const MagCalibrationMsg sent = test::make_calibration("tool-7", 4);
  expect_same(sent, through_cdr(sent));
}

TEST_F(ConvertTest, survey_station_survives_round_trip_with_nested_attitude) {
  const SurveyStationMsg sent = test::make_survey_station("tool-7", 5);
  expect_same(sent, through_cdr(sent));
}

TEST_F(ConvertTest, health_survives_round_trip_with_largest_counter) {
  const ServiceHealthMsg sent = test::make_health("mwd-solver@rig1", 6);
  expect_same(sent, through_cdr(sent));
}

TEST_F(ConvertTest, keeps_nan_payload_bits_of_undefined_values) {
  // GIVEN an attitude whose azimuth is the project's undefined value
  AttitudeMsg sent = test::make_attitude("t", 1);
  sent.azimuth_true_deg = kUndefined;
  // WHEN converted
  idl::Attitude wire;
  ASSERT_TRUE(fastdds::to_idl(sent, wire).ok());
  // THEN the IDL value is a NaN too (not 0, not a sentinel)
  EXPECT_TRUE(std::isnan(wire.azimuth_true_deg()));
}

TEST_F(ConvertTest, rejects_unknown_gravity_sensor_from_the_wire) {
  // GIVEN a received sample whose enum holds a value no GravitySensor has (a foreign writer)
  idl::RawSample wire;
  ASSERT_TRUE(fastdds::to_idl(test::make_raw_sample("t", 1), wire).ok());
  wire.gravity_sensor(static_cast<idl::GravitySensor>(7));
  // WHEN converted to the message
  RawSampleMsg out;
  const base::Status status = fastdds::from_idl(wire, out);
  // THEN it is refused, saying why
  EXPECT_EQ(status.code(), base::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("gravity_sensor 7"), std::string::npos) << status.message();
}

TEST_F(ConvertTest, rejects_unknown_gravity_sensor_on_write) {
  RawSampleMsg sent = test::make_raw_sample("t", 1);
  sent.gravity_sensor = static_cast<GravitySensor>(9);
  idl::RawSample wire;
  EXPECT_EQ(fastdds::to_idl(sent, wire).code(), base::StatusCode::kInvalidArgument);
}

TEST_F(ConvertTest, maps_gravity_sensor_values_one_to_one) {
  for (GravitySensor sensor : {GravitySensor::kInclinometer, GravitySensor::kAccelerometer}) {
    RawSampleMsg sent = test::make_raw_sample("t", 1);
    sent.gravity_sensor = sensor;
    idl::RawSample wire;
    ASSERT_TRUE(fastdds::to_idl(sent, wire).ok());
    EXPECT_EQ(static_cast<int>(wire.gravity_sensor()), static_cast<int>(sensor));
    EXPECT_EQ(through_cdr(sent).gravity_sensor, sensor);
  }
}

}  // namespace
}  // namespace mwd::transport
