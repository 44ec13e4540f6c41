#pragma once
// Writing logged attitudes as CSV (a header row; undefined = an empty cell) or JSON (an array of
// objects; undefined = null), one row at a time so that an export of any size streams.
// Numbers are written with the fewest digits that read back as the same double.

#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/log_store/log_store.hpp"

namespace mwd::log_export {

enum class ExportFormat { kCsv, kJson };

// "csv" or "json"; kInvalidArgument otherwise.
core::Result<ExportFormat> parse_export_format(std::string_view name);

// The export's columns (CSV header, JSON keys), in order.
const std::vector<std::string>& attitude_columns();

class AttitudeWriter {
 public:
  virtual ~AttitudeWriter() = default;
  virtual void write(const log_store::StoredAttitude& row) = 0;
  // Closes the document (the JSON array); call once, after the last row.
  virtual void finish() = 0;
};

// Writes the CSV header (or the JSON array's opening) at once.
std::unique_ptr<AttitudeWriter> make_attitude_writer(ExportFormat format, std::ostream& out);

// The --tools listing: tool_id, count, t_first_ns, t_last_ns, t_first_utc, t_last_utc.
void write_tool_summaries(ExportFormat format, const std::vector<log_store::ToolSummary>& tools,
                          std::ostream& out);

// The --gaps listing: tool_id, first_missing, last_missing, missing, t_before_ns, t_after_ns
// (sample times either side of the gap), t_detected_ns, t_detected_utc.
void write_sequence_gaps(ExportFormat format, const std::vector<log_store::StoredSequenceGap>& gaps,
                         std::ostream& out);

// "gravity", "magnetic", or the number of a kind this build does not know.
std::string toolface_kind_name(std::uint8_t kind);

}  // namespace mwd::log_export
