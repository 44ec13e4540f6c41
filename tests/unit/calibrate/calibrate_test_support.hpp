#pragma once
// Test data for mwd-calibrate: CSV files of raw magnetometer counts made with the core's
// sensor simulator (known hard and soft iron), and a temporary directory per test.

#include <stdlib.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/core/sensor_simulator.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd::calibrate::test {

using mwd::test::TempDir;

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline core::EarthField test_earth() {
  core::EarthField earth;
  earth.total_field_nT = 50000.0;
  earth.dip_deg = 60.0;
  return earth;
}

constexpr double kCountsPerGauss = 1300.0;
constexpr double kCountsPerNt = kCountsPerGauss / 1.0e5;

// Hard iron (nT) and a symmetric positive definite soft iron, as a tool with some steel near
// its magnetometer.
inline core::SensorErrorModel iron_errors(bool off_diagonal_soft_iron = true) {
  core::SensorErrorModel errors;
  errors.mag_counts_per_gauss = kCountsPerGauss;
  errors.quantize_magnetometer = true;
  errors.mag_noise_nT = 20.0;
  errors.hard_iron_nT = Eigen::Vector3d(800.0, -400.0, 1200.0);
  errors.soft_iron << 1.05, 0.00, 0.00, 0.00, 0.97, 0.00, 0.00, 0.00, 1.02;
  if (off_diagonal_soft_iron) {
    errors.soft_iron(0, 1) = errors.soft_iron(1, 0) = 0.02;
    errors.soft_iron(0, 2) = errors.soft_iron(2, 0) = -0.01;
    errors.soft_iron(1, 2) = errors.soft_iron(2, 1) = 0.03;
  }
  errors.seed = 7;
  return errors;
}

struct SimulatedRows {
  std::string csv;
  std::vector<Eigen::Vector3d> true_field_nT;  // tool frame, per row
  std::vector<Eigen::Vector3d> counts;
};

// n attitudes spread over the sphere (uniform in cos I), or, with upper_cap_only, only the
// tool pointing within 40 deg of vertical (a poorly spread set).
inline SimulatedRows ellipsoid_rows(std::size_t n, const core::SensorErrorModel& errors,
                                    bool upper_cap_only = false) {
  core::SensorSimulator simulator(test_earth(), errors);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SimulatedRows rows;
  std::ostringstream csv;
  csv.precision(17);
  csv << "ax_deg,ay_deg,hx,hy,hz\n";
  for (std::size_t i = 0; i < n; ++i) {
    core::TrueAttitude attitude;
    const double cos_i = upper_cap_only ? 1.0 - unit(rng) * (1.0 - std::cos(40.0 * M_PI / 180.0))
                                        : 2.0 * unit(rng) - 1.0;
    attitude.inclination_deg = std::acos(cos_i) * 180.0 / M_PI;
    attitude.azimuth_magnetic_deg = upper_cap_only ? 10.0 * unit(rng) : 360.0 * unit(rng);
    attitude.toolface_deg = upper_cap_only ? 10.0 * unit(rng) : 360.0 * unit(rng);
    const auto sample = simulator.sample(attitude);
    rows.true_field_nT.push_back(core::forward_model(attitude, test_earth()).field_nT);
    rows.counts.push_back(sample.mag_counts);
    csv << sample.inclinometer.alpha_x_deg << "," << sample.inclinometer.alpha_y_deg << ","
        << sample.mag_counts.x() << "," << sample.mag_counts.y() << "," << sample.mag_counts.z()
        << "\n";
  }
  rows.csv = csv.str();
  return rows;
}

// The turntable attitudes (tool horizontal): each sensor axis horizontal, pointing to
// magnetic north and then south. At I = 90 and TF = 0, y points up and x = y x z; at TF = 90
// x points up and y = z x x.
inline core::TrueAttitude turntable_attitude(std::size_t step) {
  static const double azimuth[6] = {90.0, 270.0, 270.0, 90.0, 0.0, 180.0};
  static const double toolface[6] = {0.0, 0.0, 90.0, 90.0, 0.0, 0.0};
  core::TrueAttitude a;
  a.inclination_deg = 90.0;
  a.azimuth_magnetic_deg = azimuth[step];
  a.toolface_deg = toolface[step];
  return a;
}

inline const char* kStepNames[6] = {"x_north", "x_south", "y_north",
                                    "y_south", "z_north", "z_south"};

// rows_per_step rows per step, in procedure order; with_step_column adds the step name.
inline std::string turntable_csv(const core::SensorErrorModel& errors, std::size_t rows_per_step,
                                 bool with_step_column) {
  core::SensorSimulator simulator(test_earth(), errors);
  std::ostringstream csv;
  csv.precision(17);
  csv << (with_step_column ? "step,hx,hy,hz\n" : "hx,hy,hz\n");
  for (std::size_t step = 0; step < 6; ++step) {
    for (std::size_t i = 0; i < rows_per_step; ++i) {
      const auto sample = simulator.sample(turntable_attitude(step));
      if (with_step_column) csv << kStepNames[step] << ",";
      csv << sample.mag_counts.x() << "," << sample.mag_counts.y() << "," << sample.mag_counts.z()
          << "\n";
    }
  }
  return csv.str();
}

}  // namespace mwd::calibrate::test
