// mwd-turntable: the virtual turntable. Reproduces the paper's section 5 test and sweeps a
// full grid of attitudes for every model, noise-free and with the sensors' errors; prints
// Markdown tables (docs/ACCURACY.md is made of them).
#include <iostream>

#include "mwd/service/cli_app.hpp"
#include "station_accuracy.hpp"
#include "turntable.hpp"

int main(int argc, char** argv) {
  using namespace mwd;
  service::CliApp cli_app{"mwd-turntable", "Virtual turntable: attitude accuracy of every model"};
  CLI::App& app = cli_app.cli();
  turntable::SpinConfig spin;
  turntable::GridConfig grid;
  std::string section = "all";
  std::uint64_t seed = 2010;
  double dip_deg = 60.0, field_nT = 50000.0;
  app.add_option("--section", section,
                 "spin | grid | all | station (survey stations, with MSA on interference)")
      ->check(CLI::IsMember({"spin", "grid", "all", "station"}))
      ->capture_default_str();
  app.add_option("--spin-inc-deg", spin.inclination_deg, "spin test inclination")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  app.add_option("--spin-azi-deg", spin.azimuth_deg, "spin test magnetic azimuth")
      ->check(CLI::Range(0.0, 360.0))
      ->capture_default_str();
  app.add_option("--grid-step-deg", grid.inclination_step_deg, "grid inclination step")
      ->check(CLI::Range(0.5, 90.0))
      ->capture_default_str();
  app.add_option("--dip-deg", dip_deg, "Earth field dip")
      ->check(CLI::Range(-89.0, 89.0))
      ->capture_default_str();
  app.add_option("--field-nt", field_nT, "Earth field total")
      ->check(CLI::Range(1000.0, 100000.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "noise seed")->capture_default_str();
  if (auto code = cli_app.parse(argc, argv)) return *code;

  spin.earth = grid.earth = core::EarthField{field_nT, dip_deg, 1.0};
  const std::vector<core::AttitudeModel> models{
      core::AttitudeModel::kExact, core::AttitudeModel::kPaper,
      core::AttitudeModel::kPaperCorrected, core::AttitudeModel::kEq3};
  const std::vector<turntable::Scenario> scenarios{turntable::noise_free_scenario(),
                                                   turntable::sensor_error_scenario(seed)};
  if (section == "spin" || section == "all") {
    std::cout << "## The paper's turntable test (section 5)\n\n";
    for (const auto& scenario : scenarios) {
      std::cout << turntable::spin_table_markdown(spin, scenario,
                                                  turntable::run_spin(spin, scenario, models))
                << '\n';
    }
  }
  if (section == "spin" || section == "all") {
    const core::TrueAttitude held{30.0, 89.4, 132.1};
    const auto& noisy = scenarios.back();
    std::cout << turntable::repeatability_table_markdown(
                     held, noisy, 500,
                     turntable::run_repeatability(held, spin.earth, noisy, models, 500))
              << '\n';
  }
  if (section == "grid" || section == "all") {
    std::cout << "## Full grid: inclination 0–180°, every azimuth and toolface\n\n";
    for (const auto& scenario : scenarios) {
      std::cout << turntable::grid_table_markdown(scenario,
                                                  turntable::run_grid(grid, scenario, models))
                << '\n';
    }
    for (const auto& scenario : scenarios) {
      const auto h = turntable::run_hemisphere_check(grid, scenario);
      std::cout << "Hemisphere from the reference dip (two-axis inclinometer, exact model) — "
                << scenario.name << ": " << h.readings << " readings, " << h.wrong
                << " wrong hemisphere, " << h.flagged_ambiguous << " flagged ambiguous, "
                << h.wrong_unflagged << " wrong and not flagged.\n\n";
    }
  }
  if (section == "station") {
    turntable::StationGridConfig station;
    station.earth = grid.earth;
    station.seed = seed;
    const auto result = turntable::run_station_grid(station);
    if (!result.ok()) {
      std::cerr << "mwd-turntable: " << result.status().message() << "\n";
      return 1;
    }
    std::cout << "## Survey stations: calibrated ADIS16209 + HMC5843, station averaging, MSA\n\n"
              << turntable::format_station_grid(station, *result) << '\n';
  }
  return 0;
}
