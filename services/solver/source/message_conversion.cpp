#include "mwd/solver/message_conversion.hpp"

#include <Eigen/LU>
#include <cmath>

namespace mwd::solver {
namespace {

double or_undefined(const std::optional<double>& value) {
  return value ? *value : transport::kUndefined;
}

constexpr double kDegToRad = 0.017453292519943295;

}  // namespace

core::SensorReading to_sensor_reading(const transport::RawSampleMsg& sample,
                                      const core::MagCalibration& calibration,
                                      const SensorMounting& mounting) {
  core::SensorReading reading;
  if (sample.gravity_sensor == transport::GravitySensor::kAccelerometer) {
    reading.gravity_g = mounting.inclinometer.to_tool(
        Eigen::Vector3d(sample.accel_g[0], sample.accel_g[1], sample.accel_g[2]));
  } else {
    reading.inclinometer = mounting.inclinometer.to_tool(
        core::InclinometerAngles{sample.alpha_x_deg, sample.alpha_y_deg});
  }
  const Eigen::Vector3d counts(sample.mag_counts[0], sample.mag_counts[1], sample.mag_counts[2]);
  reading.field_nT = mounting.magnetometer.to_tool(calibration.apply(counts));
  reading.sensor_status = sample.inclinometer_status | sample.magnetometer_status;
  return reading;
}

transport::AttitudeMsg to_attitude_msg(const core::AttitudeSolution& solution,
                                       const transport::RawSampleMsg& sample) {
  transport::AttitudeMsg msg;
  msg.tool_id = sample.tool_id;
  msg.sequence = sample.sequence;
  msg.t_sample_ns = sample.t_sample_ns;
  msg.inclination_deg = or_undefined(solution.inclination_deg);
  msg.azimuth_magnetic_deg = or_undefined(solution.azimuth_magnetic_deg);
  msg.azimuth_true_deg = or_undefined(solution.azimuth_true_deg);
  msg.azimuth_grid_deg = or_undefined(solution.azimuth_grid_deg);
  msg.toolface_deg = or_undefined(solution.toolface_deg);
  msg.toolface_kind = solution.toolface_kind == core::ToolfaceKind::kMagnetic ? 1 : 0;
  msg.gravity_toolface_deg = or_undefined(solution.gravity_toolface_deg);
  msg.magnetic_toolface_deg = or_undefined(solution.magnetic_toolface_deg);
  msg.total_field_nT = or_undefined(solution.total_field_nT);
  msg.total_gravity_g = or_undefined(solution.total_gravity_g);
  msg.dip_deg = or_undefined(solution.dip_deg);
  msg.qc = solution.qc;
  msg.model = std::string(core::to_string(solution.model));
  return msg;
}

transport::SurveyStationMsg to_survey_station_msg(const core::SurveyStation& station,
                                                  const std::string& tool_id) {
  transport::SurveyStationMsg msg;
  msg.tool_id = tool_id;
  msg.t_first_ns = station.t_first_ns;
  msg.t_last_ns = station.t_last_ns;
  msg.sample_count = static_cast<std::uint32_t>(station.sample_count);
  transport::RawSampleMsg origin;
  origin.tool_id = tool_id;
  origin.t_sample_ns = station.t_last_ns;
  msg.attitude = to_attitude_msg(station.attitude, origin);
  msg.inclination_spread_deg = or_undefined(station.inclination_spread_deg);
  msg.azimuth_spread_deg = or_undefined(station.azimuth_spread_deg);
  msg.toolface_spread_deg = or_undefined(station.toolface_spread_deg);
  return msg;
}

core::Result<core::MagCalibration> to_mag_calibration(const transport::MagCalibrationMsg& msg) {
  core::MagCalibration calibration;
  for (int i = 0; i < 3; ++i) calibration.offset_counts[i] = msg.offset_counts[i];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) calibration.matrix(r, c) = msg.matrix[r * 3 + c];
  }
  calibration.method = msg.method;
  if (!calibration.offset_counts.allFinite() || !calibration.matrix.allFinite()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "calibration of '" + msg.tool_id + "' holds a non-finite number"};
  }
  // Relative to the matrix's scale, so that a counts-to-nT matrix (entries ~77) is judged fairly.
  const double scale = calibration.matrix.cwiseAbs().maxCoeff();
  if (scale == 0.0 || std::abs(calibration.matrix.determinant()) < 1e-9 * scale * scale * scale) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "calibration of '" + msg.tool_id + "' has a singular matrix"};
  }
  return calibration;
}

transport::MagCalibrationMsg to_mag_calibration_msg(const core::MagCalibration& calibration,
                                                    const std::string& tool_id,
                                                    std::int64_t t_created_ns) {
  transport::MagCalibrationMsg msg;
  msg.tool_id = tool_id;
  for (int i = 0; i < 3; ++i) msg.offset_counts[i] = calibration.offset_counts[i];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) msg.matrix[r * 3 + c] = calibration.matrix(r, c);
  }
  msg.method = calibration.method;
  msg.t_created_ns = t_created_ns;
  return msg;
}

std::optional<Eigen::Vector3d> gravity_vector(const core::SensorReading& reading,
                                              const core::AttitudeSolution& solution) {
  if (!solution.inclination_deg) return std::nullopt;
  if (reading.gravity_g) return *reading.gravity_g;
  const double sx = std::sin(reading.inclinometer->alpha_x_deg * kDegToRad);
  const double sy = std::sin(reading.inclinometer->alpha_y_deg * kDegToRad);
  const double gz = std::sqrt(std::max(0.0, 1.0 - sx * sx - sy * sy));
  return Eigen::Vector3d(-sx, -sy, *solution.inclination_deg > 90.0 ? -gz : gz);
}

}  // namespace mwd::solver
