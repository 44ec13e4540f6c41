#pragma once
// CSV as the tools read and write it: comma separated, fields optionally in double quotes
// with "" for a quote inside, quoted fields may span lines, LF or CRLF line ends.

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::common {

struct CsvRecord {
  std::vector<std::string> fields;
  std::size_t line_number = 0;  // 1-based line where the record starts
  core::Status status;          // kParseError on a malformed record; fields hold what parsed
};

// Reads records one at a time from a stream; never throws, never stops on a bad record.
class CsvReader {
 public:
  explicit CsvReader(std::istream& in) : in_(in) {}
  // The next record, or nullopt at the end of input. Blank lines are skipped.
  std::optional<CsvRecord> next();

 private:
  std::istream& in_;
  std::size_t line_number_ = 0;
};

// Parses one complete record's text (which may hold quoted line breaks).
CsvRecord parse_csv_record(std::string_view text, std::size_t line_number = 1);

// A field quoted only when it needs to be (comma, quote, CR or LF inside).
std::string format_csv_field(std::string_view field);
std::string format_csv_row(const std::vector<std::string>& fields);

// Strict number parsing: the whole field (surrounding spaces allowed) must be a number;
// "nan" and "inf" parse, so that the solver's QC can flag them. Fails with kParseError.
core::Result<double> parse_csv_number(std::string_view field);

}  // namespace mwd::common
