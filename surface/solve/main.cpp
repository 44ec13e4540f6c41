// mwd-solve: attitude from CSV sensor readings, one row at a time (stdin to stdout).
#include <chrono>
#include <iostream>
#include <optional>
#include <string>

#include "mwd/common/calibration_file.hpp"
#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/common/site_reference.hpp"
#include "mwd/service/cli_app.hpp"
#include "solve_csv.hpp"

namespace {

constexpr const char* kDescription = R"(Solves tool attitude from CSV sensor readings on stdin.

Input columns (header required): ax_deg,ay_deg (dual-axis inclinometer, elevations in deg)
or gx,gy,gz (accelerometer, g), and hx,hy,hz (field in nT, or raw counts with --calibration).
Every input column passes through; appended: inc_deg,azi_mag_deg,azi_true_deg,azi_grid_deg,
tf_deg,tf_kind,gtf_deg,mtf_deg,btotal,dip_deg,qc. An undefined value is an empty cell.

With --ref-model, the reference total field, dip and declination come from the geomagnetic
model at the site (--ref-latitude-deg, --ref-longitude-deg, --ref-height-m) on --ref-date
(default: today, UTC); --ref-field-nt, --ref-dip-deg and --declination-deg override the model's
value they give. A last column ref_source names the model. A date outside the model's validity
window is refused.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::CliApp cli_app{
      "mwd-solve",
      kDescription,
      {{service::kExitUsage, "or input that is unusable (no header, missing columns)"}}};
  CLI::App& app = cli_app.cli();

  std::string model_name = "exact";
  std::string hemisphere_name = "upper";
  std::string incl_mounting = "+x,+y,+z";
  std::string mag_mounting = "+x,+y,+z";
  std::string calibration_path;
  std::optional<double> ref_field_nT, ref_dip_deg;
  std::optional<std::string> ref_model, ref_date;
  std::optional<double> ref_latitude_deg, ref_longitude_deg, ref_height_m;
  solve::SolveCsvOptions options;
  auto& reference = options.solver.reference;

  app.add_option("--model", model_name, "exact | paper | paper-corrected | eq3")
      ->capture_default_str();
  app.add_option("--tf-switch-deg", options.solver.toolface_switch_deg,
                 "magnetic toolface below this inclination")
      ->capture_default_str();
  CLI::Option* declination = app.add_option("--declination-deg", reference.declination_deg,
                                            "true = magnetic + declination (east positive)")
                                 ->capture_default_str();
  app.add_option("--convergence-deg", reference.grid_convergence_deg, "grid = true - convergence")
      ->capture_default_str();
  app.add_option("--ref-field-nt", ref_field_nT, "reference total field for QC, nT");
  app.add_option("--ref-dip-deg", ref_dip_deg, "reference dip for QC and --hemisphere from-dip");
  app.add_option("--ref-model", ref_model, "wmm2025 | wmm2020: the reference from the model");
  app.add_option("--ref-latitude-deg", ref_latitude_deg, "the site's geodetic latitude");
  app.add_option("--ref-longitude-deg", ref_longitude_deg, "the site's longitude, east positive");
  app.add_option("--ref-height-m", ref_height_m, "the site's height above the WGS-84 ellipsoid");
  app.add_option("--ref-date", ref_date, "the rows' date: YYYY-MM-DD or a decimal year");
  app.add_option("--field-tolerance-nt", options.solver.limits.total_field_tolerance_nT)
      ->capture_default_str();
  app.add_option("--dip-tolerance-deg", options.solver.limits.dip_tolerance_deg)
      ->capture_default_str();
  app.add_option("--hemisphere", hemisphere_name,
                 "two-axis inclinometer: upper (I<=90), lower, or from-dip")
      ->capture_default_str();
  app.add_option("--incl-mounting", incl_mounting, "sensor-to-tool axes, e.g. +x,+y,+z")
      ->capture_default_str();
  app.add_option("--mag-mounting", mag_mounting, "sensor-to-tool axes, e.g. +x,+y,+z")
      ->capture_default_str();
  app.add_option("--calibration", calibration_path,
                 "magnetometer calibration file: hx,hy,hz are raw counts");
  if (auto code = cli_app.parse(argc, argv)) return *code;

  auto model = core::parse_attitude_model(model_name);
  auto hemisphere = core::parse_hemisphere(hemisphere_name);
  auto incl = core::AxisMounting::parse(incl_mounting);
  auto mag = core::AxisMounting::parse(mag_mounting);
  for (const core::Status& status :
       {model.status(), hemisphere.status(), incl.status(), mag.status()}) {
    if (!status.ok()) return cli_app.fail(service::kExitUsage, status.message());
  }
  options.solver.model = *model;
  options.solver.hemisphere = *hemisphere;
  options.inclinometer_mounting = *incl;
  options.magnetometer_mounting = *mag;
  reference.total_field_nT = ref_field_nT;
  reference.dip_deg = ref_dip_deg;
  if (ref_model || ref_latitude_deg || ref_longitude_deg || ref_height_m || ref_date) {
    common::ReferenceSite site;
    if (ref_model) site.model = *ref_model;
    site.latitude_deg = ref_latitude_deg;
    site.longitude_deg = ref_longitude_deg;
    if (ref_height_m) site.height_m = *ref_height_m;
    auto site_reference =
        common::SiteReference::create({reference, declination->count() > 0}, site);
    if (!site_reference.ok()) {
      return cli_app.fail(service::kExitUsage, site_reference.status().message());
    }
    options.reference = *site_reference;
    // Today's UTC date by default, as NOAA's software reckons a date.
    options.reference_year =
        core::decimal_year_from_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count());
    if (ref_date) {
      auto year = common::parse_decimal_year(*ref_date);
      if (!year.ok()) {
        return cli_app.fail(service::kExitUsage, "--ref-date: " + year.status().message());
      }
      options.reference_year = *year;
    }
    // A date the model does not cover is refused, not solved with a missing reference.
    if (auto valid = options.reference.check_valid_at_year(options.reference_year); !valid.ok()) {
      return cli_app.fail(service::kExitUsage, valid.message());
    }
  }
  if (!calibration_path.empty()) {
    auto calibration = common::load_calibration_file(calibration_path);
    if (!calibration.ok()) {
      return cli_app.fail(service::kExitUsage, calibration.status().message());
    }
    options.calibration = *calibration;
  }
  std::ios::sync_with_stdio(false);
  return solve::solve_csv(std::cin, std::cout, std::cerr, options);
}
