// libFuzzer target for the CSV reader, record parser and number parser. The input is a CSV
// file. Invariants: nothing throws or crashes; line numbers rise; whatever fields a record
// yields (even a malformed one) format back to text that parses, cleanly, to the same fields,
// by parse_csv_record and by CsvReader; a number that parses agrees with strtod in the "C"
// locale.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/common/csv.hpp"

namespace {

using mwd::common::CsvReader;
using mwd::common::CsvRecord;

#define FUZZ_CHECK(condition)                                                                  \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)

void check_round_trip(const std::vector<std::string>& fields) {
  FUZZ_CHECK(!fields.empty());
  const std::string row = mwd::common::format_csv_row(fields);
  const CsvRecord again = mwd::common::parse_csv_record(row, 1);
  FUZZ_CHECK(again.status.ok());
  FUZZ_CHECK(again.fields == fields);
}

void check_number(const std::string& field) {
  const mwd::core::Result<double> number = mwd::common::parse_csv_number(field);
  if (!number.ok()) {
    FUZZ_CHECK(number.status().code() == mwd::core::StatusCode::kParseError);
    return;
  }
  // strtod accepts all that from_chars does, plus a leading '+'; the process is in the "C"
  // locale.
  std::string_view text = field;
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  const std::string trimmed(text);
  char* end = nullptr;
  const double expected = std::strtod(trimmed.c_str(), &end);
  FUZZ_CHECK(end == trimmed.c_str() + trimmed.size());
  FUZZ_CHECK(std::isnan(*number) ? std::isnan(expected) : *number == expected);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);

  // The reader over the whole input.
  std::istringstream in(input);
  CsvReader reader(in);
  std::vector<std::vector<std::string>> rows;
  std::size_t last_line = 0;
  std::size_t records = 0;
  while (std::optional<CsvRecord> record = reader.next()) {
    FUZZ_CHECK(++records <= size);  // each record takes at least one character
    FUZZ_CHECK(record->line_number > last_line);
    last_line = record->line_number;
    FUZZ_CHECK(record->status.ok() || record->status.code() == mwd::core::StatusCode::kParseError);
    FUZZ_CHECK(!record->fields.empty());
    check_round_trip(record->fields);
    for (const std::string& field : record->fields) check_number(field);
    // One empty field formats as a blank line, which the reader skips.
    if (!(record->fields.size() == 1 && record->fields[0].empty())) rows.push_back(record->fields);
  }

  // What the reader returned, written out and read again, comes back whole.
  std::string text;
  for (const std::vector<std::string>& row : rows) text += mwd::common::format_csv_row(row) + "\n";
  std::istringstream again(text);
  CsvReader second(again);
  for (const std::vector<std::string>& row : rows) {
    const std::optional<CsvRecord> record = second.next();
    FUZZ_CHECK(record.has_value());
    FUZZ_CHECK(record->status.ok());
    FUZZ_CHECK(record->fields == row);
  }
  FUZZ_CHECK(!second.next().has_value());

  // The input as one record.
  const CsvRecord whole = mwd::common::parse_csv_record(input, 1);
  FUZZ_CHECK(whole.line_number == 1);
  check_round_trip(whole.fields);

  // The input as one number.
  check_number(input);
  return 0;
}
