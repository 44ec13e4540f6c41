#include "mwd/core/sensor_simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mwd/core/angles.hpp"

namespace mwd::core {

FieldVectors forward_model(const TrueAttitude& attitude, const EarthField& earth) {
  const double inc = deg_to_rad(attitude.inclination_deg);
  const double az = deg_to_rad(attitude.azimuth_magnetic_deg);
  const double tf = deg_to_rad(attitude.toolface_deg);
  const double dip = deg_to_rad(earth.dip_deg);
  // Tool axes in the earth frame (north, east, down): z along the hole, y the high side
  // rotated by the toolface, x = y cross z.
  const Eigen::Vector3d axis{std::sin(inc) * std::cos(az), std::sin(inc) * std::sin(az),
                             std::cos(inc)};
  const Eigen::Vector3d high_side{std::cos(inc) * std::cos(az), std::cos(inc) * std::sin(az),
                                  -std::sin(inc)};
  const Eigen::Vector3d left = high_side.cross(axis);
  const Eigen::Vector3d x = std::sin(tf) * high_side + std::cos(tf) * left;
  const Eigen::Vector3d y = std::cos(tf) * high_side - std::sin(tf) * left;
  const Eigen::Vector3d down{0.0, 0.0, 1.0};
  const Eigen::Vector3d field{earth.total_field_nT * std::cos(dip), 0.0,
                              earth.total_field_nT * std::sin(dip)};
  return {earth.gravity_g * Eigen::Vector3d{down.dot(x), down.dot(y), down.dot(axis)},
          Eigen::Vector3d{field.dot(x), field.dot(y), field.dot(axis)}};
}

SensorReading SimulatedSample::reading() const {
  SensorReading r;
  r.inclinometer = inclinometer;
  r.field_nT = field_nT;
  if (mag_overflow) r.sensor_status |= kMagnetometerOverflow;
  return r;
}

SensorSimulator::SensorSimulator(EarthField earth, SensorErrorModel errors)
    : earth_(earth), errors_(std::move(errors)), rng_(errors_.seed) {
  const Eigen::Vector3d m = errors_.mag_misalignment_deg * kRadPerDeg;
  misalignment_ = (Eigen::AngleAxisd(m.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(m.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(m.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
}

SimulatedSample SensorSimulator::sample(const TrueAttitude& attitude) {
  const FieldVectors truth = forward_model(attitude, earth_);
  SimulatedSample out;
  const double gt = truth.gravity_g.norm();

  // The inclinometer reports each axis' elevation: asin(-G_axis / |G|).
  double elevation_deg[2];
  for (int axis = 0; axis < 2; ++axis) {
    double deg = rad_to_deg(std::asin(std::clamp(-truth.gravity_g[axis] / gt, -1.0, 1.0)));
    deg += errors_.inclinometer_bias_deg[axis];
    if (errors_.inclinometer_noise_deg > 0.0) {
      deg += errors_.inclinometer_noise_deg * unit_normal_(rng_);
    }
    if (errors_.quantize_inclinometer) {
      deg = std::round(deg / errors_.inclinometer_lsb_deg) * errors_.inclinometer_lsb_deg;
    }
    elevation_deg[axis] = std::clamp(deg, -90.0, 90.0);
  }
  out.inclinometer = {elevation_deg[0], elevation_deg[1]};

  out.gravity_g = truth.gravity_g;
  if (errors_.inclinometer_noise_deg > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      out.gravity_g[axis] += deg_to_rad(errors_.inclinometer_noise_deg) * unit_normal_(rng_);
    }
  }

  Eigen::Vector3d sensed =
      misalignment_ * (errors_.soft_iron * truth.field_nT) + errors_.hard_iron_nT;
  if (errors_.mag_noise_nT > 0.0) {
    for (int axis = 0; axis < 3; ++axis) sensed[axis] += errors_.mag_noise_nT * unit_normal_(rng_);
  }
  const double counts_per_nT = errors_.mag_counts_per_gauss / kNanoteslaPerGauss;
  out.mag_counts = sensed * counts_per_nT;
  if (errors_.quantize_magnetometer) {
    for (int axis = 0; axis < 3; ++axis) {
      double counts = std::round(out.mag_counts[axis]);
      if (counts < kHmc5843MinCount || counts > kHmc5843MaxCount) {
        counts = kHmc5843OverflowCount;  // what the HMC5843 reports when an axis overflows
        out.mag_overflow = true;
      }
      out.mag_counts[axis] = counts;
    }
  }
  out.field_nT = out.mag_counts / counts_per_nT;
  return out;
}

}  // namespace mwd::core
