#pragma once
// The forward model: a true attitude and Earth field to what the tool's sensors read, with
// the errors of real parts (ADIS16209 quantisation and bias, HMC5843 gain and quantisation,
// noise, hard and soft iron, magnetometer misalignment). Deterministic for a given seed.

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "mwd/core/sensor_reading.hpp"

namespace mwd::core {

struct TrueAttitude {
  double inclination_deg = 0.0;
  double azimuth_magnetic_deg = 0.0;
  double toolface_deg = 0.0;  // gravity toolface
};

struct EarthField {
  double total_field_nT = 50000.0;
  double dip_deg = 60.0;
  double gravity_g = 1.0;
};

// Exact gravity (g) and field (nT) in the tool frame for an attitude.
struct FieldVectors {
  Eigen::Vector3d gravity_g;
  Eigen::Vector3d field_nT;
};
FieldVectors forward_model(const TrueAttitude& attitude, const EarthField& earth);

struct SensorErrorModel {
  // Inclinometer (ADIS16209: 0.025 deg/LSB, 14-bit two's complement, +-90 deg).
  bool quantize_inclinometer = false;
  double inclinometer_lsb_deg = 0.025;
  double inclinometer_noise_deg = 0.0;  // 1 sigma, per axis
  Eigen::Vector2d inclinometer_bias_deg = Eigen::Vector2d::Zero();
  // Magnetometer (HMC5843: counts per gauss set by its gain; 12-bit, -2048..2047).
  double mag_counts_per_gauss = 1300.0;
  bool quantize_magnetometer = false;
  double mag_noise_nT = 0.0;  // 1 sigma, per axis
  Eigen::Vector3d hard_iron_nT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();         // applied to the true field
  Eigen::Vector3d mag_misalignment_deg = Eigen::Vector3d::Zero();  // small rotation x, y, z
  std::uint64_t seed = 1;
};

struct SimulatedSample {
  InclinometerAngles inclinometer;  // what the inclinometer reports, deg
  Eigen::Vector3d gravity_g;        // an ideal-axis accelerometer with the same noise
  Eigen::Vector3d mag_counts;       // raw magnetometer output (integers when quantised)
  bool mag_overflow = false;        // a raw count left the sensor's range
  Eigen::Vector3d field_nT;         // mag_counts converted with the nominal gain
  SensorReading reading() const;    // inclinometer + field_nT, for the solver
};

class SensorSimulator {
 public:
  SensorSimulator(EarthField earth, SensorErrorModel errors);

  SimulatedSample sample(const TrueAttitude& attitude);
  const EarthField& earth() const { return earth_; }
  const SensorErrorModel& errors() const { return errors_; }

 private:
  EarthField earth_;
  SensorErrorModel errors_;
  Eigen::Matrix3d misalignment_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

// The simulated magnetometer's range of raw output and its overflow code: the HMC5843's (its
// driver, services/acquisition, has the datasheet's own; a test holds the two equal).
inline constexpr int kHmc5843MinCount = -2048;
inline constexpr int kHmc5843MaxCount = 2047;
inline constexpr int kHmc5843OverflowCount = -4096;

}  // namespace mwd::core
