#include "station_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "mwd/core/angles.hpp"

namespace mwd::turntable {
namespace {

// One survey station: the mean of a window of readings, as the solver averages a still window.
core::SensorReading station_reading(core::SensorSimulator& simulator,
                                    const core::TrueAttitude& truth, std::size_t samples) {
  double ax = 0.0, ay = 0.0;
  Eigen::Vector3d field = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < samples; ++i) {
    const core::SimulatedSample s = simulator.sample(truth);
    ax += s.inclinometer.alpha_x_deg;
    ay += s.inclinometer.alpha_y_deg;
    field += s.field_nT;
  }
  const double n = static_cast<double>(samples);
  core::SensorReading reading;
  reading.inclinometer = core::InclinometerAngles{ax / n, ay / n};
  reading.field_nT = field / n;
  return reading;
}

core::SolverConfig config_for(const core::EarthField& earth, double true_inclination_deg) {
  core::SolverConfig config;
  config.hemisphere =
      true_inclination_deg > 90.0 ? core::Hemisphere::kLower : core::Hemisphere::kUpper;
  config.reference.total_field_nT = earth.total_field_nT;
  config.reference.dip_deg = earth.dip_deg;
  return config;
}

// The station as MSA takes it: gravity rebuilt from the solved inclination and toolface.
std::optional<core::MsaStation> msa_station(const core::SensorReading& reading,
                                            const core::AttitudeSolution& solution) {
  if (!solution.inclination_deg || !solution.gravity_toolface_deg) return std::nullopt;
  const double i = core::deg_to_rad(*solution.inclination_deg);
  const double t = core::deg_to_rad(*solution.gravity_toolface_deg);
  return core::MsaStation{
      Eigen::Vector3d(-std::sin(i) * std::sin(t), -std::sin(i) * std::cos(t), std::cos(i)),
      reading.field_nT};
}

std::optional<double> azimuth_with(const core::SensorReading& reading,
                                   const core::SolverConfig& config,
                                   const core::MsaCorrection* correction) {
  core::SensorReading r = reading;
  if (correction) r.field_nT = core::msa_corrected_field(r.field_nT, *correction);
  return core::solve_attitude(r, config).azimuth_magnetic_deg;
}

std::string fixed3(double value) {
  if (std::isnan(value)) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

}  // namespace

double StationErrors::rms() const {
  if (values.empty()) return std::nan("");
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return std::sqrt(sum / static_cast<double>(values.size()));
}

double StationErrors::max() const {
  return values.empty() ? std::nan("") : *std::max_element(values.begin(), values.end());
}

double StationErrors::percentile(double p) const {
  if (values.empty()) return std::nan("");
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const auto index = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, index == 0 ? 0 : index - 1)];
}

