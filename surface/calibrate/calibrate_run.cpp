#include "calibrate_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "mwd/common/calibration_file.hpp"
#include "mwd/solver/message_conversion.hpp"
#include "procedures.hpp"
#include "report.hpp"

namespace mwd::calibrate {
namespace {

constexpr double kDefaultCountsPerGauss = 1300.0;  // HMC5843 at its default gain

int fail(RunContext& context, int code, const std::string& message) {
  context.err << "mwd-calibrate: " << message << "\n" << std::flush;
  return code;
}

int exit_code_for(const core::Status& status) {
  switch (status.code()) {
    case core::StatusCode::kInsufficientData:
      return kExitRefused;
    case core::StatusCode::kIoError:
      return kExitFailure;
    default:
      return kExitUsage;
  }
}

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", fraction * 100.0);
  return buffer;
}

void print_report(RunContext& context, const CalibrationReport& report, bool json) {
  context.out << (json ? report_json(report) : report_text(report)) << std::flush;
}

int refuse(RunContext& context, const CalibrationReport& report, bool json,
           const core::Status& status) {
  print_report(context, report, json);
  return fail(
      context, exit_code_for(status),
      (status.code() == core::StatusCode::kInsufficientData ? "refused: " : "") + status.message());
}

void add_ellipsoid_warnings(CalibrationReport& report) {
  if (!report.ellipsoid) return;
  const auto& fit = *report.ellipsoid;
  if (report.reference_field_nT && report.field_from_gain_nT) {
    const double off = *report.field_from_gain_nT / *report.reference_field_nT - 1.0;
    if (std::abs(off) > kGainFieldWarnFraction) {
      report.warnings.push_back("the sensor gain gives a field " + percent(off) +
                                " off the reference: check --counts-per-gauss, the reference, "
                                "or for iron near the tool");
    }
  }
  if (fit.field_nT > 0 && fit.residual_rms_nT > kResidualWarnFraction * fit.field_nT) {
    report.warnings.push_back("the residual RMS is " + percent(fit.residual_rms_nT / fit.field_nT) +
                              " of the field: noisy samples, or a field that changed while "
                              "collecting (iron nearby, a moving tool string)");
  }
}

}  // namespace

