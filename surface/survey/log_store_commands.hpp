#pragma once
// mwd-survey's commands on the rig's log store (the gateway's SQLite file): list a tool's survey
// stations as CSV (the input `trajectory` reads), exclude or include a bad survey with a reason,
// enter a station's depth by hand, and show the edit trail. Stations are never deleted.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::survey {

struct LogStoreFlags {
  std::string log_store;
  std::string tool = "tool-1";
  bool all = false;  // stations: also excluded ones and those without a depth
  std::int64_t station = 0;
  std::string reason;
  double md = 0.0;
};

// Adds stations, exclude, include, set-depth and edits to `app`; returns their parsed one, if
// any, through run_log_store_command().
void add_log_store_commands(CLI::App& app, LogStoreFlags& flags);

// Runs the parsed log-store command, if one was given: its exit status (0 done, 1 the store
// failed, 2 a bad request such as an unknown station); nullopt when none of them was parsed.
std::optional<int> run_log_store_command(const CLI::App& app, const LogStoreFlags& flags,
                                         std::ostream& out, std::ostream& err);

// The tool's stations that have a depth and are not excluded, as the CSV `trajectory` reads
// (md,inc,azi,...; the measured total_field_nt and dip last, for msa); azimuth_north gets the north
// their azimuths are from (grid, else true, else magnetic, as the solver gave them). Fails with the
// store's Status.
core::Result<std::string> stations_csv(const std::string& log_store, const std::string& tool,
                                       bool all, std::string& azimuth_north);

}  // namespace mwd::survey
