#pragma once
// One run of mwd-calibrate, from a validated config to an exit status: read or collect the
// samples, run the procedure, report, save the file, publish. main() picks the bus backend and
// the terminal; tests hand in an in-process bus, a CSV and scripted answers.
//
// Nothing here throws; every failure is a message on `err` and an exit status (see
// calibrate_config.hpp): 2 for bad input, 3 for a refused fit (the core's reason), 1 when the
// file cannot be saved or the calibration not published, 130 when interrupted.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include <spdlog/logger.h>

#include "calibrate_config.hpp"
#include "mwd/transport/message_bus.hpp"
#include "sample_sources.hpp"

namespace mwd::calibrate {

struct RunContext {
  RunContext(std::ostream& out_stream, std::ostream& err_stream,
             std::shared_ptr<spdlog::logger> run_logger)
      : out(out_stream), err(err_stream), logger(std::move(run_logger)) {}

  std::ostream& out;  // the report (text, or JSON with --json)
  std::ostream& err;  // prompts, progress and errors
  std::shared_ptr<spdlog::logger> logger;
  SampleSource* live_source = nullptr;   // the bus's samples, when there is no --csv
  transport::MessageBus* bus = nullptr;  // for --publish
  std::string bus_description = "the bus";
  LineInput* operator_input = nullptr;  // stdin
  bool operator_is_terminal = false;    // then Enter also stops an ellipsoid collection
  bool progress_in_place = false;       // stderr is a terminal
  std::function<bool()> stop_requested = [] { return false; };
  // Waits up to `timeout`, or until a stop when nullopt; true when a stop was requested.
  std::function<bool(std::optional<std::chrono::milliseconds>)> wait_for_stop =
      [](std::optional<std::chrono::milliseconds>) { return false; };
  std::function<std::int64_t()> now_ns;  // wall clock for t_created_ns; default: system clock
};

int run_calibration(const CalibrateConfig& config, RunContext& context);

// The ratio of the gain's field to the reference beyond which the report warns, and the
// residual share of the field beyond which it warns of noise or a disturbance.
inline constexpr double kGainFieldWarnFraction = 0.05;
inline constexpr double kResidualWarnFraction = 0.01;

}  // namespace mwd::calibrate
