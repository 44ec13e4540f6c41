#include "export.hpp"

#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

#include "iso_time.hpp"
#include "mwd/common/csv.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/messages/messages.hpp"

namespace mwd::log_export {
namespace {

using nlohmann::ordered_json;

std::string format_real(double value) {
  if (std::isnan(value)) return {};  // undefined is an empty cell, never a zero
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

ordered_json json_real(double value) {
  // nlohmann writes non-finite numbers as null; make undefined explicit rather than rely on it.
  return std::isnan(value) ? ordered_json(nullptr) : ordered_json(value);
}

class CsvAttitudeWriter final : public AttitudeWriter {
 public:
  explicit CsvAttitudeWriter(std::ostream& out) : out_(out) {
    out_ << common::format_csv_row(attitude_columns()) << '\n';
  }
  void write(const log_store::StoredAttitude& row) override {
    const messages::AttitudeMsg& a = row.attitude;
    out_ << common::format_csv_row({
                std::to_string(row.row_id),
                a.tool_id,
                std::to_string(a.sequence),
                std::to_string(a.t_sample_ns),
                std::to_string(row.t_logged_ns),
                format_real(a.inclination_deg),
                format_real(a.azimuth_magnetic_deg),
                format_real(a.azimuth_true_deg),
                format_real(a.azimuth_grid_deg),
                format_real(a.toolface_deg),
                toolface_kind_name(a.toolface_kind),
                format_real(a.gravity_toolface_deg),
                format_real(a.magnetic_toolface_deg),
                format_real(a.total_field_nT),
                format_real(a.total_gravity_g),
                format_real(a.dip_deg),
                std::to_string(a.qc),
                core::qc_to_string(a.qc),
                a.model,
                a.reference_source,
            })
         << '\n';
  }
  void finish() override { out_.flush(); }

 private:
  std::ostream& out_;
};

class JsonAttitudeWriter final : public AttitudeWriter {
 public:
  explicit JsonAttitudeWriter(std::ostream& out) : out_(out) { out_ << '['; }
  void write(const log_store::StoredAttitude& row) override {
    const messages::AttitudeMsg& a = row.attitude;
    ordered_json object;
    object["row_id"] = row.row_id;
    object["tool_id"] = a.tool_id;
    object["sequence"] = a.sequence;
    object["t_sample_ns"] = a.t_sample_ns;
    object["t_logged_ns"] = row.t_logged_ns;
    object["inclination_deg"] = json_real(a.inclination_deg);
    object["azimuth_magnetic_deg"] = json_real(a.azimuth_magnetic_deg);
    object["azimuth_true_deg"] = json_real(a.azimuth_true_deg);
    object["azimuth_grid_deg"] = json_real(a.azimuth_grid_deg);
    object["toolface_deg"] = json_real(a.toolface_deg);
    object["toolface_kind"] = toolface_kind_name(a.toolface_kind);
    object["gravity_toolface_deg"] = json_real(a.gravity_toolface_deg);
    object["magnetic_toolface_deg"] = json_real(a.magnetic_toolface_deg);
    object["total_field_nT"] = json_real(a.total_field_nT);
    object["total_gravity_g"] = json_real(a.total_gravity_g);
    object["dip_deg"] = json_real(a.dip_deg);
    object["qc"] = a.qc;
    object["qc_flags"] = core::qc_to_string(a.qc);
    object["model"] = a.model;
    object["reference_source"] = a.reference_source;
    // Text from the file may not be UTF-8: replace bad bytes rather than fail the export.
    out_ << (first_ ? "\n" : ",\n")
         << object.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
    first_ = false;
  }
  void finish() override {
    out_ << (first_ ? "]\n" : "\n]\n");
    out_.flush();
  }

 private:
  std::ostream& out_;
  bool first_ = true;
};

}  // namespace

core::Result<ExportFormat> parse_export_format(std::string_view name) {
  if (name == "csv") return ExportFormat::kCsv;
  if (name == "json") return ExportFormat::kJson;
  return core::Status{core::StatusCode::kInvalidArgument,
                      "unknown format '" + std::string(name) + "' (csv or json)"};
}

const std::vector<std::string>& attitude_columns() {
  static const std::vector<std::string> kColumns{"row_id",
                                                 "tool_id",
                                                 "sequence",
                                                 "t_sample_ns",
                                                 "t_logged_ns",
                                                 "inclination_deg",
                                                 "azimuth_magnetic_deg",
                                                 "azimuth_true_deg",
                                                 "azimuth_grid_deg",
                                                 "toolface_deg",
                                                 "toolface_kind",
                                                 "gravity_toolface_deg",
                                                 "magnetic_toolface_deg",
                                                 "total_field_nT",
                                                 "total_gravity_g",
                                                 "dip_deg",
                                                 "qc",
                                                 "qc_flags",
                                                 "model",
                                                 "reference_source"};
  return kColumns;
}

std::unique_ptr<AttitudeWriter> make_attitude_writer(ExportFormat format, std::ostream& out) {
  if (format == ExportFormat::kJson) return std::make_unique<JsonAttitudeWriter>(out);
  return std::make_unique<CsvAttitudeWriter>(out);
}

void write_tool_summaries(ExportFormat format, const std::vector<log_store::ToolSummary>& tools,
                          std::ostream& out) {
  if (format == ExportFormat::kCsv) {
    out << "tool_id,count,t_first_ns,t_last_ns,t_first_utc,t_last_utc\n";
    for (const log_store::ToolSummary& tool : tools) {
      out << common::format_csv_row({tool.tool_id, std::to_string(tool.count),
                                     std::to_string(tool.t_first_ns),
                                     std::to_string(tool.t_last_ns), format_utc(tool.t_first_ns),
                                     format_utc(tool.t_last_ns)})
          << '\n';
    }
    return;
  }
  ordered_json array = ordered_json::array();
  for (const log_store::ToolSummary& tool : tools) {
    ordered_json object;
    object["tool_id"] = tool.tool_id;
    object["count"] = tool.count;
    object["t_first_ns"] = tool.t_first_ns;
    object["t_last_ns"] = tool.t_last_ns;
    object["t_first_utc"] = format_utc(tool.t_first_ns);
    object["t_last_utc"] = format_utc(tool.t_last_ns);
    array.push_back(std::move(object));
  }
  out << array.dump(2, ' ', false, ordered_json::error_handler_t::replace) << '\n';
}

void write_sequence_gaps(ExportFormat format, const std::vector<log_store::StoredSequenceGap>& gaps,
                         std::ostream& out) {
  if (format == ExportFormat::kCsv) {
    out << "tool_id,first_missing,last_missing,missing,t_before_ns,t_after_ns,t_detected_ns,"
           "t_detected_utc\n";
    for (const log_store::StoredSequenceGap& g : gaps) {
      out << common::format_csv_row(
                 {g.tool_id, std::to_string(g.gap.first), std::to_string(g.gap.last),
                  std::to_string(g.gap.size()), std::to_string(g.gap.t_before_ns),
                  std::to_string(g.gap.t_after_ns), std::to_string(g.gap.t_detected_ns),
                  format_utc(g.gap.t_detected_ns)})
          << '\n';
    }
    return;
  }
  ordered_json array = ordered_json::array();
  for (const log_store::StoredSequenceGap& g : gaps) {
    ordered_json object;
    object["tool_id"] = g.tool_id;
    object["first_missing"] = g.gap.first;
    object["last_missing"] = g.gap.last;
    object["missing"] = g.gap.size();
    object["t_before_ns"] = g.gap.t_before_ns;
    object["t_after_ns"] = g.gap.t_after_ns;
    object["t_detected_ns"] = g.gap.t_detected_ns;
    object["t_detected_utc"] = format_utc(g.gap.t_detected_ns);
    array.push_back(std::move(object));
  }
  out << array.dump(2, ' ', false, ordered_json::error_handler_t::replace) << '\n';
}

std::string toolface_kind_name(std::uint8_t kind) {
  switch (kind) {
    case 0:
      return "gravity";
    case 1:
      return "magnetic";
    default:
      return std::to_string(kind);
  }
}

}  // namespace mwd::log_export