core::Result<StationGridResult> run_station_grid(const StationGridConfig& config) {
  const Scenario calibrated = sensor_error_scenario(config.seed);
  core::SensorErrorModel interfered_errors = calibrated.errors;
  interfered_errors.hard_iron_nT = Eigen::Vector3d(0.0, 0.0, config.axial_bias_nT);
  interfered_errors.soft_iron = Eigen::Vector3d(1.0, 1.0, 1.0 + config.axial_scale).asDiagonal();

  // The run MSA estimates from: stations of the interfered tool at attitudes of one run.
  core::SensorSimulator run_simulator(config.earth, interfered_errors);
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> inclination(15.0, 85.0), angle(0.0, 360.0);
  std::vector<core::MsaStation> run;
  for (std::size_t k = 0; k < config.msa_stations; ++k) {
    const core::TrueAttitude truth{inclination(rng), angle(rng), angle(rng)};
    const auto reading = station_reading(run_simulator, truth, config.window_samples);
    const auto solution = core::solve_attitude(reading, config_for(config.earth, 45.0));
    if (auto station = msa_station(reading, solution)) run.push_back(*station);
  }
  auto msa = core::multi_station_analysis(run, {config.earth.total_field_nT, config.earth.dip_deg});
  if (!msa.ok()) return msa.status();

  const std::vector<GridBand> bands{{0, 5},    {5, 10},    {10, 30},        {30, 60},     {60, 90},
                                    {90, 120}, {120, 150}, {150, 180.0001}, {5, 180.0001}};
  StationGridResult result;
  result.msa = *msa;
  for (const auto& band : bands) result.bands.push_back({band, {}, {}, {}, {}});
  core::SensorSimulator clean(config.earth, calibrated.errors);
  core::SensorSimulator interfered(config.earth, interfered_errors);
  for (double inc = 0.0; inc <= 180.0 + 1e-9; inc += config.inclination_step_deg) {
    for (double azi = 0.0; azi < 360.0 - 1e-9; azi += config.azimuth_step_deg) {
      for (double tf = 0.0; tf < 360.0 - 1e-9; tf += config.toolface_step_deg) {
        const core::TrueAttitude truth{inc, azi, tf};
        const core::SolverConfig solver = config_for(config.earth, inc);
        const auto reading = station_reading(clean, truth, config.window_samples);
        const auto solution = core::solve_attitude(reading, solver);
        const auto disturbed = station_reading(interfered, truth, config.window_samples);
        const auto raw = azimuth_with(disturbed, solver, nullptr);
        const auto fixed = azimuth_with(disturbed, solver, &result.msa.correction);
        for (auto& b : result.bands) {
          if (inc < b.band.min_inclination_deg || inc >= b.band.max_inclination_deg) continue;
          if (solution.inclination_deg) b.inclination.add(*solution.inclination_deg - inc);
          // Azimuth is undefined at the vertical; the solver flags it, nothing to score.
          if (inc == 0.0 || inc == 180.0) continue;
          if (solution.azimuth_magnetic_deg) {
            b.azimuth.add(core::angle_difference_deg(*solution.azimuth_magnetic_deg, azi));
          }
          if (raw) b.azimuth_interfered.add(core::angle_difference_deg(*raw, azi));
          if (fixed) b.azimuth_msa.add(core::angle_difference_deg(*fixed, azi));
        }
      }
    }
  }
  return result;
}

std::string format_station_grid(const StationGridConfig& config, const StationGridResult& r) {
  std::ostringstream out;
  out << "Stations: every " << config.inclination_step_deg << " deg of inclination, "
      << config.azimuth_step_deg << " deg of azimuth, " << config.toolface_step_deg
      << " deg of toolface; each the mean of " << config.window_samples
      << " readings. Absolute errors in degrees: RMS, 99.7th percentile (P99.7), max.\n\n";
  out << "| inclination band (°) | stations | inc RMS | inc P99.7 | inc max | azi RMS | azi P99.7 "
         "| azi max | interfered azi P99.7 | interfered azi max | after MSA azi P99.7 | after "
         "MSA azi max |\n";
  out << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& b : r.bands) {
    const bool overall = &b == &r.bands.back();
    const std::string name =
        overall ? "≥ 5 (all)"
                : std::to_string(static_cast<int>(b.band.min_inclination_deg)) + "–" +
                      std::to_string(static_cast<int>(b.band.max_inclination_deg));
    out << "| " << name << " | " << b.inclination.values.size() << " | "
        << fixed3(b.inclination.rms()) << " | " << fixed3(b.inclination.percentile(0.997)) << " | "
        << fixed3(b.inclination.max()) << " | " << fixed3(b.azimuth.rms()) << " | "
        << fixed3(b.azimuth.percentile(0.997)) << " | " << fixed3(b.azimuth.max()) << " | "
        << fixed3(b.azimuth_interfered.percentile(0.997)) << " | "
        << fixed3(b.azimuth_interfered.max()) << " | " << fixed3(b.azimuth_msa.percentile(0.997))
        << " | " << fixed3(b.azimuth_msa.max()) << " |\n";
  }
  const auto& c = r.msa.correction;
  const auto& s = r.msa.sigma;
  out << "\nInterference: axial bias " << config.axial_bias_nT << " nT, axial scale "
      << config.axial_scale * 100.0 << " %. MSA from a run of " << config.msa_stations
      << " stations (inclination 15–85°, any azimuth and toolface): axial bias "
      << fixed3(c.axial_bias_nT) << " ± " << fixed3(s.axial_bias_nT) << " nT, scale "
      << fixed3(c.axial_scale * 100.0) << " ± " << fixed3(s.axial_scale * 100.0)
      << " %, correlation " << fixed3(r.msa.max_correlation) << ", residual RMS "
      << fixed3(r.msa.residual_rms_nT) << " nT.\n";
  return out.str();
}

}  // namespace mwd::turntable
