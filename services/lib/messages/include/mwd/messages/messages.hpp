#pragma once
// The messages that travel between the services, as plain structs (no transport, no core: a
// library of its own, so every layer can name them). The DDS backend converts
// them to and from its generated IDL types in one file; nothing else sees those types.
//
// Angles in degrees; NaN means undefined (the core's std::nullopt); times in ns.

#include <array>
#include <cstdint>
#include <limits>
#include <string>

namespace mwd::messages {

inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

enum class GravitySensor : std::uint8_t { kInclinometer = 0, kAccelerometer = 1 };

// One raw sensor sample of one tool (topic "mwd/raw_sample", keyed by tool_id).
struct RawSampleMsg {
  std::string tool_id;
  std::uint64_t sequence = 0;
  std::int64_t t_sample_ns = 0;  // tool clock
  GravitySensor gravity_sensor = GravitySensor::kInclinometer;
  double alpha_x_deg = 0.0;  // inclinometer elevations (kInclinometer)
  double alpha_y_deg = 0.0;
  std::uint32_t inclinometer_status = 0;            // core::SensorStatusBits of the gravity sensor
  std::array<double, 3> accel_g{0.0, 0.0, 0.0};     // kAccelerometer
  std::array<double, 3> mag_counts{0.0, 0.0, 0.0};  // raw magnetometer output
  double mag_counts_per_gauss = 1300.0;             // the gain the counts were read at
  std::uint32_t magnetometer_status = 0;            // core::SensorStatusBits of the magnetometer
  double temperature_c = kUndefined;
};

// The attitude solved from one raw sample (topic "mwd/attitude", keyed by tool_id).
struct AttitudeMsg {
  std::string tool_id;
  std::uint64_t sequence = 0;  // of the input sample
  std::int64_t t_sample_ns = 0;
  double inclination_deg = kUndefined;
  double azimuth_magnetic_deg = kUndefined;
  double azimuth_true_deg = kUndefined;
  double azimuth_grid_deg = kUndefined;
  double toolface_deg = kUndefined;
  std::uint8_t toolface_kind = 0;  // 0 gravity, 1 magnetic
  double gravity_toolface_deg = kUndefined;
  double magnetic_toolface_deg = kUndefined;
  double total_field_nT = kUndefined;
  double total_gravity_g = kUndefined;
  double dip_deg = kUndefined;
  std::uint32_t qc = 0;  // core::QcFlag bits
  std::string model;     // "exact", "paper", ...
  // Where the reference field (total field, dip, declination) came from: "typed" (the config's
  // values), a geomagnetic model's name ("wmm2025", "wmm2020") when it gave at least one of
  // them, "none" when the model had no value at the sample's date (qc reference_unavailable).
  std::string reference_source = "typed";
};

// A magnetometer calibration for one tool (topic "mwd/mag_calibration", durable).
struct MagCalibrationMsg {
  std::string tool_id;
  std::array<double, 3> offset_counts{0.0, 0.0, 0.0};
  std::array<double, 9> matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, counts -> nT
  std::string method;
  std::int64_t t_created_ns = 0;
};

// A static survey: averaged attitude while the tool was still (topic "mwd/survey_station").
struct SurveyStationMsg {
  std::string tool_id;
  std::int64_t t_first_ns = 0;
  std::int64_t t_last_ns = 0;
  std::uint32_t sample_count = 0;
  AttitudeMsg attitude;  // of the averaged reading
  double inclination_spread_deg = kUndefined;
  double azimuth_spread_deg = kUndefined;
  double toolface_spread_deg = kUndefined;
  // Measured depth of the survey sensor (the bit's depth less the sensor's distance behind the
  // bit) when the station was taken; NaN when no depth was known.
  double measured_depth_m = kUndefined;
};

// A depth reading of the rig (topic "mwd/rig_depth", keyed by well_id, durable): from the rig's
// depth system, a simulator, or entered by hand. Measured depths in metres.
struct RigDepthMsg {
  std::string well_id;
  std::int64_t t_ns = 0;
  double bit_depth_m = kUndefined;
  double hole_depth_m = kUndefined;
  std::string source;
};

// Counters of a service (topic "mwd/service_health", keyed by service name).
struct ServiceHealthMsg {
  std::string service;  // e.g. "mwd-solver@rig1"
  std::int64_t t_report_ns = 0;
  std::uint64_t samples_received = 0;
  std::uint64_t samples_rejected = 0;  // invalid readings: no solution published
  std::uint64_t solutions_published = 0;
  std::uint64_t qc_flagged = 0;  // solutions with a QC flag other than geometry
  std::uint64_t unknown_tools = 0;
  std::string detail;
};

}  // namespace mwd::messages
