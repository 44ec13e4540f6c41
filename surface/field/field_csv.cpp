#include "field_csv.hpp"

#include <array>
#include <cstdio>
#include <istream>
#include <optional>
#include <ostream>
#include <string>

#include "mwd/common/csv.hpp"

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
  common::CsvReader reader(in);
  const std::optional<common::CsvRecord> header_record = reader.next();
  if (!header_record) {
    err << "mwd-field: no input (a CSV header is expected on stdin)\n";
    return 2;
  }
  if (!header_record->status.ok()) {
    err << "mwd-field: line " << header_record->line_number
        << ": bad header: " << header_record->status.message() << "\n";
    return 2;
  }
  const std::vector<std::string>& header = header_record->fields;
  std::array<std::size_t, 4> columns{};
  for (std::size_t i = 0; i < kInputColumns.size(); ++i) {
    std::size_t at = 0;
    while (at < header.size() && header[at] != kInputColumns[i]) ++at;
    if (at == header.size()) {
      err << "mwd-field: the header has no column " << kInputColumns[i]
          << " (needs decimal_year,height_km,lat_deg,lon_deg)\n";
      return 2;
    }
    columns[i] = at;
  }

  std::vector<std::string> out_header = header;
  const auto& output_columns = field_output_columns();
  out_header.insert(out_header.end(), output_columns.begin(), output_columns.end());
  out << common::format_csv_row(out_header) << '\n';

  std::size_t bad_rows = 0;
  while (std::optional<common::CsvRecord> record = reader.next()) {
    // Input cells pass through unchanged, padded or cut to the header's width.
    std::vector<std::string> cells = record->fields;
    cells.resize(header.size());
    std::string problem;
    std::vector<std::string> evaluated;
    if (!record->status.ok()) {
      problem = record->status.message();
    } else if (record->fields.size() != header.size()) {
      problem = "has " + std::to_string(record->fields.size()) + " fields, the header has " +
                std::to_string(header.size());
    } else if (const auto field = evaluate_row(record->fields, columns, model); field.ok()) {
      evaluated = field_cells(*field);
    } else {
      problem = field.status().message();
    }
    if (!problem.empty()) {
      ++bad_rows;
      err << "mwd-field: line " << record->line_number << ": " << problem << "\n";
      evaluated.assign(output_columns.size(), std::string());
      evaluated.back() = "bad_row: " + problem;
    }
    cells.insert(cells.end(), evaluated.begin(), evaluated.end());
    out << common::format_csv_row(cells) << '\n';
  }
  if (bad_rows > 0) err << "mwd-field: " << bad_rows << " bad row(s)\n";
  return 0;
}

}  // namespace mwd::field
