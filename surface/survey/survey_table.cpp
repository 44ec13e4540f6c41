#include "survey_table.hpp"

#include <cstdio>
#include <istream>
#include <ostream>

#include "mwd/common/csv.hpp"

namespace mwd::survey {
namespace {

using core::survey::NorthKind;
using core::survey::TrajectoryOptions;

std::optional<std::size_t> find_column(const std::vector<std::string>& header,
                                       const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

bool converts_azimuth(const TrajectoryOptions& options) {
  return options.north.station_north != options.north.output_north;
}

}  // namespace

std::string format_fixed(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  std::string text = buffer;
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

std::vector<std::string> trajectory_columns(const TrajectoryOptions& options, bool with_closure) {
  std::vector<std::string> columns{"tvd", "north", "east", "dogleg_deg", "dls", "vs"};
  if (converts_azimuth(options)) {
    columns.push_back(std::string("azi_") + core::survey::to_string(options.north.output_north) +
                      "_deg");
  }
  if (with_closure) {
    columns.push_back("closure_distance");
    columns.push_back("closure_azi_deg");
  }
  return columns;
}

std::optional<SurveyCounts> read_survey(std::istream& in, std::ostream& err,
                                        const TrajectoryOptions& options,
                                        const std::vector<std::string>& reserved,
                                        const HeaderSink& on_header, const RowSink& on_row) {
  common::CsvReader reader(in);
  const std::optional<common::CsvRecord> header_record = reader.next();
  if (!header_record) {
    err << "mwd-survey: no input (a CSV header with md,inc,azi is expected on stdin)\n";
    return std::nullopt;
  }
  if (!header_record->status.ok()) {
    err << "mwd-survey: line " << header_record->line_number
        << ": bad header: " << header_record->status.message() << "\n";
    return std::nullopt;
  }
  const std::vector<std::string>& header = header_record->fields;
  std::size_t columns[3] = {};
  const char* names[3] = {"md", "inc", "azi"};
  for (int i = 0; i < 3; ++i) {
    const auto column = find_column(header, names[i]);
    if (!column) {
      err << "mwd-survey: the header has no column " << names[i]
          << " (md, inc and azi are needed)\n";
      return std::nullopt;
    }
    columns[i] = *column;
  }
  for (const std::string& name : reserved) {
    if (find_column(header, name)) {
      err << "mwd-survey: the input already has a column " << name
          << ", which the output adds; rename it\n";
      return std::nullopt;
    }
  }

  auto builder = core::survey::TrajectoryBuilder::create(options);
  if (!builder.ok()) {
    err << "mwd-survey: " << builder.status().message() << "\n";
    return std::nullopt;
  }
  on_header(header);
  SurveyCounts counts;
  std::optional<double> first_md;
  while (std::optional<common::CsvRecord> record = reader.next()) {
    SurveyRow row;
    row.line_number = record->line_number;
    row.fields = record->fields;
    row.fields.resize(header.size());
    if (!record->status.ok()) {
      row.problem = record->status.message();
    } else if (record->fields.size() != header.size()) {
      row.problem = "has " + std::to_string(record->fields.size()) + " fields, the header has " +
                    std::to_string(header.size());
    }
    core::survey::Station station;
    double* targets[3] = {&station.md, &station.inc_deg, &station.azi_deg};
    for (int i = 0; i < 3 && row.problem.empty(); ++i) {
      const auto value = common::parse_csv_number(record->fields[columns[i]]);
      if (value.ok()) {
        *targets[i] = *value;
      } else {
        row.problem = std::string(names[i]) + ": " + value.status().message();
      }
    }
    if (row.problem.empty()) {
      auto point = builder.value().add(station);
      if (point.ok()) {
        row.point = *point;
      } else {
        row.problem = point.status().message();
      }
    }
    if (!row.problem.empty()) {
      ++counts.skipped;
      err << "mwd-survey: line " << row.line_number << ": " << row.problem << "; station skipped\n";
    }
    ++counts.rows;
    if (!first_md && row.point) first_md = row.point->md;
    on_row(row);
  }
  if (counts.skipped > 0) {
    err << "mwd-survey: " << counts.skipped << " of " << counts.rows << " station(s) skipped\n";
  }
  if (!options.tie_on && first_md && *first_md != 0.0) {
    err << "mwd-survey: no tie-on: positions are relative to the first station (md " << *first_md
        << ")\n";
  }
  return counts;
}

std::vector<std::string> trajectory_header(const std::vector<std::string>& input_header,
                                           const TrajectoryOptions& options, bool with_closure) {
  const std::vector<std::string> added = trajectory_columns(options, with_closure);
  std::vector<std::string> header = input_header;
  header.insert(header.end(), added.begin(), added.end());
  header.push_back("status");
  return header;
}

std::vector<std::string> trajectory_cells(const SurveyRow& row, const TrajectoryOptions& options,
                                          bool with_closure) {
  std::vector<std::string> cells = row.fields;
  if (!row.point) {
    cells.resize(cells.size() + trajectory_columns(options, with_closure).size());
    cells.push_back("skipped: " + row.problem);
    return cells;
  }
  const core::survey::TrajectoryPoint& p = *row.point;
  for (double value : {p.tvd, p.north, p.east, p.dogleg_deg, p.dls, p.vs}) {
    cells.push_back(format_fixed(value));
  }
  if (converts_azimuth(options)) cells.push_back(format_fixed(p.azi_deg));
  if (with_closure) {
    cells.push_back(format_fixed(p.closure_distance));
    // no direction at the origin: an empty cell, never a made-up 0
    cells.push_back(p.closure_azimuth_deg ? format_fixed(*p.closure_azimuth_deg) : "");
  }
  cells.push_back("ok");
  return cells;
}

}  // namespace mwd::survey
