#include "turntable.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "mwd/core/angles.hpp"

namespace mwd::turntable {
namespace {

using core::angle_difference_deg;
using core::AttitudeModel;
using core::AttitudeSolution;
using core::ToolfaceKind;
using core::wrap_360_deg;

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "—";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

core::SolverConfig solver_config(AttitudeModel model, const core::EarthField& earth,
                                 double true_inclination_deg) {
  core::SolverConfig config;
  config.model = model;
  config.hemisphere =
      true_inclination_deg > 90.0 ? core::Hemisphere::kLower : core::Hemisphere::kUpper;
  config.reference.total_field_nT = earth.total_field_nT;
  config.reference.dip_deg = earth.dip_deg;
  return config;
}

// Errors of one solution against the truth it came from.
void score(const AttitudeSolution& s, const core::TrueAttitude& truth, ErrorStats& inclination,
           ErrorStats& azimuth, ErrorStats& toolface) {
  if (s.inclination_deg) {
    inclination.add(*s.inclination_deg - truth.inclination_deg);
  } else {
    ++inclination.missing;
  }
  const bool vertical = truth.inclination_deg == 0.0 || truth.inclination_deg == 180.0;
  if (!vertical) {
    if (s.azimuth_magnetic_deg) {
      azimuth.add(angle_difference_deg(*s.azimuth_magnetic_deg, truth.azimuth_magnetic_deg));
    } else {
      ++azimuth.missing;
    }
  }
  const double true_toolface = s.toolface_kind == ToolfaceKind::kMagnetic
                                   ? wrap_360_deg(truth.toolface_deg + truth.azimuth_magnetic_deg)
                                   : truth.toolface_deg;
  // Straight up or down the high side does not exist; at 0 deg only the magnetic one does.
  const bool toolface_undefined =
      truth.inclination_deg == 180.0 ||
      (truth.inclination_deg == 0.0 && s.toolface_kind == ToolfaceKind::kGravity);
  if (toolface_undefined) {
    // nothing to score
  } else if (s.toolface_deg) {
    toolface.add(angle_difference_deg(*s.toolface_deg, true_toolface));
  } else {
    ++toolface.missing;
  }
}

double covered_arc_deg(std::vector<double> angles) {
  angles.erase(std::remove_if(angles.begin(), angles.end(), [](double a) { return std::isnan(a); }),
               angles.end());
  if (angles.size() < 2) return 0.0;
  std::sort(angles.begin(), angles.end());
  double widest_gap = 360.0 - angles.back() + angles.front();
  for (std::size_t i = 1; i < angles.size(); ++i) {
    widest_gap = std::max(widest_gap, angles[i] - angles[i - 1]);
  }
  return 360.0 - widest_gap;
}

std::string band_label(const GridBand& band) {
  return fixed(band.min_inclination_deg, 0) + "–" + fixed(band.max_inclination_deg, 0);
}

}  // namespace

void ErrorStats::add(double error) {
  max_abs = std::max(max_abs, std::abs(error));
  sum_sq += error * error;
  ++count;
}

double ErrorStats::rms() const {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : std::sqrt(sum_sq / static_cast<double>(count));
}

void SignedStats::add(double error) {
  min = count == 0 ? error : std::min(min, error);
  max = count == 0 ? error : std::max(max, error);
  sum += error;
  sum_sq += error * error;
  ++count;
}

double SignedStats::mean() const {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(count);
}

double SignedStats::stddev() const {
  if (count < 2) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean();
  return std::sqrt(std::max(0.0, (sum_sq - count * m * m) / static_cast<double>(count - 1)));
}

std::vector<RepeatRow> run_repeatability(const core::TrueAttitude& attitude,
                                         const core::EarthField& earth, const Scenario& scenario,
                                         const std::vector<AttitudeModel>& models, int readings) {
  std::vector<RepeatRow> rows;
  for (AttitudeModel model : models) {
    core::SensorSimulator sim(earth, scenario.errors);
    const core::SolverConfig solver = solver_config(model, earth, attitude.inclination_deg);
    RepeatRow row{model, {}, {}, {}};
    for (int i = 0; i < readings; ++i) {
      const AttitudeSolution s = core::solve_attitude(sim.sample(attitude).reading(), solver);
      if (s.inclination_deg) row.inclination.add(*s.inclination_deg - attitude.inclination_deg);
      if (s.azimuth_magnetic_deg) {
        row.azimuth.add(
            angle_difference_deg(*s.azimuth_magnetic_deg, attitude.azimuth_magnetic_deg));
      }
      if (s.toolface_deg)
        row.toolface.add(angle_difference_deg(*s.toolface_deg, attitude.toolface_deg));
    }
    rows.push_back(row);
  }
  return rows;
}

std::string repeatability_table_markdown(const core::TrueAttitude& attitude,
                                         const Scenario& scenario, int readings,
                                         const std::vector<RepeatRow>& rows) {
  std::ostringstream md;
  md << "One attitude held still (inclination " << fixed(attitude.inclination_deg, 1)
     << "°, azimuth " << fixed(attitude.azimuth_magnetic_deg, 1) << "°, toolface "
     << fixed(attitude.toolface_deg, 1) << "°, as in the paper's figure 7), " << readings
     << " readings — " << scenario.name << ". Errors in degrees.\n\n"
     << "| model | azimuth mean error | azimuth fluctuation (min … max) | azimuth σ | "
        "inclination mean error | toolface mean error |\n|---|---:|---:|---:|---:|---:|\n";
  for (const RepeatRow& row : rows) {
    md << "| " << core::to_string(row.model) << " | " << fixed(row.azimuth.mean(), 3) << " | "
       << fixed(row.azimuth.min - row.azimuth.mean(), 2) << " … +"
       << fixed(row.azimuth.max - row.azimuth.mean(), 2) << " | " << fixed(row.azimuth.stddev(), 3)
       << " | " << fixed(row.inclination.mean(), 3) << " | " << fixed(row.toolface.mean(), 3)
       << " |\n";
  }
  return md.str();
}

Scenario noise_free_scenario() {
  return {"noise-free sensors", core::SensorErrorModel{}, 1};
}

Scenario sensor_error_scenario(std::uint64_t seed) {
  core::SensorErrorModel e;
  // ADIS16209: 0.025 deg/LSB, < 0.1 deg linear tilt error (bias), a little noise.
  e.quantize_inclinometer = true;
  e.inclinometer_lsb_deg = 0.025;
  e.inclinometer_noise_deg = 0.02;
  e.inclinometer_bias_deg = {0.05, -0.03};
  // HMC5843 at its default gain (1300 counts/gauss: 77 nT a count), noise of about two
  // counts, and what a calibration leaves: 0.2 deg of axis misalignment.
  e.mag_counts_per_gauss = 1300.0;
  e.quantize_magnetometer = true;
  e.mag_noise_nT = 150.0;
  e.mag_misalignment_deg = {0.2, -0.1, 0.15};
  e.seed = seed;
  return {"ADIS16209 + HMC5843 errors", e, 4};
}

SpinResult run_spin(const SpinConfig& config, const Scenario& scenario,
                    const std::vector<AttitudeModel>& models) {
  SpinResult result;
  for (double tf = 0.0; tf < 360.0 - 1e-9; tf += config.step_deg) result.toolface_deg.push_back(tf);
  for (AttitudeModel model : models) {
    core::SensorSimulator sim(config.earth, scenario.errors);  // same noise for every model
    SpinModelResult m{model, {}, 0.0, {}, {}, {}};
    const core::SolverConfig solver = solver_config(model, config.earth, config.inclination_deg);
    std::vector<double> all_azimuths;
    for (double tf : result.toolface_deg) {
      const core::TrueAttitude truth{config.inclination_deg, config.azimuth_deg, tf};
      double first = std::numeric_limits<double>::quiet_NaN();
      for (int r = 0; r < scenario.repeats; ++r) {
        const AttitudeSolution s = core::solve_attitude(sim.sample(truth).reading(), solver);
        score(s, truth, m.inclination, m.azimuth, m.toolface);
        if (s.azimuth_magnetic_deg) {
          all_azimuths.push_back(*s.azimuth_magnetic_deg);
          if (r == 0) first = *s.azimuth_magnetic_deg;
        }
      }
      m.azimuth_deg.push_back(first);
    }
    m.azimuth_span_deg = covered_arc_deg(all_azimuths);
    result.models.push_back(std::move(m));
  }
  return result;
}

std::vector<GridBand> default_bands() {
  return {{0, 2},    {2, 10},    {10, 30},   {30, 60}, {60, 90},
          {90, 120}, {120, 150}, {150, 180}, {0, 180}};
}

std::vector<GridRow> run_grid(const GridConfig& config, const Scenario& scenario,
                              const std::vector<AttitudeModel>& models) {
  std::vector<double> inclinations{0.5, 1.0, 1.9, 2.1, 89.9, 90.1};
  for (double inc = 0.0; inc <= 180.0 + 1e-9; inc += config.inclination_step_deg) {
    inclinations.push_back(inc);
  }
  std::sort(inclinations.begin(), inclinations.end());
  std::vector<GridRow> rows;
  for (AttitudeModel model : models) {
    core::SensorSimulator sim(config.earth, scenario.errors);
    std::vector<GridRow> model_rows;
    for (const GridBand& band : default_bands()) model_rows.push_back({model, band, {}, {}, {}});
    for (double inc : inclinations) {
      const core::SolverConfig solver = solver_config(model, config.earth, inc);
      for (double az = 0.0; az < 360.0 - 1e-9; az += config.azimuth_step_deg) {
        for (double tf = 0.0; tf < 360.0 - 1e-9; tf += config.toolface_step_deg) {
          const core::TrueAttitude truth{inc, az, tf};
          for (int r = 0; r < scenario.repeats; ++r) {
            const AttitudeSolution s = core::solve_attitude(sim.sample(truth).reading(), solver);
            for (GridRow& row : model_rows) {
              const bool last = row.band.max_inclination_deg >= 180.0;
              if (inc >= row.band.min_inclination_deg &&
                  (inc < row.band.max_inclination_deg || (last && inc <= 180.0))) {
                score(s, truth, row.inclination, row.azimuth, row.toolface);
              }
            }
          }
        }
      }
    }
    rows.insert(rows.end(), model_rows.begin(), model_rows.end());
  }
  return rows;
}

HemisphereResult run_hemisphere_check(const GridConfig& config, const Scenario& scenario) {
  HemisphereResult result;
  core::SensorSimulator sim(config.earth, scenario.errors);
  core::SolverConfig solver;
  solver.hemisphere = core::Hemisphere::kFromDip;
  solver.reference.dip_deg = config.earth.dip_deg;
  for (double inc = config.inclination_step_deg; inc < 180.0; inc += config.inclination_step_deg) {
    if (std::abs(inc - 90.0) < 1e-9) continue;  // both hemispheres are the same attitude
    for (double az = 0.0; az < 360.0 - 1e-9; az += config.azimuth_step_deg) {
      for (double tf = 0.0; tf < 360.0 - 1e-9; tf += config.toolface_step_deg) {
        const AttitudeSolution s =
            core::solve_attitude(sim.sample({inc, az, tf}).reading(), solver);
        ++result.readings;
        const bool ambiguous = (s.qc & core::kQcHemisphereAmbiguous) != 0;
        const bool wrong = !s.inclination_deg || ((*s.inclination_deg > 90.0) != (inc > 90.0));
        result.flagged_ambiguous += ambiguous;
        result.wrong += wrong;
        result.wrong_unflagged += wrong && !ambiguous;
      }
    }
  }
  return result;
}

std::string spin_table_markdown(const SpinConfig& config, const Scenario& scenario,
                                const SpinResult& result) {
  std::ostringstream md;
  md << "Spin at inclination " << fixed(config.inclination_deg, 1) << "°, magnetic azimuth "
     << fixed(config.azimuth_deg, 1) << "°, field " << fixed(config.earth.total_field_nT, 0)
     << " nT, dip " << fixed(config.earth.dip_deg, 1) << "° — " << scenario.name << ".\n\n";
  md << "| toolface (°) |";
  for (const auto& m : result.models) md << ' ' << core::to_string(m.model) << " azimuth (°) |";
  md << "\n|---:|";
  for (std::size_t i = 0; i < result.models.size(); ++i) md << "---:|";
  md << '\n';
  for (std::size_t i = 0; i < result.toolface_deg.size(); ++i) {
    if (std::fmod(result.toolface_deg[i], 30.0) > 1e-9) continue;  // keep the table short
    md << "| " << fixed(result.toolface_deg[i], 0) << " |";
    for (const auto& m : result.models) md << ' ' << fixed(m.azimuth_deg[i], 2) << " |";
    md << '\n';
  }
  md << "\n| model | azimuth span over the spin (°) | max azimuth error (°) | max inclination "
        "error (°) | max toolface error (°) |\n|---|---:|---:|---:|---:|\n";
  for (const auto& m : result.models) {
    md << "| " << core::to_string(m.model) << " | " << fixed(m.azimuth_span_deg, 2) << " | "
       << fixed(m.azimuth.max_abs, 3) << " | " << fixed(m.inclination.max_abs, 3) << " | "
       << fixed(m.toolface.max_abs, 3) << " |\n";
  }
  return md.str();
}

std::string grid_table_markdown(const Scenario& scenario, const std::vector<GridRow>& rows) {
  std::ostringstream md;
  md << "Grid — " << scenario.name << " (" << scenario.repeats
     << " reading(s) per attitude). Errors in degrees, max / RMS.\n\n"
     << "| model | inclination band (°) | inclination max | inclination RMS | azimuth max | "
        "azimuth RMS | toolface max | toolface RMS | readings |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const GridRow& row : rows) {
    md << "| " << core::to_string(row.model) << " | " << band_label(row.band) << " | "
       << fixed(row.inclination.max_abs, 3) << " | " << fixed(row.inclination.rms(), 3) << " | "
       << fixed(row.azimuth.max_abs, 3) << " | " << fixed(row.azimuth.rms(), 3) << " | "
       << fixed(row.toolface.max_abs, 3) << " | " << fixed(row.toolface.rms(), 3) << " | "
       << row.inclination.count << " |\n";
  }
  return md.str();
}

}  // namespace mwd::turntable
