#pragma once
// What the sensors allow per survey station: the attitude grid surveyed by a tool with the
// ADIS16209 + HMC5843 errors left after calibration (sensor_error_scenario), each station the
// mean of a still window of readings as the solver averages it, solved by the exact model; then
// the same with drill-string axial interference, raw and after multi-station analysis.

#include <string>
#include <vector>

#include "mwd/core/multi_station.hpp"
#include "turntable.hpp"

namespace mwd::turntable {

struct StationGridConfig {
  double inclination_step_deg = 5.0;
  double azimuth_step_deg = 15.0;
  double toolface_step_deg = 30.0;
  std::size_t window_samples = 50;  // the survey detector's default still window
  core::EarthField earth;
  double axial_bias_nT = 500.0;  // the interference of the MSA rows
  double axial_scale = 0.005;
  std::size_t msa_stations = 40;  // the run MSA estimates from (inclination 15..85 deg)
  std::uint64_t seed = 2010;
};

// Absolute errors of a set of stations, deg; NaN (printed as a dash) when there are none.
struct StationErrors {
  std::vector<double> values;
  void add(double error) { values.push_back(std::abs(error)); }
  double rms() const;
  double max() const;
  double percentile(double p) const;  // p in [0, 1]
};

struct StationBand {
  GridBand band;
  StationErrors inclination, azimuth;             // calibrated tool, no interference
  StationErrors azimuth_interfered, azimuth_msa;  // with axial interference: raw, after MSA
};

struct StationGridResult {
  std::vector<StationBand> bands;  // the last one is I >= 5 deg overall
  core::MsaResult msa;
};

core::Result<StationGridResult> run_station_grid(const StationGridConfig& config);

// Markdown table of the result.
std::string format_station_grid(const StationGridConfig& config, const StationGridResult& result);

}  // namespace mwd::turntable
