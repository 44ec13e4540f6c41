#pragma once
// The tools' CSV filter: a header, then one output row per input row, the input cells passed
// through and the tool's cells appended. A row that cannot be evaluated keeps its cells, gets
// empty cells and the reason in the last appended column, and is reported on `err`; no row is
// ever dropped.

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::common {

struct CsvRowsSpec {
  std::string tool;                         // names the messages, e.g. "mwd-field"
  std::vector<std::string> output_columns;  // appended; the last holds a bad row's reason
  std::string bad_row_prefix;               // before the reason, e.g. "bad_row: "
  std::string bad_rows_noun;                // in the closing count, e.g. "bad row(s)"
};

// Checks the header (a message on err and false when it cannot be used).
using CsvHeaderCheck = std::function<bool(const std::vector<std::string>& header)>;
// The appended cells of a row with as many fields as the header, or why there are none.
using CsvRowEvaluation =
    std::function<core::Result<std::vector<std::string>>(const std::vector<std::string>& fields)>;

// Exit status: 0 when the input was usable (bad rows included), 2 when it was not (no header,
// a bad header, or `check_header` refused it).
int filter_csv_rows(std::istream& in, std::ostream& out, std::ostream& err, const CsvRowsSpec& spec,
                    const CsvHeaderCheck& check_header, const CsvRowEvaluation& evaluate);

// The index of a header's column, if it has it.
std::optional<std::size_t> find_csv_column(const std::vector<std::string>& header,
                                           const std::string& name);

}  // namespace mwd::common
