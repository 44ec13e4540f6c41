#include "uncertainty_command.hpp"

#include <iostream>

#include "mwd/common/csv.hpp"
#include "survey_table.hpp"

namespace mwd::survey {
namespace {

namespace cs = core::survey;

constexpr double kMetresPerFoot = 0.3048;

}  // namespace

const std::vector<std::string>& uncertainty_columns() {
  static const std::vector<std::string> columns{
      "nn",        "ee", "vv", "ne", "nv", "ev", "semi_major_m", "semi_minor_m", "major_azi_deg",
      "vertical_m"};
  return columns;
}

int run_uncertainty(const UncertaintyRequest& request, std::istream& in, std::ostream& out,
                    std::ostream& err) {
  cs::TrajectoryOptions options = request.options;
  options.north.output_north = cs::NorthKind::kTrue;
  options.tie_on.reset();
  std::vector<std::string> reserved = uncertainty_columns();
  reserved.push_back("status");
  std::vector<std::string> header;
  std::vector<SurveyRow> rows;
  const auto counts = read_survey(
      in, err, options, reserved, [&](const std::vector<std::string>& h) { header = h; },
      [&](const SurveyRow& row) { rows.push_back(row); });
  if (!counts) return 2;

  const double to_metres = options.units == cs::LengthUnit::kFeet ? kMetresPerFoot : 1.0;
  std::vector<cs::UncertaintyStation> stations;
  std::vector<std::size_t> station_row;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].point) continue;
    const auto& p = *rows[i].point;
    stations.push_back({p.md * to_metres, p.inc_deg, p.azi_deg});
    station_row.push_back(i);
  }
  std::vector<std::string> out_header = header;
  out_header.insert(out_header.end(), reserved.begin(), reserved.end());
  out << common::format_csv_row(out_header) << "\n";
  std::vector<std::vector<std::string>> cells(rows.size());
  if (!stations.empty()) {
    const auto result = cs::survey_uncertainty(stations, request.field, request.model);
    if (!result.ok()) {
      err << "mwd-survey: " << result.status().message() << "\n";
      return 2;
    }
    for (std::size_t k = 0; k < stations.size(); ++k) {
      const Eigen::Matrix3d& c = result->total[k];
      const cs::ErrorEllipse e = cs::error_ellipse(c, request.sigma);
      for (double v : {c(0, 0), c(1, 1), c(2, 2), c(0, 1), c(0, 2), c(1, 2), e.semi_major_m,
                       e.semi_minor_m, e.major_azimuth_deg, e.vertical_m}) {
        cells[station_row[k]].push_back(format_fixed(v));
      }
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> line = rows[i].fields;
    if (rows[i].point) {
      line.insert(line.end(), cells[i].begin(), cells[i].end());
      line.push_back("ok");
    } else {
      line.resize(line.size() + uncertainty_columns().size());
      line.push_back("skipped: " + rows[i].problem);
    }
    out << common::format_csv_row(line) << "\n";
  }
  out.flush();
  return out ? 0 : 1;
}

}  // namespace mwd::survey
