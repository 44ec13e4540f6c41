#include "msa_command.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

#include "mwd/common/csv.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/service/exit_codes.hpp"
#include "survey_table.hpp"

namespace mwd::survey {
namespace {

const std::vector<std::string> kAppended{"azi_raw_deg", "azi_msa_deg", "total_field_msa_nt",
                                         "dip_msa_deg", "status"};

std::optional<std::size_t> column_of(const std::vector<std::string>& header,
                                     const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header.begin());
}

struct Row {
  std::vector<std::string> fields;
  std::optional<core::MsaStation> station;
  std::string problem;
};

}  // namespace

int run_msa(const MsaRequest& request, std::istream& in, std::ostream& out, std::ostream& err) {
  common::CsvReader reader(in);
  const auto header = reader.next();
  if (!header || !header->status.ok()) {
    err << "mwd-survey: no CSV header on the input\n";
    return 2;
  }
  for (const auto& name : kAppended) {
    if (column_of(header->fields, name)) {
      err << "mwd-survey: the input already has a column " << name << ", which msa adds\n";
      return 2;
    }
  }
  const std::vector<std::string> vector_form{"gx", "gy", "gz", "hx", "hy", "hz"};
  const std::vector<std::string> attitude_form{"inc", "azi", "toolface", "total_field_nt", "dip"};
  auto columns_of = [&](const std::vector<std::string>& names) {
    std::vector<std::size_t> columns;
    for (const auto& name : names) {
      if (auto c = column_of(header->fields, name)) columns.push_back(*c);
    }
    return columns.size() == names.size() ? columns : std::vector<std::size_t>{};
  };
  const std::vector<std::size_t> vectors = columns_of(vector_form);
  std::vector<std::size_t> attitudes = columns_of(attitude_form);
  if (attitudes.empty()) {  // the log store's listing names the toolface by its kind
    attitudes = columns_of({"inc", "azi", "gravity_toolface_deg", "total_field_nt", "dip"});
  }
  if (vectors.empty() && attitudes.empty()) {
    err << "mwd-survey: msa needs the columns gx,gy,gz,hx,hy,hz or "
           "inc,azi,toolface (or gravity_toolface_deg),total_field_nt,dip\n";
    return 2;
  }
  const bool true_north = request.azimuth_north == core::survey::NorthKind::kTrue;
  const double to_output_north = true_north ? request.declination_deg : 0.0;

  std::vector<Row> rows;
  while (auto record = reader.next()) {
    Row row;
    row.fields = record->fields;
    row.fields.resize(header->fields.size());
    if (!record->status.ok()) {
      row.problem = record->status.message();
      rows.push_back(std::move(row));
      continue;
    }
    const std::vector<std::size_t>& used = vectors.empty() ? attitudes : vectors;
    std::vector<double> values;
    for (std::size_t c : used) {
      auto value = common::parse_csv_number(row.fields[c]);
      if (!value.ok() || !std::isfinite(*value)) {
        row.problem = header->fields[c] + ": not a finite number";
        break;
      }
      values.push_back(*value);
    }
    if (row.problem.empty()) {
      core::MsaStation station;
      if (!vectors.empty()) {
        station.gravity = Eigen::Vector3d(values[0], values[1], values[2]);
        station.field_nT = Eigen::Vector3d(values[3], values[4], values[5]);
      } else if (values[0] < 0.0 || values[0] > 180.0 || values[3] <= 0.0 ||
                 std::abs(values[4]) >= 90.0) {
        row.problem = "inc outside [0, 180], total field not positive or dip outside (-90, 90)";
      } else {
        const core::TrueAttitude attitude{values[0], values[1] - to_output_north, values[2]};
        const auto vectors_of = core::forward_model(attitude, {values[3], values[4], 1.0});
        station.gravity = vectors_of.gravity_g;
        station.field_nT = vectors_of.field_nT;
      }
      if (row.problem.empty()) {
        if (station.gravity.norm() == 0.0 || station.field_nT.norm() == 0.0) {
          row.problem = "zero gravity or field";
        } else {
          row.station = station;
        }
      }
    }
    if (!row.problem.empty()) {
      err << "mwd-survey: line " << record->line_number << ": " << row.problem << "\n";
    }
    rows.push_back(std::move(row));
  }

  std::vector<core::MsaStation> stations;
  for (const auto& row : rows) {
    if (row.station) stations.push_back(*row.station);
  }
  auto result = core::multi_station_analysis(stations, request.reference, request.options);
  if (!result.ok()) {
    err << "mwd-survey: msa refused: " << result.status().message() << "\n";
    return result.status().code() == core::StatusCode::kInsufficientData ? service::kExitFailure
                                                                         : service::kExitUsage;
  }
  err << "mwd-survey: msa over " << stations.size() << " stations:";
  const core::MsaCorrection& c = result->correction;
  const core::MsaCorrection& s = result->sigma;
  const double values[4] = {c.axial_bias_nT, c.axial_scale, c.x_bias_nT, c.y_bias_nT};
  const double sigmas[4] = {s.axial_bias_nT, s.axial_scale, s.x_bias_nT, s.y_bias_nT};
  const char* names[4] = {"axial_bias_nT", "axial_scale", "x_bias_nT", "y_bias_nT"};
  for (int i = 0; i < 4; ++i) {
    if (std::find(result->parameters.begin(), result->parameters.end(), names[i]) !=
        result->parameters.end()) {
      err << " " << names[i] << " " << values[i] << " +- " << sigmas[i] << ";";
    }
  }
  err << " max correlation " << result->max_correlation << ", condition number "
      << result->condition_number << ", residual rms " << result->residual_rms_nT << " nT\n";

  std::vector<std::string> out_header = header->fields;
  out_header.insert(out_header.end(), kAppended.begin(), kAppended.end());
  out << common::format_csv_row(out_header) << "\n";
  auto azimuth = [&](const Eigen::Vector3d& gravity, const Eigen::Vector3d& field) {
    core::SensorReading reading;
    reading.gravity_g = gravity.normalized();
    reading.field_nT = field;
    return core::solve_attitude(reading, core::SolverConfig{});
  };
  auto angle_text = [&](const std::optional<double>& azi) {
    if (!azi) return std::string();
    return format_fixed(std::fmod(*azi + to_output_north + 720.0, 360.0));
  };
  for (auto& row : rows) {
    std::vector<std::string> line = row.fields;
    if (row.station) {
      const auto raw = azimuth(row.station->gravity, row.station->field_nT);
      const auto fixed =
          azimuth(row.station->gravity, core::msa_corrected_field(row.station->field_nT, c));
      line.push_back(angle_text(raw.azimuth_magnetic_deg));
      line.push_back(angle_text(fixed.azimuth_magnetic_deg));
      line.push_back(fixed.total_field_nT ? format_fixed(*fixed.total_field_nT) : "");
      line.push_back(fixed.dip_deg ? format_fixed(*fixed.dip_deg) : "");
      line.push_back(raw.azimuth_magnetic_deg && fixed.azimuth_magnetic_deg
                         ? "ok"
                         : "ok: azimuth undefined (vertical)");
    } else {
      line.resize(line.size() + 4);
      line.push_back("skipped: " + row.problem);
    }
    out << common::format_csv_row(line) << "\n";
  }
  out.flush();
  return out ? 0 : 1;
}

}  // namespace mwd::survey
