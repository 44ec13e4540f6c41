#include "solve_csv.hpp"

#include <array>
#include <cstdio>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "mwd/common/csv.hpp"

namespace mwd::solve {
namespace {

const std::vector<std::string> kOutputColumns{
    "inc_deg", "azi_mag_deg", "azi_true_deg", "azi_grid_deg", "tf_deg", "tf_kind",
    "gtf_deg", "mtf_deg",     "btotal",       "dip_deg",      "qc"};

std::optional<std::size_t> find_column(const std::vector<std::string>& header,
                                       const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::string format_number(const std::optional<double>& value, int decimals) {
  if (!value) return {};  // undefined is an empty cell, never a zero
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, *value);
  return buffer;
}

// Where the used inputs sit in each row.
struct ColumnMap {
  bool inclinometer = false;
  std::array<std::size_t, 3> gravity{};  // ax_deg, ay_deg (first two) or gx, gy, gz
  std::array<std::size_t, 3> field{};
};

std::optional<ColumnMap> map_columns(const std::vector<std::string>& header, std::ostream& err) {
  ColumnMap map;
  const auto ax = find_column(header, "ax_deg");
  const auto ay = find_column(header, "ay_deg");
  const auto gx = find_column(header, "gx"), gy = find_column(header, "gy"),
             gz = find_column(header, "gz");
  if (ax && ay) {
    map.inclinometer = true;
    map.gravity = {*ax, *ay, 0};
  } else if (gx && gy && gz) {
    map.gravity = {*gx, *gy, *gz};
  } else {
    err << "mwd-solve: the header needs ax_deg,ay_deg (inclinometer) or gx,gy,gz "
           "(accelerometer)\n";
    return std::nullopt;
  }
  const std::array<const char*, 3> field_names{"hx", "hy", "hz"};
  for (int axis = 0; axis < 3; ++axis) {
    const auto column = find_column(header, field_names[axis]);
    if (!column) {
      err << "mwd-solve: the header has no column " << field_names[axis] << "\n";
      return std::nullopt;
    }
    map.field[axis] = *column;
  }
  return map;
}

// Builds the reading of one row, or says what is wrong with it.
core::Result<core::SensorReading> reading_from_row(const std::vector<std::string>& fields,
                                                   const std::vector<std::string>& header,
                                                   const ColumnMap& map,
                                                   const SolveCsvOptions& options) {
  auto number = [&](std::size_t column) -> core::Result<double> {
    if (column >= fields.size()) {
      return core::Status{core::StatusCode::kParseError, header[column] + " is missing"};
    }
    auto value = common::parse_csv_number(fields[column]);
    if (!value.ok()) {
      return core::Status{core::StatusCode::kParseError,
                          header[column] + ": " + value.status().message()};
    }
    return value;
  };
  core::SensorReading reading;
  const int gravity_axes = map.inclinometer ? 2 : 3;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < gravity_axes; ++axis) {
    auto value = number(map.gravity[axis]);
    if (!value.ok()) return value.status();
    gravity[axis] = *value;
  }
  Eigen::Vector3d field;
  for (int axis = 0; axis < 3; ++axis) {
    auto value = number(map.field[axis]);
    if (!value.ok()) return value.status();
    field[axis] = *value;
  }
  if (map.inclinometer) {
    reading.inclinometer =
        options.inclinometer_mounting.to_tool(core::InclinometerAngles{gravity.x(), gravity.y()});
  } else {
    reading.gravity_g = options.inclinometer_mounting.to_tool(gravity);
  }
  if (options.calibration) field = options.calibration->apply(field);
  reading.field_nT = options.magnetometer_mounting.to_tool(field);
  return reading;
}

std::vector<std::string> solution_cells(const core::AttitudeSolution& s) {
  const bool has_toolface = s.toolface_deg.has_value();
  return {format_number(s.inclination_deg, 4),
          format_number(s.azimuth_magnetic_deg, 4),
          format_number(s.azimuth_true_deg, 4),
          format_number(s.azimuth_grid_deg, 4),
          format_number(s.toolface_deg, 4),
          has_toolface ? std::string(core::to_string(s.toolface_kind)) : std::string(),
          format_number(s.gravity_toolface_deg, 4),
          format_number(s.magnetic_toolface_deg, 4),
          format_number(s.total_field_nT, 1),
          format_number(s.dip_deg, 4),
          core::qc_to_string(s.qc)};
}

}  // namespace

int solve_csv(std::istream& in, std::ostream& out, std::ostream& err,
              const SolveCsvOptions& options) {
  if (options.inclinometer_mounting.maps_z_to_z() == false) {
    err << "mwd-solve: the inclinometer mounting must keep z as the tool axis\n";
    return 2;
  }
  common::CsvReader reader(in);
  const std::optional<common::CsvRecord> header_record = reader.next();
  if (!header_record) {
    err << "mwd-solve: no input (a CSV header is expected on stdin)\n";
    return 2;
  }
  if (!header_record->status.ok()) {
    err << "mwd-solve: line " << header_record->line_number
        << ": bad header: " << header_record->status.message() << "\n";
    return 2;
  }
  const std::vector<std::string>& header = header_record->fields;
  const std::optional<ColumnMap> map = map_columns(header, err);
  if (!map) return 2;

  std::vector<std::string> out_header = header;
  out_header.insert(out_header.end(), kOutputColumns.begin(), kOutputColumns.end());
  const bool with_model = options.reference.has_model();
  if (with_model) out_header.emplace_back("ref_source");
  out << common::format_csv_row(out_header) << '\n';
  // One date for every row: the model is evaluated once.
  const common::DayReference day = options.reference.at_year(options.reference_year);
  const core::SolverConfig solver =
      with_model ? common::with_reference(options.solver, day) : options.solver;

  std::size_t bad_rows = 0;
  while (std::optional<common::CsvRecord> record = reader.next()) {
    // Input cells pass through unchanged, padded or cut to the header's width.
    std::vector<std::string> cells = record->fields;
    cells.resize(header.size());
    std::string problem;
    if (!record->status.ok()) {
      problem = record->status.message();
    } else if (record->fields.size() != header.size()) {
      problem = "has " + std::to_string(record->fields.size()) + " fields, the header has " +
                std::to_string(header.size());
    }
    std::vector<std::string> solved;
    if (problem.empty()) {
      const auto reading = reading_from_row(record->fields, header, *map, options);
      if (reading.ok()) {
        core::AttitudeSolution solution = core::solve_attitude(*reading, solver);
        common::apply_site_reference(solution, day);
        solved = solution_cells(solution);
      } else {
        problem = reading.status().message();
      }
    }
    if (!problem.empty()) {
      ++bad_rows;
      err << "mwd-solve: line " << record->line_number << ": " << problem << "\n";
      solved.assign(kOutputColumns.size(), std::string());
      solved.back() = "malformed_row: " + problem;
    }
    cells.insert(cells.end(), solved.begin(), solved.end());
    if (with_model) cells.push_back(problem.empty() ? day.source : std::string());
    out << common::format_csv_row(cells) << '\n';
  }
  if (bad_rows > 0) err << "mwd-solve: " << bad_rows << " malformed row(s)\n";
  return 0;
}

}  // namespace mwd::solve
