// mwd-field: the geomagnetic reference field (World Magnetic Model) at positions and dates,
// from CSV (stdin to stdout) or for one point given by flags.
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "field_csv.hpp"
#include "mwd/common/csv.hpp"
#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/service/cli_app.hpp"

namespace {

constexpr const char* kDescription = R"(The geomagnetic field from the World Magnetic Model.

CSV on stdin (header required) with columns decimal_year,height_km,lat_deg,lon_deg (geodetic
WGS-84 latitude, longitude east, height above the ellipsoid); every other column passes through.
Appended: X_nT,Y_nT,Z_nT (north, east, down),H_nT,F_nT,I_deg (dip),D_deg (declination, east
positive),GV_deg (grid variation, only at |latitude| >= 55, else empty),status ("ok" or why the
row could not be evaluated: bad numbers, a position out of range, a date outside the model's
validity window). With --lat-deg and --date, one point instead of stdin.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::CliApp cli_app{
      "mwd-field",
      kDescription,
      {{service::kExitUsage, "or the input, the model or the date is unusable"}}};
  CLI::App& app = cli_app.cli();

  std::string model_name = common::builtin_geomagnetic_models().front();
  std::string cof_path;
  std::optional<double> latitude_deg, longitude_deg;
  double height_m = 0.0;
  std::string date;
  auto* model_option = app.add_option("--model", model_name, "built-in model: wmm2025 | wmm2020")
                           ->capture_default_str();
  app.add_option("--cof", cof_path, "a NOAA .COF coefficient file instead of a built-in model")
      ->excludes(model_option);
  auto* lat_option = app.add_option("--lat-deg", latitude_deg, "one point: geodetic latitude");
  auto* lon_option = app.add_option("--lon-deg", longitude_deg, "one point: longitude east");
  auto* height_option =
      app.add_option("--height-m", height_m, "one point: height above the WGS-84 ellipsoid, m")
          ->capture_default_str();
  auto* date_option = app.add_option("--date", date, "one point: YYYY-MM-DD or decimal year");
  lat_option->needs(lon_option, date_option);
  lon_option->needs(lat_option);
  date_option->needs(lat_option);
  height_option->needs(lat_option);
  if (auto code = cli_app.parse(argc, argv)) return *code;

  auto model = cof_path.empty() ? common::builtin_geomagnetic_model(model_name)
                                : common::load_cof_file(cof_path);
  if (!model.ok()) {
    std::cerr << "mwd-field: " << model.status().message() << "\n";
    return service::kExitUsage;
  }
  if (!latitude_deg) {
    std::ios::sync_with_stdio(false);
    return field::field_csv(std::cin, std::cout, std::cerr, *model);
  }
  const auto decimal_year = common::parse_decimal_year(date);
  if (!decimal_year.ok()) {
    std::cerr << "mwd-field: --date: " << decimal_year.status().message() << "\n";
    return service::kExitUsage;
  }
  const auto field = core::evaluate_geomagnetic_field(
      *model, {*latitude_deg, *longitude_deg, height_m / 1000.0}, *decimal_year);
  if (!field.ok()) {
    std::cerr << "mwd-field: " << field.status().message() << "\n";
    return service::kExitUsage;
  }
  // The same shape as a CSV row: the point, then its field.
  std::vector<std::string> header{"decimal_year", "height_km", "lat_deg", "lon_deg"};
  std::vector<std::string> cells;
  for (double value : {*decimal_year, height_m / 1000.0, *latitude_deg, *longitude_deg}) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10g", value);
    cells.emplace_back(buffer);
  }
  const auto& columns = field::field_output_columns();
  header.insert(header.end(), columns.begin(), columns.end());
  const auto evaluated = field::field_cells(*field);
  cells.insert(cells.end(), evaluated.begin(), evaluated.end());
  std::cout << common::format_csv_row(header) << '\n' << common::format_csv_row(cells) << '\n';
  return service::kExitOk;
}
