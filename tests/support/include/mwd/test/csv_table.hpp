#pragma once
// A CSV table read by the tests' own parser (RFC 4180: fields in double quotes may hold commas,
// line breaks and "" for a quote; LF or CR LF), independent of the project's CSV reader. The
// first line is the header; blank lines are skipped. An unterminated quote, or a row whose
// width differs from the header's, is a test failure (ADD_FAILURE) naming the line.

#include <cstddef>
#include <string>
#include <vector>

namespace mwd::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // The index of a header name; throws std::out_of_range("no column <name>").
  std::size_t column(const std::string& name) const;
  const std::string& cell(std::size_t row, const std::string& name) const;
  double number(std::size_t row, const std::string& name) const;  // std::stod of the cell
};

CsvTable parse_csv(const std::string& text);
// The file's text parsed; a file that cannot be read is a test failure (and an empty table).
CsvTable load_csv(const std::string& path);
// A file's whole text; a file that cannot be read is a test failure (and an empty text).
std::string read_text_file(const std::string& path);

}  // namespace mwd::test
