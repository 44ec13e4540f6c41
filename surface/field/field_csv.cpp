#include "field_csv.hpp"

#include <array>
#include <cstdio>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "mwd/common/csv.hpp"
#include "mwd/common/csv_rows.hpp"

namespace mwd::field {
namespace {

constexpr std::array<const char*, 4> kInputColumns{"decimal_year", "height_km", "lat_deg",
                                                   "lon_deg"};

std::string format_number(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// The field of one row, or what is wrong with it.
core::Result<core::GeomagneticField> evaluate_row(const std::vector<std::string>& fields,
                                                  const std::array<std::size_t, 4>& columns,
                                                  const core::GeomagneticCoefficients& model) {
  std::array<double, 4> values{};
  for (std::size_t i = 0; i < columns.size(); ++i) {
    auto value = common::parse_csv_number(fields[columns[i]]);
    if (!value.ok()) {
      return core::Status{core::StatusCode::kParseError,
                          std::string(kInputColumns[i]) + ": " + value.status().message()};
    }
    values[i] = *value;
  }
  return core::evaluate_geomagnetic_field(model, {values[2], values[3], values[1]}, values[0]);
}

}  // namespace

const std::vector<std::string>& field_output_columns() {
  static const std::vector<std::string> kColumns{"X_nT",  "Y_nT",  "Z_nT",   "H_nT",  "F_nT",
                                                 "I_deg", "D_deg", "GV_deg", "status"};
  return kColumns;
}

std::vector<std::string> field_cells(const core::GeomagneticField& f) {
  return {format_number(f.north_nT, 2),
          format_number(f.east_nT, 2),
          format_number(f.down_nT, 2),
          format_number(f.horizontal_nT, 2),
          format_number(f.total_nT, 2),
          format_number(f.inclination_deg, 4),
          format_number(f.declination_deg, 4),
          f.grid_variation_deg ? format_number(*f.grid_variation_deg, 4) : std::string(),
          "ok"};
}

int field_csv(std::istream& in, std::ostream& out, std::ostream& err,
              const core::GeomagneticCoefficients& model) {
  std::array<std::size_t, 4> columns{};
  const auto check_header = [&](const std::vector<std::string>& header) {
    for (std::size_t i = 0; i < kInputColumns.size(); ++i) {
      const auto column = common::find_csv_column(header, kInputColumns[i]);
      if (!column) {
        err << "mwd-field: the header has no column " << kInputColumns[i]
            << " (needs decimal_year,height_km,lat_deg,lon_deg)\n";
        return false;
      }
      columns[i] = *column;
    }
    return true;
  };
  const auto evaluate =
      [&](const std::vector<std::string>& fields) -> core::Result<std::vector<std::string>> {
    const auto field = evaluate_row(fields, columns, model);
    if (!field.ok()) return field.status();
    return field_cells(*field);
  };
  return common::filter_csv_rows(in, out, err,
                                 {"mwd-field", field_output_columns(), "bad_row: ", "bad row(s)"},
                                 check_header, evaluate);
}

}  // namespace mwd::field
