// mwd-log: queries an attitude log store by tool and time range; exports CSV or JSON.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "export.hpp"
#include "iso_time.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/service_app.hpp"

namespace {

constexpr const char* kDescription =
    R"(Exports logged attitudes from a log store (SQLite) as CSV or JSON.

Rows are ordered by tool, sample time and sequence. Times (--from inclusive, --to exclusive)
are ns since the Unix epoch or ISO-8601 UTC, e.g. 2026-12-14T10:00:00Z or 2026-12-14.
CSV has a header row and an empty cell for an undefined value; JSON is an array of objects
with null for an undefined value. The store is opened read-only and never created.
--gaps lists the sequences missing from the log instead: per tool, each range of sequence
numbers never logged though later ones were, with when it was found (a range filled later
shrinks or goes; a tool whose numbering restarted is not a gap).
Config file keys (flags override): log_level, store, format, busy_timeout_ms.)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::service::kExitFailure, "the store or the output failed while exporting"},
    {mwd::service::kExitUsage, "or a store that is missing or not a log store"},
    {mwd::service::kExitInterrupted, "interrupted before the export was done"}};

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitFailure;
  using service::kExitInterrupted;
  using service::kExitUsage;
  service::ServiceApp service_app{"mwd-log", kDescription, kNotes};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  runtime::ShutdownSignal& shutdown = service_app.shutdown();

  std::string store_positional, store_flag, tool_id, from_text, to_text;
  std::string format_name, output_path;
  std::optional<std::int64_t> limit;
  std::optional<int> busy_timeout_ms;
  bool list_tools = false;
  bool list_gaps = false;

  app.add_option("store", store_positional, "the log store file")->type_name("FILE");
  app.add_option("--store", store_flag, "the log store file (instead of the positional)")
      ->type_name("FILE");
  app.add_option("--tool", tool_id, "only this tool (default: all tools)");
  auto* from =
      app.add_option("--from", from_text, "first sample time (inclusive)")->type_name("TIME");
  auto* to = app.add_option("--to", to_text, "end sample time (exclusive)")->type_name("TIME");
  auto* limit_option = app.add_option("--limit", limit, "at most this many rows")->type_name("N");
  app.add_option("--format", format_name, "csv | json (default csv)");
  app.add_option("--output", output_path, "write here instead of stdout")->type_name("FILE");
  app.add_option("--busy-timeout-ms", busy_timeout_ms,
                 "how long to wait for a writer's lock (default 5000)");
  app.add_flag("--tools", list_tools,
               "list the tools (or only --tool) with row counts and time spans")
      ->excludes(from)
      ->excludes(to)
      ->excludes(limit_option);
  app.add_flag("--gaps", list_gaps,
               "list the sequences missing from the log, as ranges per tool (or only --tool)")
      ->excludes(from)
      ->excludes(to)
      ->excludes(limit_option)
      ->excludes("--tools");
  if (auto code = service_app.parse(argc, argv)) return *code;

  // Config first; flags given on the command line override it.
  std::string store_path;
  std::string config_level = "warn";
  std::string config_format = "csv";
  int config_busy_ms = 5000;
  const std::string& config_path = service_app.config_path();
  if (auto st = service_app.load_config([&](const YAML::Node& node) -> core::Status {
        if (node && !node.IsNull() && !node.IsMap()) {
          return {core::StatusCode::kInvalidArgument, config_path + ": expected a map of settings"};
        }
        for (const core::Status& status :
             {runtime::reject_unknown_keys(
                  node, {"log_level", "store", "format", "busy_timeout_ms"}, config_path),
              runtime::read_optional(node, "log_level", config_level, config_path),
              runtime::read_optional(node, "store", store_path, config_path),
              runtime::read_optional(node, "format", config_format, config_path),
              runtime::read_optional(node, "busy_timeout_ms", config_busy_ms, config_path)}) {
          if (!status.ok()) return status;
        }
        return {};
      });
      !st.ok()) {
    return fail(kExitUsage, st.message());
  }
  if (!store_positional.empty() && !store_flag.empty() && store_positional != store_flag) {
    return fail(kExitUsage,
                "two different stores given: " + store_positional + " and " + store_flag);
  }
  if (!store_positional.empty()) store_path = store_positional;
  if (!store_flag.empty()) store_path = store_flag;
  if (store_path.empty()) return fail(kExitUsage, "no log store given (see --help)");

  auto logger = service_app.make_logger(config_level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto format = log_export::parse_export_format(format_name.empty() ? config_format : format_name);
  if (!format.ok()) return fail(kExitUsage, format.status().message());

  log_store::LogStore::Query query;
  query.tool_id = tool_id;
  if (!from_text.empty()) {
    auto t = log_export::parse_time_ns(from_text);
    if (!t.ok()) return fail(kExitUsage, "--from: " + t.status().message());
    query.t_from_ns = *t;
  }
  if (!to_text.empty()) {
    auto t = log_export::parse_time_ns(to_text);
    if (!t.ok()) return fail(kExitUsage, "--to: " + t.status().message());
    query.t_to_ns = *t;
  }
  if (query.t_from_ns && query.t_to_ns && *query.t_from_ns > *query.t_to_ns) {
    return fail(kExitUsage, "--from (" + from_text + ") is after --to (" + to_text + ")");
  }
  if (limit) {
    if (*limit < 0) return fail(kExitUsage, "--limit must not be negative");
    query.limit = static_cast<std::size_t>(*limit);
  }

  log_store::LogStoreConfig store_config;
  store_config.path = store_path;
  store_config.read_only = true;
  store_config.busy_timeout_ms = busy_timeout_ms.value_or(config_busy_ms);
  auto store = log_store::LogStore::open(store_config);
  if (!store.ok()) return fail(kExitUsage, store.status().message());

  // To a file: write beside it and rename at the end, so a failed export leaves no half file.
  std::ofstream file;
  const std::string partial_path = output_path + ".partial";
  if (!output_path.empty()) {
    file.open(partial_path, std::ios::binary | std::ios::trunc);
    if (!file) return fail(kExitFailure, "cannot write " + partial_path);
  }
  std::ostream& out = output_path.empty() ? std::cout : file;
  auto discard = [&] {
    if (!output_path.empty()) {
      file.close();
      std::remove(partial_path.c_str());
    }
  };

  std::uint64_t rows = 0;
  bool interrupted = false;
  core::Status status;
  if (list_tools) {
    auto tools = store.value()->tool_summaries();
    status = tools.status();
    if (tools.ok()) {
      std::vector<log_store::ToolSummary> listed;
      for (const log_store::ToolSummary& tool : *tools) {
        if (tool_id.empty() || tool.tool_id == tool_id) listed.push_back(tool);
      }
      log_export::write_tool_summaries(*format, listed, out);
    }
  } else if (list_gaps) {
    auto gaps = store.value()->sequence_gaps(tool_id);
    status = gaps.status();
    if (gaps.ok()) log_export::write_sequence_gaps(*format, *gaps, out);
  } else {
    auto writer = log_export::make_attitude_writer(*format, out);
    status = store.value()->for_each(query, [&](const log_store::StoredAttitude& row) {
      writer->write(row);
      ++rows;
      // An export can be long: look for Ctrl-C now and then, and stop on a broken output.
      if (rows % 4096 == 0 && (!out || shutdown.wait_for(std::chrono::milliseconds(0)))) {
        interrupted = static_cast<bool>(out);
        return false;
      }
      return true;
    });
    if (status.ok() && !interrupted && out) writer->finish();
  }
  if (!status.ok()) {
    discard();
    return fail(kExitFailure, status.message());
  }
  if (interrupted) {
    discard();
    return fail(kExitInterrupted, "interrupted after " + std::to_string(rows) + " rows");
  }
  out.flush();
  if (!out) {
    discard();
    return fail(kExitFailure, "writing the output failed" +
                                  (output_path.empty() ? std::string() : " (" + output_path + ")"));
  }
  if (!output_path.empty()) {
    file.close();
    std::error_code ec;
    std::filesystem::rename(partial_path, output_path, ec);
    if (ec) {
      std::remove(partial_path.c_str());
      return fail(kExitFailure, "cannot write " + output_path + ": " + ec.message());
    }
  }
  logger.value()->debug("{}: {} rows exported", store_path, rows);
  return service::kExitOk;
}
