#include "mwd/common/csv_rows.hpp"

#include <istream>
#include <ostream>

#include "mwd/common/csv.hpp"

namespace mwd::common {

int filter_csv_rows(std::istream& in, std::ostream& out, std::ostream& err, const CsvRowsSpec& spec,
                    const CsvHeaderCheck& check_header, const CsvRowEvaluation& evaluate) {
  CsvReader reader(in);
  const std::optional<CsvRecord> header_record = reader.next();
  if (!header_record) {
    err << spec.tool << ": no input (a CSV header is expected on stdin)\n";
    return 2;
  }
  if (!header_record->status.ok()) {
    err << spec.tool << ": line " << header_record->line_number
        << ": bad header: " << header_record->status.message() << "\n";
    return 2;
  }
  const std::vector<std::string>& header = header_record->fields;
  if (!check_header(header)) return 2;

  std::vector<std::string> out_header = header;
  out_header.insert(out_header.end(), spec.output_columns.begin(), spec.output_columns.end());
  out << format_csv_row(out_header) << '\n';

  std::size_t bad_rows = 0;
  while (std::optional<CsvRecord> record = reader.next()) {
    // Input cells pass through unchanged, padded or cut to the header's width.
    std::vector<std::string> cells = record->fields;
    cells.resize(header.size());
    std::string problem;
    std::vector<std::string> appended;
    if (!record->status.ok()) {
      problem = record->status.message();
    } else if (record->fields.size() != header.size()) {
      problem = "has " + std::to_string(record->fields.size()) + " fields, the header has " +
                std::to_string(header.size());
    } else if (auto evaluated = evaluate(record->fields); evaluated.ok()) {
      appended = std::move(evaluated).value();
    } else {
      problem = evaluated.status().message();
    }
    if (!problem.empty()) {
      ++bad_rows;
      err << spec.tool << ": line " << record->line_number << ": " << problem << "\n";
      appended.assign(spec.output_columns.size(), std::string());
      appended.back() = spec.bad_row_prefix + problem;
    }
    cells.insert(cells.end(), appended.begin(), appended.end());
    out << format_csv_row(cells) << '\n';
  }
  if (bad_rows > 0) err << spec.tool << ": " << bad_rows << " " << spec.bad_rows_noun << "\n";
  return 0;
}

std::optional<std::size_t> find_csv_column(const std::vector<std::string>& header,
                                           const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

}  // namespace mwd::common
