#pragma once
// Message values with every field distinct (and some NaN), and field-by-field comparison where
// NaN equals NaN, shared by the conversion and the bus tests.

#include <cmath>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "mwd/transport/messages.hpp"

namespace mwd::transport::test {

inline ::testing::AssertionResult same_double(const char* name, double a, double b) {
  if ((std::isnan(a) && std::isnan(b)) || a == b) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << name << ": " << a << " != " << b;
}

#define MWD_SAME(field) EXPECT_EQ(a.field, b.field) << #field
#define MWD_SAME_DOUBLE(field) EXPECT_TRUE(same_double(#field, a.field, b.field))

inline void expect_same(const RawSampleMsg& a, const RawSampleMsg& b) {
  MWD_SAME(tool_id);
  MWD_SAME(sequence);
  MWD_SAME(t_sample_ns);
  MWD_SAME(gravity_sensor);
  MWD_SAME_DOUBLE(alpha_x_deg);
  MWD_SAME_DOUBLE(alpha_y_deg);
  MWD_SAME(inclinometer_status);
  for (int i = 0; i < 3; ++i) MWD_SAME_DOUBLE(accel_g[i]);
  for (int i = 0; i < 3; ++i) MWD_SAME_DOUBLE(mag_counts[i]);
  MWD_SAME_DOUBLE(mag_counts_per_gauss);
  MWD_SAME(magnetometer_status);
  MWD_SAME_DOUBLE(temperature_c);
}

inline void expect_same(const AttitudeMsg& a, const AttitudeMsg& b) {
  MWD_SAME(tool_id);
  MWD_SAME(sequence);
  MWD_SAME(t_sample_ns);
  MWD_SAME_DOUBLE(inclination_deg);
  MWD_SAME_DOUBLE(azimuth_magnetic_deg);
  MWD_SAME_DOUBLE(azimuth_true_deg);
  MWD_SAME_DOUBLE(azimuth_grid_deg);
  MWD_SAME_DOUBLE(toolface_deg);
  MWD_SAME(toolface_kind);
  MWD_SAME_DOUBLE(gravity_toolface_deg);
  MWD_SAME_DOUBLE(magnetic_toolface_deg);
  MWD_SAME_DOUBLE(total_field_nT);
  MWD_SAME_DOUBLE(total_gravity_g);
  MWD_SAME_DOUBLE(dip_deg);
  MWD_SAME(qc);
  MWD_SAME(model);
  MWD_SAME(reference_source);
}

inline void expect_same(const MagCalibrationMsg& a, const MagCalibrationMsg& b) {
  MWD_SAME(tool_id);
  for (int i = 0; i < 3; ++i) MWD_SAME_DOUBLE(offset_counts[i]);
  for (int i = 0; i < 9; ++i) MWD_SAME_DOUBLE(matrix[i]);
  MWD_SAME(method);
  MWD_SAME(t_created_ns);
}

inline void expect_same(const SurveyStationMsg& a, const SurveyStationMsg& b) {
  MWD_SAME(tool_id);
  MWD_SAME(t_first_ns);
  MWD_SAME(t_last_ns);
  MWD_SAME(sample_count);
  expect_same(a.attitude, b.attitude);
  MWD_SAME_DOUBLE(inclination_spread_deg);
  MWD_SAME_DOUBLE(azimuth_spread_deg);
  MWD_SAME_DOUBLE(toolface_spread_deg);
}

inline void expect_same(const ServiceHealthMsg& a, const ServiceHealthMsg& b) {
  MWD_SAME(service);
  MWD_SAME(t_report_ns);
  MWD_SAME(samples_received);
  MWD_SAME(samples_rejected);
  MWD_SAME(solutions_published);
  MWD_SAME(qc_flagged);
  MWD_SAME(unknown_tools);
  MWD_SAME(detail);
}

#undef MWD_SAME
#undef MWD_SAME_DOUBLE

// `n` makes the values of different messages differ.
inline RawSampleMsg make_raw_sample(const std::string& tool, std::uint64_t n) {
  RawSampleMsg m;
  m.tool_id = tool;
  m.sequence = 0x1'0000'0000ULL + n;  // above 32 bits
  m.t_sample_ns = -1'234'567'890'123LL + static_cast<std::int64_t>(n);
  m.gravity_sensor = n % 2 == 0 ? GravitySensor::kAccelerometer : GravitySensor::kInclinometer;
  m.alpha_x_deg = 12.5 + static_cast<double>(n);
  m.alpha_y_deg = -3.25;
  m.inclinometer_status = 0x8000'0001U;
  m.accel_g = {0.125, -0.5, 0.875 + static_cast<double>(n)};
  m.mag_counts = {-812.0, 95.5, 1023.0};
  m.mag_counts_per_gauss = 1090.0;
  m.magnetometer_status = 7;
  m.temperature_c = kUndefined;
  return m;
}

inline AttitudeMsg make_attitude(const std::string& tool, std::uint64_t n) {
  AttitudeMsg m;
  m.tool_id = tool;
  m.sequence = n;
  m.t_sample_ns = 1'700'000'000'000'000'000LL + static_cast<std::int64_t>(n);
  m.inclination_deg = 45.0 + static_cast<double>(n) / 8.0;
  m.azimuth_magnetic_deg = 359.9;
  m.azimuth_true_deg = kUndefined;
  m.azimuth_grid_deg = kUndefined;
  m.toolface_deg = 132.1;
  m.toolface_kind = 1;
  m.gravity_toolface_deg = kUndefined;
  m.magnetic_toolface_deg = 132.1;
  m.total_field_nT = 48'123.5;
  m.total_gravity_g = 1.0001;
  m.dip_deg = 62.25;
  m.qc = 0x105;
  m.model = "paper-corrected";
  m.reference_source = "wmm2020";
  return m;
}

inline MagCalibrationMsg make_calibration(const std::string& tool, std::uint64_t n) {
  MagCalibrationMsg m;
  m.tool_id = tool;
  m.offset_counts = {1.5, -2.5, static_cast<double>(n)};
  m.matrix = {76.9, 0.1, -0.2, 0.3, 77.1, 0.4, -0.5, 0.6, kUndefined};
  m.method = "ellipsoid-fit #" + std::to_string(n);
  m.t_created_ns = 42 + static_cast<std::int64_t>(n);
  return m;
}

inline SurveyStationMsg make_survey_station(const std::string& tool, std::uint64_t n) {
  SurveyStationMsg m;
  m.tool_id = tool;
  m.t_first_ns = 1000 + static_cast<std::int64_t>(n);
  m.t_last_ns = 9000 + static_cast<std::int64_t>(n);
  m.sample_count = 64 + static_cast<std::uint32_t>(n);
  m.attitude = make_attitude(tool, n + 100);
  m.inclination_spread_deg = 0.01;
  m.azimuth_spread_deg = kUndefined;
  m.toolface_spread_deg = 0.4;
  return m;
}

inline ServiceHealthMsg make_health(const std::string& service, std::uint64_t n) {
  ServiceHealthMsg m;
  m.service = service;
  m.t_report_ns = 77 + static_cast<std::int64_t>(n);
  m.samples_received = 18'446'744'073'709'551'615ULL;  // the largest uint64
  m.samples_rejected = 3;
  m.solutions_published = 1000 + n;
  m.qc_flagged = 5;
  m.unknown_tools = 1;
  m.detail = "ok \xC2\xB0 detail " + std::to_string(n);
  return m;
}

inline void expect_same(const RigDepthMsg& a, const RigDepthMsg& b) {
  EXPECT_EQ(a.well_id, b.well_id);
  EXPECT_EQ(a.t_ns, b.t_ns);
  EXPECT_TRUE(same_double("bit_depth_m", a.bit_depth_m, b.bit_depth_m));
  EXPECT_TRUE(same_double("hole_depth_m", a.hole_depth_m, b.hole_depth_m));
  EXPECT_EQ(a.source, b.source);
}

inline RigDepthMsg make_rig_depth(const std::string& well, std::uint64_t n) {
  RigDepthMsg m;
  m.well_id = well;
  m.t_ns = 5000 + static_cast<std::int64_t>(n);
  m.bit_depth_m = 1000.25 + static_cast<double>(n);
  m.hole_depth_m = n % 2 == 0 ? kUndefined : 1200.5;
  m.source = "hand #" + std::to_string(n);
  return m;
}

}  // namespace mwd::transport::test
