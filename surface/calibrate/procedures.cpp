#include "procedures.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace mwd::calibrate {
namespace {

using Clock = std::chrono::steady_clock;

std::string format_fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string format_vector(const Eigen::Vector3d& v, int decimals) {
  return format_fixed(v.x(), decimals) + " " + format_fixed(v.y(), decimals) + " " +
         format_fixed(v.z(), decimals);
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr std::size_t kMissingShown = 8;

std::string progress_line(const std::vector<Eigen::Vector3d>& samples, const CollectLimits& limits,
                          Clock::time_point start) {
  std::string line = std::to_string(samples.size());
  if (limits.samples) line += "/" + std::to_string(*limits.samples);
  line += " samples";
  if (limits.seconds) {
    line += ", " + format_fixed(seconds_since(start), 0) + "/" + format_fixed(*limits.seconds, 0) +
            " s";
  }
  const CoverageView view = coverage_view(samples);
  line += ", coverage " + format_fixed(view.coverage * 100.0, 0) + "% (" +
          std::to_string(view.sectors_covered) + "/" + std::to_string(kSectorCount) + ")";
  if (!samples.empty() && !view.missing.empty()) {
    line += ", not yet:";
    for (std::size_t i = 0; i < view.missing.size() && i < kMissingShown; ++i) {
      line += " " + view.missing[i];
    }
    if (view.missing.size() > kMissingShown) {
      line += " (+" + std::to_string(view.missing.size() - kMissingShown) + ")";
    }
  }
  return line;
}

std::string trimmed(std::string text) {
  text.erase(0, text.find_first_not_of(" \t\r"));
  text.erase(text.find_last_not_of(" \t\r") + 1);
  return text;
}

}  // namespace

// ---- Ellipsoid ----------------------------------------------------------------------------

Collected collect_ellipsoid_samples(ProcedureIo& io, const CollectLimits& limits) {
  Collected out;
  const bool live = io.source.live();
  const std::size_t target = limits.samples.value_or(std::numeric_limits<std::size_t>::max());
  LineInput* operator_input = io.operator_input;
  const auto start = Clock::now();
  auto last_progress = start;
  auto last_sample = start;

  if (live) {
    io.prompts << "Turn the tool slowly through every orientation: point each sensor axis, "
                  "both ways and the diagonals between, along the Earth's field (magnetic "
                  "north, dipping by the dip angle).";
    if (operator_input) io.prompts << " Press Enter to stop early and fit.";
    io.prompts << "\n" << std::flush;
  }
  auto show_progress = [&](bool last) {
    const std::string line = progress_line(out.samples, limits, start);
    if (io.progress_in_place) {
      io.prompts << "\r\033[K  " << line << (last ? "\n" : "") << std::flush;
    } else {
      io.prompts << "  " << line << "\n" << std::flush;
    }
  };

  for (;;) {
    if (out.samples.size() >= target) break;
    if (limits.seconds && seconds_since(start) >= *limits.seconds) break;
    if (io.stop_requested()) {
      out.end = CollectEnd::kInterrupted;
      break;
    }
    if (operator_input) {
      std::string line;
      const auto status = operator_input->read_line(line, std::chrono::milliseconds(0));
      if (status == LineInput::Status::kLine) {
        out.end = CollectEnd::kOperatorStopped;
        break;
      }
      if (status == LineInput::Status::kEnd) operator_input = nullptr;
    }
    NextSample next = io.source.next(io.poll_interval);
    const auto now = Clock::now();
    if (next.kind == NextSample::Kind::kEnd) {
      out.end = CollectEnd::kSourceEnded;
      break;
    }
    if (next.kind == NextSample::Kind::kSample) {
      if (!out.counts_per_gauss) out.counts_per_gauss = next.sample.counts_per_gauss;
      out.samples.push_back(next.sample.mag_counts);
      last_sample = now;
    } else if (live && now - last_sample >= io.quiet_warning_after) {
      io.prompts << (io.progress_in_place ? "\n" : "") << "  no samples for "
                 << format_fixed(std::chrono::duration<double>(now - last_sample).count(), 0)
                 << " s: is the tool publishing on this domain (--tool, --domain-id)?\n"
                 << std::flush;
      last_sample = now;  // warn again after as long
    }
    // A log file (not a terminal) gets a line every few intervals, not a stream of them.
    if (live && now - last_progress >= (io.progress_in_place ? 1 : 5) * io.progress_interval) {
      show_progress(false);
      last_progress = now;
    }
  }
  if (live) show_progress(true);
  return out;
}

EllipsoidOutcome fit_ellipsoid_samples(const std::vector<Eigen::Vector3d>& samples,
                                       const CalibrateConfig& config, double counts_per_gauss) {
  core::EllipsoidFitOptions options;
  options.min_samples = config.min_samples;
  options.min_coverage = config.min_coverage_pct / 100.0;
  options.counts_per_gauss = counts_per_gauss;
  auto from_gain = core::fit_ellipsoid(samples, options);
  std::optional<double> field_from_gain;
  if (from_gain.ok()) field_from_gain = from_gain->field_nT;
  if (config.ref_field_nT) {
    options.reference_field_nT = config.ref_field_nT;
    auto scaled = core::fit_ellipsoid(samples, options);
    const Eigen::Vector3d centre =
        scaled.ok() ? scaled->calibration.offset_counts : estimate_centre(samples);
    return {std::move(scaled), field_from_gain, coverage_view(samples, centre)};
  }
  const Eigen::Vector3d centre =
      from_gain.ok() ? from_gain->calibration.offset_counts : estimate_centre(samples);
  return {std::move(from_gain), field_from_gain, coverage_view(samples, centre)};
}

// ---- Turntable ----------------------------------------------------------------------------

std::optional<std::size_t> parse_turntable_step(const std::string& name) {
  for (std::size_t i = 0; i < kTurntableStepCount; ++i) {
    if (name == kTurntableSteps[i]) return i;
  }
  return std::nullopt;
}

std::string turntable_instruction(std::size_t step) {
  static const char* axes[3] = {"+X", "+Y", "+Z"};
  return std::string("point ") + axes[step / 2] + " to magnetic " +
         (step % 2 == 0 ? "north" : "south") + " on the level turntable";
}

StepReading average(const std::vector<Eigen::Vector3d>& samples) {
  StepReading reading;
  reading.count = samples.size();
  if (samples.empty()) return reading;
  for (const auto& s : samples) reading.mean_counts += s;
  reading.mean_counts /= static_cast<double>(samples.size());
  if (samples.size() > 1) {
    Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
    for (const auto& s : samples) sum_sq += (s - reading.mean_counts).cwiseAbs2();
    reading.sd_counts = (sum_sq / static_cast<double>(samples.size() - 1)).cwiseSqrt();
  }
  return reading;
}

core::Result<TurntableReadings> readings_from_steps(const std::vector<Sample>& samples) {
  std::array<std::vector<Eigen::Vector3d>, kTurntableStepCount> grouped;
  for (const Sample& sample : samples) {
    const auto step = parse_turntable_step(sample.step);
    if (!step) {
      return core::Status{core::StatusCode::kParseError,
                          "line " + std::to_string(sample.line) + ": unknown step '" + sample.step +
                              "' (x_north, x_south, y_north, y_south, z_north, z_south)"};
    }
    grouped[*step].push_back(sample.mag_counts);
  }
  std::string missing;
  TurntableReadings readings;
  for (std::size_t i = 0; i < kTurntableStepCount; ++i) {
    if (grouped[i].empty()) {
      missing += (missing.empty() ? "" : ", ") + std::string(kTurntableSteps[i]);
    }
    readings[i] = average(grouped[i]);
  }
  if (!missing.empty()) {
    return core::Status{core::StatusCode::kInsufficientData,
                        "turntable: no samples for step " + missing};
  }
  return readings;
}

PromptOutcome run_turntable_prompts(ProcedureIo& io, std::size_t per_step, bool wait_for_enter) {
  PromptOutcome out;
  TurntableReadings readings;
  io.prompts << "Turntable calibration: " << kTurntableStepCount << " steps, " << per_step
             << " samples averaged per step; keep the turntable level and the tool still while "
                "a step is measured.\n"
             << std::flush;
  for (std::size_t step = 0; step < kTurntableStepCount; ++step) {
    const std::string where = "step " + std::to_string(step + 1) + "/" +
                              std::to_string(kTurntableStepCount) + " (" + kTurntableSteps[step] +
                              ")";
    io.prompts << "Step " << step + 1 << "/" << kTurntableStepCount << ": "
               << turntable_instruction(step);
    if (wait_for_enter) {
      io.prompts << ", then press Enter (q to abort): " << std::flush;
      if (!io.operator_input) {
        out.status = {core::StatusCode::kInvalidArgument, "no operator input for the prompts"};
        return out;
      }
      for (;;) {
        if (io.stop_requested()) {
          out.interrupted = true;
          return out;
        }
        std::string line;
        const auto status = io.operator_input->read_line(line, io.poll_interval);
        if (status == LineInput::Status::kTimeout) continue;
        if (status == LineInput::Status::kEnd) {
          io.prompts << "\n";
          out.status = {core::StatusCode::kInvalidArgument,
                        "the input ended at " + where +
                            " before it was confirmed; answer each prompt with a line "
                            "(Enter), or pass --yes"};
          return out;
        }
        line = trimmed(line);
        if (line == "q" || line == "quit") {
          out.interrupted = true;
          return out;
        }
        break;
      }
    } else {
      io.prompts << "\n" << std::flush;
    }

    io.source.discard_pending();
    std::vector<Eigen::Vector3d> samples;
    auto last_sample = Clock::now();
    while (samples.size() < per_step) {
      if (io.stop_requested()) {
        out.interrupted = true;
        return out;
      }
      NextSample next = io.source.next(io.poll_interval);
      if (next.kind == NextSample::Kind::kEnd) {
        out.status = {core::StatusCode::kInsufficientData,
                      "turntable: the samples ended in " + where + " after " +
                          std::to_string(samples.size()) + " of " + std::to_string(per_step)};
        return out;
      }
      if (next.kind == NextSample::Kind::kSample) {
        if (!out.counts_per_gauss) out.counts_per_gauss = next.sample.counts_per_gauss;
        samples.push_back(next.sample.mag_counts);
        last_sample = Clock::now();
      } else if (Clock::now() - last_sample >= io.quiet_warning_after) {
        io.prompts << "  no samples for "
                   << format_fixed(
                          std::chrono::duration<double>(Clock::now() - last_sample).count(), 0)
                   << " s: is the tool publishing on this domain (--tool, --domain-id)?\n"
                   << std::flush;
        last_sample = Clock::now();
      }
    }
    readings[step] = average(samples);
    io.prompts << "  " << kTurntableSteps[step] << ": mean "
               << format_vector(readings[step].mean_counts, 1) << " counts (sd "
               << format_vector(readings[step].sd_counts, 1) << "), " << readings[step].count
               << " samples\n"
               << std::flush;
  }
  out.readings = readings;
  return out;
}

core::TurntableExtremes extremes_from(const TurntableReadings& readings) {
  core::TurntableExtremes e;
  e.x_max = readings[0].mean_counts.x();
  e.x_min = readings[1].mean_counts.x();
  e.y_max = readings[2].mean_counts.y();
  e.y_min = readings[3].mean_counts.y();
  e.z_max = readings[4].mean_counts.z();
  e.z_min = readings[5].mean_counts.z();
  return e;
}

}  // namespace mwd::calibrate
