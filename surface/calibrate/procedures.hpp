#pragma once
// The two calibration procedures, driven by a SampleSource and the operator's answers.
//
// Ellipsoid: collect samples while the tool is turned freely, showing progress and the
// sectors not yet seen, then core::fit_ellipsoid. Turntable (the paper's section 4.2.1): each
// axis pointed to magnetic north and then south on the level turntable, K samples averaged per
// step, the six means giving core::TurntableExtremes.
//
// Failures: readings_from_steps fails with kParseError on an unknown step name and
// kInsufficientData when a step has no row; run_turntable_prompts fails with kInvalidArgument
// when the operator's input ends before every step was confirmed and kInsufficientData when a
// recorded source ends inside a step; an interruption is reported as such, not as a failure.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "calibrate_config.hpp"
#include "coverage.hpp"
#include "mwd/core/mag_calibration.hpp"
#include "sample_sources.hpp"

namespace mwd::calibrate {

struct ProcedureIo {
  SampleSource& source;
  LineInput* operator_input = nullptr;  // null: nobody answers (a replay, --yes)
  std::ostream& prompts;                // prompts and progress: stderr, stdout stays the report
  std::function<bool()> stop_requested = [] { return false; };
  bool progress_in_place = false;  // a terminal: redraw one progress line
  std::chrono::milliseconds poll_interval{200};
  std::chrono::milliseconds progress_interval{1000};
  std::chrono::milliseconds quiet_warning_after{5000};  // "no samples yet" after this
};

// ---- Ellipsoid ----------------------------------------------------------------------------

struct CollectLimits {
  std::optional<std::size_t> samples;  // stop at this many
  std::optional<double> seconds;       // stop after this long
};

enum class CollectEnd { kComplete, kSourceEnded, kOperatorStopped, kInterrupted };

struct Collected {
  std::vector<Eigen::Vector3d> samples;
  std::optional<double> counts_per_gauss;  // the first sample's gain, when known
  CollectEnd end = CollectEnd::kComplete;
};

// Collects until a limit is reached, the source ends, the operator enters a line (when
// io.operator_input is set) or a stop is requested. Progress lines only for a live source.
Collected collect_ellipsoid_samples(ProcedureIo& io, const CollectLimits& limits);

struct EllipsoidOutcome {
  core::Result<core::EllipsoidFitReport> fit;
  std::optional<double> field_from_gain_nT;  // the field the sensor gain gives, for comparison
  CoverageView coverage;
};

// Fits with the config's minimum samples and coverage; scales to the reference field when
// given, and reports the field from the gain beside it.
EllipsoidOutcome fit_ellipsoid_samples(const std::vector<Eigen::Vector3d>& samples,
                                       const CalibrateConfig& config, double counts_per_gauss);

// ---- Turntable ----------------------------------------------------------------------------

inline constexpr std::size_t kTurntableStepCount = 6;
inline constexpr std::array<const char*, kTurntableStepCount> kTurntableSteps = {
    "x_north", "x_south", "y_north", "y_south", "z_north", "z_south"};

std::optional<std::size_t> parse_turntable_step(const std::string& name);
// "point +X to magnetic north" and so on.
std::string turntable_instruction(std::size_t step);

struct StepReading {
  Eigen::Vector3d mean_counts = Eigen::Vector3d::Zero();
  Eigen::Vector3d sd_counts = Eigen::Vector3d::Zero();
  std::size_t count = 0;
};
using TurntableReadings = std::array<StepReading, kTurntableStepCount>;

StepReading average(const std::vector<Eigen::Vector3d>& samples);

// Groups recorded rows by their step column and averages each group.
core::Result<TurntableReadings> readings_from_steps(const std::vector<Sample>& samples);

struct PromptOutcome {
  core::Status status;  // ok with readings, or why not
  bool interrupted = false;
  std::optional<TurntableReadings> readings;
  std::optional<double> counts_per_gauss;  // the first sample's gain, when known
};

// Prompts for each step, waits for a line when wait_for_enter (a line "q" aborts, as an
// interruption), then averages the next per_step samples.
PromptOutcome run_turntable_prompts(ProcedureIo& io, std::size_t per_step, bool wait_for_enter);

// The axis' own component at its north step is its max, at its south step its min.
core::TurntableExtremes extremes_from(const TurntableReadings& readings);

}  // namespace mwd::calibrate
