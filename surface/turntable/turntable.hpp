#pragma once
// The virtual turntable: the paper's section 5 test (fixed inclination and azimuth, the tool
// spun through 360 deg) and a full grid of attitudes, run through the sensor simulator and
// every attitude model, with error statistics against the known truth.

#include <string>
#include <vector>

#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/sensor_simulator.hpp"

namespace mwd::turntable {

struct Scenario {
  std::string name;
  core::SensorErrorModel errors;
  int repeats = 1;  // noisy readings per attitude
};

// The two scenarios of the accuracy report: ideal sensors, and the parts' real errors.
Scenario noise_free_scenario();
Scenario sensor_error_scenario(std::uint64_t seed);

struct ErrorStats {
  double max_abs = 0.0;
  double sum_sq = 0.0;
  std::size_t count = 0;
  std::size_t missing = 0;  // the model gave no value where the truth has one

  void add(double error);
  double rms() const;
};

struct SpinConfig {
  double inclination_deg = 30.0;
  double azimuth_deg = 89.4;
  double step_deg = 10.0;
  core::EarthField earth;
};

struct SpinModelResult {
  core::AttitudeModel model;
  std::vector<double> azimuth_deg;  // per toolface step, NaN where undefined
  double azimuth_span_deg = 0.0;    // arc of the circle the readings cover (360 - widest gap)
  ErrorStats inclination, azimuth, toolface;
};

struct SpinResult {
  std::vector<double> toolface_deg;
  std::vector<SpinModelResult> models;
};

SpinResult run_spin(const SpinConfig& config, const Scenario& scenario,
                    const std::vector<core::AttitudeModel>& models);

struct GridConfig {
  double inclination_step_deg = 5.0;
  double azimuth_step_deg = 15.0;
  double toolface_step_deg = 15.0;
  core::EarthField earth;
};

struct GridBand {
  double min_inclination_deg;
  double max_inclination_deg;  // exclusive, except the last band
};

struct GridRow {
  core::AttitudeModel model;
  GridBand band;
  ErrorStats inclination, azimuth, toolface;
};

// The hemisphere is configured from the truth (as a driller would for an upward hole).
std::vector<GridRow> run_grid(const GridConfig& config, const Scenario& scenario,
                              const std::vector<core::AttitudeModel>& models);

// How often a two-axis tool, left to pick the hemisphere from the reference dip, picks wrong.
struct HemisphereResult {
  std::size_t readings = 0;
  std::size_t wrong = 0;
  std::size_t flagged_ambiguous = 0;
  std::size_t wrong_unflagged = 0;
};
HemisphereResult run_hemisphere_check(const GridConfig& config, const Scenario& scenario);

// The paper's figure 7: one attitude held still, read many times. Its "+-1 deg" is this
// fluctuation; the bias is what the fluctuation does not show.
struct SignedStats {
  double min = 0.0, max = 0.0, sum = 0.0, sum_sq = 0.0;
  std::size_t count = 0;
  void add(double error);
  double mean() const;
  double stddev() const;
};
struct RepeatRow {
  core::AttitudeModel model;
  SignedStats inclination, azimuth, toolface;
};
std::vector<RepeatRow> run_repeatability(const core::TrueAttitude& attitude,
                                         const core::EarthField& earth, const Scenario& scenario,
                                         const std::vector<core::AttitudeModel>& models,
                                         int readings);

std::vector<GridBand> default_bands();

// Markdown renderings.
std::string spin_table_markdown(const SpinConfig& config, const Scenario& scenario,
                                const SpinResult& result);
std::string repeatability_table_markdown(const core::TrueAttitude& attitude,
                                         const Scenario& scenario, int readings,
                                         const std::vector<RepeatRow>& rows);
std::string grid_table_markdown(const Scenario& scenario, const std::vector<GridRow>& rows);

}  // namespace mwd::turntable
