// mwd-calibrate: magnetometer calibration of one tool, from the bus or a CSV file.
#include <unistd.h>

#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calibrate_config.hpp"
#include "calibrate_run.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "sample_sources.hpp"

namespace {

constexpr const char* kDescription = R"(Calibrates a tool's magnetometer (hard and soft iron).

Samples come from the bus (raw samples of --tool) or from a CSV file (--csv: header with
hx,hy,hz raw counts; other columns such as ax_deg,ay_deg are ignored).

--method ellipsoid (default): turn the tool freely through every orientation while --samples
  (default 300) or --seconds of samples are collected; the progress line shows the coverage of
  the 26 orientation sectors and names the sensor directions not yet seen along the Earth's
  field. Enter (on a terminal) stops early. The fit is refused (exit 4, with the reason) when
  there are too few samples or they cover too little of the sphere. The report gives the
  residual RMS (nT), the field, the coverage and the sample count; with --ref-field-nt the
  calibration is scaled to it and the field the sensor gain gives is shown beside it.
--method turntable: the paper's procedure. For each axis X, Y, Z the prompt asks to point it
  to magnetic north, then south, on the level turntable; answer each prompt with Enter (a line
  on stdin, so a pipe works; 'q' aborts). --per-step samples are averaged per step. --yes does
  not wait at the prompts. With --csv and a 'step' column (x_north, x_south, y_north, y_south,
  z_north, z_south) each step's rows are averaged and no prompt is shown; a CSV without it
  stands in for the live stream (each step takes the next --per-step rows). With --ref-field-nt
  and --ref-dip-deg the axes are scaled to the horizontal field; without, they are normalised
  to x at the sensor gain.

--output FILE saves the calibration (written atomically). --publish sends it on the durable
calibration topic. A solver that starts later receives it only while this process is still
running, because the sample lives in the writer: mwd-calibrate stays up for --publish-wait-s
(default 5 s; 0 = until Ctrl-C) and then exits. For a solver that may start at any time,
also save the file with --output and configure it in the solver's `calibrations:` section.

Prompts and progress go to stderr, the report (text, or JSON with --json) to stdout.
Config file keys (flags override): log_level, bus (domain_id, qos_file, participant_profile,
...), calibrate (tool, method, samples, seconds, per_step, ref_field_nt, ref_dip_deg,
counts_per_gauss, min_samples, min_coverage_pct, output, publish_wait_s).)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::calibrate::kExitFailure, "the output file or publishing failed"},
    {mwd::calibrate::kExitRefused, "calibration refused (insufficient or poorly spread data)"},
    {mwd::calibrate::kExitInterrupted, "interrupted before a calibration"}};

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp service_app{"mwd-calibrate", kDescription, kNotes};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  runtime::ShutdownSignal& shutdown = service_app.shutdown();

  std::optional<std::string> tool, method, output;
  // Signed, so that a negative count is an error rather than a huge number.
  std::optional<std::int64_t> samples, per_step, min_samples;
  std::optional<double> seconds, ref_field_nT, ref_dip_deg, counts_per_gauss, min_coverage_pct,
      publish_wait_s;
  calibrate::CalibrateConfig config;
  app.add_option("--tool", tool, "the tool's id (required for the bus and for --publish)");
  app.add_option("--method", method, "ellipsoid (default) | turntable");
  app.add_option("--csv", config.csv_path, "read samples from this CSV instead of the bus")
      ->check(CLI::ExistingFile);
  app.add_option("--samples", samples, "ellipsoid: samples to collect (bus default 300; CSV: all)");
  app.add_option("--seconds", seconds, "ellipsoid on the bus: collect for this long");
  app.add_option("--per-step", per_step, "turntable: samples averaged per step (default 20)");
  app.add_option("--ref-field-nt", ref_field_nT, "the site's total field, nT");
  app.add_option("--ref-dip-deg", ref_dip_deg, "the site's dip, deg (turntable: with the field)");
  app.add_option("--counts-per-gauss", counts_per_gauss,
                 "sensor gain when no reference field (default: the samples' own, or 1300)");
  app.add_option("--min-samples", min_samples, "ellipsoid: refuse below this (default 30)");
  app.add_option("--min-coverage-pct", min_coverage_pct,
                 "ellipsoid: refuse below this share of the 26 sectors (default 50)");
  app.add_flag("--yes", config.yes, "turntable: do not wait for Enter at the prompts");
  app.add_option("--output", output, "save the calibration to this file");
  app.add_flag("--publish", config.publish, "publish it on the durable calibration topic");
  app.add_option("--publish-wait-s", publish_wait_s,
                 "stay up this long after publishing (default 5; 0 = until Ctrl-C)");
  app.add_flag("--json", config.json, "print the report as JSON");
  if (auto code = service_app.parse(argc, argv)) return *code;

  // The file first, then the flags over it.
  transport::FastDdsBusConfig& bus_config = bus_options.config();
  std::string level = "info";
  const std::string& config_path = service_app.config_path();
  if (auto s = service_app.load_config([&](const YAML::Node& root) -> core::Status {
        if (!root.IsMap()) {
          return {core::StatusCode::kInvalidArgument, config_path + ": must be a map"};
        }
        for (core::Status st :
             {runtime::reject_unknown_keys(root, {"log_level", "bus", "calibrate"}, config_path),
              runtime::read_optional(root, "log_level", level, config_path)}) {
          if (!st.ok()) return st;
        }
        if (!root["calibrate"]) return {};
        return calibrate::read_calibrate_config(root["calibrate"], config,
                                                config_path + ": calibrate");
      });
      !s.ok()) {
    return fail(calibrate::kExitUsage, s.message());
  }
  if (tool) config.tool_id = *tool;
  if (method) {
    auto parsed = calibrate::parse_method(*method);
    if (!parsed.ok()) return fail(calibrate::kExitUsage, "--method: " + parsed.status().message());
    config.method = *parsed;
  }
  if (output) config.output_path = *output;
  for (const auto& [flag, value] :
       {std::pair<const char*, const std::optional<std::int64_t>&>{"--samples", samples},
        {"--per-step", per_step},
        {"--min-samples", min_samples}}) {
    if (value && *value < 1) {
      return fail(calibrate::kExitUsage,
                  std::string(flag) + " must be at least 1, got " + std::to_string(*value));
    }
  }
  if (samples) config.samples = static_cast<std::size_t>(*samples);
  if (per_step) config.per_step = static_cast<std::size_t>(*per_step);
  if (min_samples) config.min_samples = static_cast<std::size_t>(*min_samples);
  if (seconds) config.seconds = *seconds;
  if (ref_field_nT) config.ref_field_nT = *ref_field_nT;
  if (ref_dip_deg) config.ref_dip_deg = *ref_dip_deg;
  if (counts_per_gauss) config.counts_per_gauss = *counts_per_gauss;
  if (min_coverage_pct) config.min_coverage_pct = *min_coverage_pct;
  if (publish_wait_s) config.publish_wait_s = *publish_wait_s;
  if (auto s = calibrate::validate_calibrate_config(config); !s.ok()) {
    return fail(calibrate::kExitUsage, s.message());
  }

  auto logger = service_app.make_logger(level);
  if (!logger.ok()) return fail(calibrate::kExitUsage, logger.status().message());

  const bool from_bus = config.csv_path.empty();
  std::unique_ptr<transport::MessageBus> bus;
  std::unique_ptr<calibrate::BusSampleSource> source;
  if (from_bus || config.publish) {
    auto made = transport::make_fastdds_bus(bus_config);
    if (!made.ok()) {
      return fail(service::exit_code_for_open(made.status()), "bus: " + made.status().message());
    }
    bus = std::move(made).value();
  }
  if (from_bus) {
    auto subscribed = calibrate::BusSampleSource::subscribe(*bus, config.tool_id, *logger);
    if (!subscribed.ok()) {
      return fail(calibrate::kExitUnavailable, "bus: " + subscribed.status().message());
    }
    source = std::move(subscribed).value();
    (*logger)->info("waiting for raw samples of tool {} on domain {}", config.tool_id,
                    bus_config.domain_id);
  }

  calibrate::FdLineInput stdin_lines(STDIN_FILENO);
  calibrate::RunContext context{std::cout, std::cerr, *logger};
  context.live_source = source.get();
  context.bus = bus.get();
  context.bus_description = "bus domain " + std::to_string(bus_config.domain_id);
  context.operator_input = &stdin_lines;
  context.operator_is_terminal = isatty(STDIN_FILENO) == 1;
  context.progress_in_place = isatty(STDERR_FILENO) == 1;
  // The signals stay pending until taken: a zero wait takes one without blocking.
  context.stop_requested = [&shutdown] { return shutdown.wait_for(std::chrono::milliseconds(0)); };
  context.wait_for_stop = [&shutdown](std::optional<std::chrono::milliseconds> timeout) {
    if (timeout) return shutdown.wait_for(*timeout);
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    return true;
  };
  const int code = calibrate::run_calibration(config, context);

  if (source) {
    const auto counters = source->counters();
    if (counters.other_tools > 0) {
      std::string ids;
      // The ids came from the bus: escaped, so none can forge a log line.
      for (const auto& id : counters.other_tool_ids) {
        ids += (ids.empty() ? "" : ", ") + runtime::escape_for_log(id);
      }
      (*logger)->info("ignored {} samples of other tools ({})", counters.other_tools, ids);
    }
  }
  return code;
}
