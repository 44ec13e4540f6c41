#pragma once
// How a sensor is mounted in the tool: which sensor axis, with which sign, gives each tool
// axis. Mounting is configuration, never code.
//
// Text form: three comma-separated signed axes naming, in tool order x,y,z, the sensor axis
// that gives it, e.g. "+x,+y,+z" (identity) or "-y,+x,+z" (rotated 90 deg about z).
// Fails (kParseError) on anything that is not a signed permutation of x, y, z.

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "mwd/core/sensor_reading.hpp"
#include "mwd/core/status.hpp"

namespace mwd::core {

class AxisMounting {
 public:
  AxisMounting() = default;  // identity

  static Result<AxisMounting> parse(std::string_view text);
  std::string to_string() const;

  // Sensor-frame vector to tool frame.
  Eigen::Vector3d to_tool(const Eigen::Vector3d& sensor) const {
    return {sign_[0] * sensor[source_[0]], sign_[1] * sensor[source_[1]],
            sign_[2] * sensor[source_[2]]};
  }

  // A dual-axis inclinometer's elevations to tool frame. An elevation maps like a vector
  // component (negating an axis negates its elevation). Only valid when z maps to +-z.
  bool maps_z_to_z() const { return source_[2] == 2; }
  InclinometerAngles to_tool(const InclinometerAngles& sensor) const;

 private:
  std::array<int, 3> source_{0, 1, 2};
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
};

}  // namespace mwd::core