int run_calibration(const CalibrateConfig& config, RunContext& context) {
  if (auto s = validate_calibrate_config(config); !s.ok()) {
    return fail(context, kExitUsage, s.message());
  }
  CalibrationReport report;
  report.tool_id = config.tool_id;
  report.method = config.method;
  report.reference_field_nT = config.ref_field_nT;

  // The samples: a CSV file read whole, or the live source.
  std::optional<CsvSamples> csv;
  if (!config.csv_path.empty()) {
    auto read = read_sample_csv_file(config.csv_path);
    if (!read.ok()) return fail(context, kExitUsage, read.status().message());
    csv = std::move(read).value();
    for (const auto& why : csv->rejections) {
      context.logger->warn("{}: row rejected: {}", config.csv_path, why);
    }
    if (csv->rows_rejected > csv->rejections.size()) {
      context.logger->warn("{}: {} more rows rejected", config.csv_path,
                           csv->rows_rejected - csv->rejections.size());
    }
    report.samples_rejected = csv->rows_rejected;
    report.source = "csv " + config.csv_path;
  } else {
    if (!context.live_source) return fail(context, kExitUsage, "no sample source");
    report.source = context.bus_description;
  }

  std::unique_ptr<VectorSampleSource> replay;
  auto make_io = [&](SampleSource& source) {
    ProcedureIo made{source, nullptr, context.err};
    made.stop_requested = context.stop_requested;
    made.progress_in_place = context.progress_in_place;
    return made;
  };

  if (config.method == Method::kEllipsoid) {
    std::vector<Eigen::Vector3d> samples;
    std::optional<double> gain = config.counts_per_gauss;
    if (csv) {
      const std::size_t n =
          std::min(csv->samples.size(), config.samples.value_or(csv->samples.size()));
      for (std::size_t i = 0; i < n; ++i) samples.push_back(csv->samples[i].mag_counts);
    } else {
      ProcedureIo live = make_io(*context.live_source);
      if (context.operator_is_terminal && !config.yes) live.operator_input = context.operator_input;
      CollectLimits limits;
      limits.samples = config.samples;
      if (!config.samples && !config.seconds) limits.samples = kDefaultEllipsoidSamples;
      limits.seconds = config.seconds;
      Collected collected = collect_ellipsoid_samples(live, limits);
      if (collected.end == CollectEnd::kInterrupted) {
        return fail(context, kExitInterrupted,
                    "interrupted after " + std::to_string(collected.samples.size()) +
                        " samples; nothing saved");
      }
      samples = std::move(collected.samples);
      if (!gain) gain = collected.counts_per_gauss;
      report.samples_rejected = context.live_source->rejected_count();
    }
    report.counts_per_gauss = gain.value_or(kDefaultCountsPerGauss);
    report.sample_count = samples.size();
    EllipsoidOutcome outcome = fit_ellipsoid_samples(samples, config, report.counts_per_gauss);
    report.coverage = outcome.coverage;
    report.field_from_gain_nT = outcome.field_from_gain_nT;
    if (!outcome.fit.ok()) {
      report.refusal = outcome.fit.status().message();
      return refuse(context, report, config.json, outcome.fit.status());
    }
    report.ellipsoid = *outcome.fit;
    report.calibration = outcome.fit->calibration;
    add_ellipsoid_warnings(report);
  } else {
    std::optional<TurntableReadings> readings;
    std::optional<double> gain = config.counts_per_gauss;
    if (csv && csv->has_step_column) {
      auto grouped = readings_from_steps(csv->samples);
      report.sample_count = csv->samples.size();
      if (!grouped.ok()) {
        report.refusal = grouped.status().message();
        return refuse(context, report, config.json, grouped.status());
      }
      readings = *grouped;
    } else {
      if (csv) {
        std::vector<Sample> rows = csv->samples;
        replay = std::make_unique<VectorSampleSource>(std::move(rows));
      }
      SampleSource& source = replay ? static_cast<SampleSource&>(*replay) : *context.live_source;
      ProcedureIo prompts = make_io(source);
      prompts.operator_input = context.operator_input;
      PromptOutcome outcome = run_turntable_prompts(prompts, config.per_step, !config.yes);
      if (outcome.interrupted) return fail(context, kExitInterrupted, "aborted; nothing saved");
      if (!outcome.status.ok()) {
        report.refusal = outcome.status.message();
        return refuse(context, report, config.json, outcome.status);
      }
      readings = outcome.readings;
      if (!gain) gain = outcome.counts_per_gauss;
      report.sample_count = kTurntableStepCount * config.per_step;
      if (replay && replay->remaining() > 0) {
        report.warnings.push_back(std::to_string(replay->remaining()) +
                                  " rows after the last step were not used");
      }
      if (!replay) report.samples_rejected = context.live_source->rejected_count();
    }
    report.counts_per_gauss = gain.value_or(kDefaultCountsPerGauss);
    report.steps = readings;
    report.extremes = extremes_from(*readings);
    report.horizontal_field_nT = horizontal_field_nT(config);
    auto calibration = core::calibrate_turntable(*report.extremes, report.horizontal_field_nT,
                                                 report.counts_per_gauss);
    if (!calibration.ok()) {
      report.refusal = calibration.status().message();
      return refuse(context, report, config.json, calibration.status());
    }
    report.calibration = *calibration;
  }
  report.ok = true;

  if (!config.output_path.empty()) {
    if (auto s = common::save_calibration_file(config.output_path, *report.calibration); !s.ok()) {
      print_report(context, report, config.json);
      return fail(context, kExitFailure, "cannot save the calibration: " + s.message());
    }
    report.output_path = config.output_path;
  }

  std::unique_ptr<transport::Writer<transport::MagCalibrationMsg>> writer;
  if (config.publish) {
    if (!context.bus) return fail(context, kExitFailure, "--publish: no bus");
    auto made = context.bus->writer<transport::MagCalibrationMsg>();
    if (!made.ok()) {
      print_report(context, report, config.json);
      return fail(context, kExitFailure, "--publish: " + made.status().message());
    }
    writer = std::move(made).value();
    const std::int64_t now = context.now_ns
                                 ? context.now_ns()
                                 : std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count();
    const auto message = solver::to_mag_calibration_msg(*report.calibration, config.tool_id, now);
    if (auto s = writer->write(message); !s.ok()) {
      print_report(context, report, config.json);
      return fail(context, kExitFailure, "--publish: " + s.message());
    }
    report.published = true;
  }
  print_report(context, report, config.json);

  if (writer) {
    // A TRANSIENT_LOCAL sample reaches late readers only while its writer exists.
    if (config.publish_wait_s > 0) {
      context.err << "mwd-calibrate: published for tool " << config.tool_id
                  << "; keeping it on the bus for " << config.publish_wait_s
                  << " s so that solvers receive it (Ctrl-C ends sooner)\n"
                  << std::flush;
      context.wait_for_stop(std::chrono::milliseconds(
          static_cast<std::int64_t>(std::llround(config.publish_wait_s * 1000.0))));
    } else {
      context.err << "mwd-calibrate: published for tool " << config.tool_id
                  << "; keeping it on the bus until Ctrl-C (solvers that start meanwhile "
                     "receive it)\n"
                  << std::flush;
      context.wait_for_stop(std::nullopt);
    }
  }
  return kExitOk;
}

}  // namespace mwd::calibrate
