#pragma once
// Plain sensor readings in the tool frame, the input of the attitude solver.
//
// Tool frame (ISCWSA): z along the tool axis, downhole; at toolface 0, y points to the high
// side and x to the left, looking downhole. Readings reach this struct after the sensor
// mounting (axis order and signs) and the magnetometer calibration have been applied.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace mwd::core {

// A dual-axis inclinometer: each axis' elevation above the horizontal, degrees.
struct InclinometerAngles {
  double alpha_x_deg = 0.0;
  double alpha_y_deg = 0.0;
};

// Problems the acquisition side already knows about (driver alarm bits, overflow codes).
enum SensorStatusBits : std::uint32_t {
  kSensorOk = 0,
  kInclinometerAlarm = 1u << 0,    // the inclinometer's own diagnostic/alarm bit was set
  kMagnetometerOverflow = 1u << 1  // the magnetometer reported overflow (HMC5843: -4096)
};

struct SensorReading {
  // Exactly one of the two gravity sensors is set.
  std::optional<InclinometerAngles> inclinometer;
  std::optional<Eigen::Vector3d> gravity_g;  // tri-axial accelerometer, in g
  Eigen::Vector3d field_nT = Eigen::Vector3d::Zero();
  std::uint32_t sensor_status = kSensorOk;  // SensorStatusBits
};

}  // namespace mwd::core
