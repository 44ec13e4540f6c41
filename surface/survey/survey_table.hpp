#pragma once
// mwd-survey's reading of survey CSV: a header, then one station per row with the columns
// md, inc and azi (deg); every other column passes through. Each station goes through the
// streaming trajectory builder, so a bad row is reported with its line number and skipped while
// the rest continue from the last good station.

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/survey/trajectory.hpp"

namespace mwd::survey {

struct SurveyRow {
  std::size_t line_number = 0;      // where the record starts in the input
  std::vector<std::string> fields;  // the input cells, padded or cut to the header's width
  std::optional<core::survey::TrajectoryPoint> point;  // absent when the row was skipped
  std::string problem;                                 // why it was skipped
};

struct SurveyCounts {
  std::size_t rows = 0;
  std::size_t skipped = 0;
};

using HeaderSink = std::function<void(const std::vector<std::string>& header)>;
using RowSink = std::function<void(const SurveyRow& row)>;

// Reads the input to its end, handing on the header and then each row as soon as it is read
// (so a growing survey piped in comes out row by row). Fails (nullopt, after a message on err)
// when the input is unusable: no header, a malformed header, no md/inc/azi column, a header
// that already has a column the output would add (`reserved`), or options that
// validate_options refuses. Bad rows are reported on err as "mwd-survey: line N: ..." and handed
// on without a point.
std::optional<SurveyCounts> read_survey(std::istream& in, std::ostream& err,
                                        const core::survey::TrajectoryOptions& options,
                                        const std::vector<std::string>& reserved,
                                        const HeaderSink& on_header, const RowSink& on_row);

// The columns `trajectory` appends, in order; the azimuth in the output north is added only when
// it differs from the stations' north, the closure columns only on request.
std::vector<std::string> trajectory_columns(const core::survey::TrajectoryOptions& options,
                                            bool with_closure);

// The output CSV: the input columns, trajectory_columns(), then `status` ("ok" or
// "skipped: <why>"); a skipped row's computed cells are empty.
std::vector<std::string> trajectory_header(const std::vector<std::string>& input_header,
                                           const core::survey::TrajectoryOptions& options,
                                           bool with_closure);
std::vector<std::string> trajectory_cells(const SurveyRow& row,
                                          const core::survey::TrajectoryOptions& options,
                                          bool with_closure);

// "%.6f" without a sign on zero.
std::string format_fixed(double value);

}  // namespace mwd::survey
