#include "log_store_commands.hpp"

#include <cmath>
#include <sstream>

#include "mwd/common/csv.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/messages/messages.hpp"
#include "survey_table.hpp"

namespace mwd::survey {
namespace {

core::Result<std::unique_ptr<log_store::LogStore>> open_store(const std::string& path,
                                                              bool read_only) {
  log_store::LogStoreConfig config;
  config.path = path;
  config.read_only = read_only;
  return log_store::LogStore::open(config);
}

std::string number(double value) {
  return std::isfinite(value) ? format_fixed(value) : "";
}

// Grid, else true, else magnetic: the most corrected azimuth the solver gave.
std::pair<double, const char*> corrected_azimuth(const messages::AttitudeMsg& a) {
  if (std::isfinite(a.azimuth_grid_deg)) return {a.azimuth_grid_deg, "grid"};
  if (std::isfinite(a.azimuth_true_deg)) return {a.azimuth_true_deg, "true"};
  return {a.azimuth_magnetic_deg, "magnetic"};
}

int report(std::ostream& err, const core::Status& status) {
  err << "mwd-survey: " << status.message() << "\n";
  return status.code() == core::StatusCode::kInvalidArgument ? 2 : 1;
}

}  // namespace

void add_log_store_commands(CLI::App& app, LogStoreFlags& flags) {
  auto* stations = app.add_subcommand(
      "stations",
      "CSV of a tool's survey stations in the log store: id,md,inc,azi,... (pipe it into "
      "`trajectory`); without --all only those with a depth and not excluded");
  stations->add_option("--log-store", flags.log_store, "the gateway's SQLite file")->required();
  stations->add_option("--tool", flags.tool, "tool id")->capture_default_str();
  stations->add_flag("--all", flags.all, "also excluded stations and those without a depth");

  for (const char* name : {"exclude", "include"}) {
    auto* edit = app.add_subcommand(
        name, std::string(name) == "exclude"
                  ? "mark a bad survey excluded (it stays in the store, with the reason)"
                  : "take an excluded survey back (the reason is kept)");
    edit->add_option("--log-store", flags.log_store, "the gateway's SQLite file")->required();
    edit->add_option("--station", flags.station, "station id (the id column of `stations`)")
        ->required();
    edit->add_option("--reason", flags.reason, "why (kept with the edit)")->required();
  }
  auto* depth = app.add_subcommand("set-depth", "enter a station's measured depth by hand");
  depth->add_option("--log-store", flags.log_store, "the gateway's SQLite file")->required();
  depth->add_option("--station", flags.station, "station id")->required();
  depth->add_option("--md", flags.md, "measured depth of the survey sensor, m")->required();
  depth->add_option("--reason", flags.reason, "why (kept with the edit)")->required();

  auto* edits = app.add_subcommand("edits", "the edit trail of the survey stations, as CSV");
  edits->add_option("--log-store", flags.log_store, "the gateway's SQLite file")->required();
  edits->add_option("--station", flags.station, "only this station");
}

core::Result<std::string> stations_csv(const std::string& path, const std::string& tool, bool all,
                                       std::string& azimuth_north) {
  auto store = open_store(path, true);
  if (!store.ok()) return store.status();
  log_store::LogStore::Query query;
  query.tool_id = tool;
  auto rows = store.value()->query_survey_stations(query);
  if (!rows.ok()) return rows.status();
  std::ostringstream csv;
  csv << common::format_csv_row({"id", "tool", "t_last_ns", "md", "inc", "azi", "azi_north",
                                 "gravity_toolface_deg", "magnetic_toolface_deg", "depth_source",
                                 "excluded", "exclude_reason", "total_field_nt", "dip"})
      << "\n";
  azimuth_north.clear();
  for (const auto& row : rows.value()) {
    const auto& s = row.station;
    if (!all && (row.excluded || !std::isfinite(s.measured_depth_m))) continue;
    const auto [azimuth, north] = corrected_azimuth(s.attitude);
    if (azimuth_north.empty()) azimuth_north = north;
    csv << common::format_csv_row({std::to_string(row.row_id), s.tool_id,
                                   std::to_string(s.t_last_ns), number(s.measured_depth_m),
                                   number(s.attitude.inclination_deg), number(azimuth), north,
                                   number(s.attitude.gravity_toolface_deg),
                                   number(s.attitude.magnetic_toolface_deg), row.depth_source,
                                   row.excluded ? "1" : "0", row.exclude_reason,
                                   number(s.attitude.total_field_nT), number(s.attitude.dip_deg)})
        << "\n";
  }
  if (azimuth_north.empty()) azimuth_north = "true";
  return csv.str();
}

std::optional<int> run_log_store_command(const CLI::App& app, const LogStoreFlags& flags,
                                         std::ostream& out, std::ostream& err) {
  if (app.got_subcommand("stations")) {
    std::string north;
    auto csv = stations_csv(flags.log_store, flags.tool, flags.all, north);
    if (!csv.ok()) return report(err, csv.status());
    out << csv.value();
    return out ? 0 : 1;
  }
  const bool exclude = app.got_subcommand("exclude");
  const bool include = app.got_subcommand("include");
  const bool depth = app.got_subcommand("set-depth");
  if (exclude || include || depth) {
    auto store = open_store(flags.log_store, false);
    if (!store.ok()) return report(err, store.status());
    const core::Status done =
        exclude   ? store.value()->exclude_survey_station(flags.station, flags.reason)
        : include ? store.value()->include_survey_station(flags.station, flags.reason)
                  : store.value()->set_survey_station_depth(flags.station, flags.md, flags.reason);
    if (!done.ok()) return report(err, done);
    out << "station " << flags.station << ": "
        << (exclude   ? "excluded"
            : include ? "included"
                      : "depth set")
        << "\n";
    return 0;
  }
  if (app.got_subcommand("edits")) {
    auto store = open_store(flags.log_store, true);
    if (!store.ok()) return report(err, store.status());
    auto edits = store.value()->survey_station_edits(flags.station);
    if (!edits.ok()) return report(err, edits.status());
    out << common::format_csv_row(
               {"station", "t_edited_ns", "what", "old_value", "new_value", "reason"})
        << "\n";
    for (const auto& e : edits.value()) {
      out << common::format_csv_row({std::to_string(e.station_id), std::to_string(e.t_edited_ns),
                                     e.what, e.old_value, e.new_value, e.reason})
          << "\n";
    }
    return 0;
  }
  return std::nullopt;
}

}  // namespace mwd::survey
