#pragma once
// What a calibration run found, as text for the operator and as JSON for scripts. A refused
// fit is a report too (result "refused" with the core's reason). Nothing here fails.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "calibrate_config.hpp"
#include "coverage.hpp"
#include "mwd/core/mag_calibration.hpp"
#include "procedures.hpp"

namespace mwd::calibrate {

struct CalibrationReport {
  std::string tool_id;
  Method method = Method::kEllipsoid;
  std::string source;  // "csv FILE" or "bus domain N"
  bool ok = false;
  std::string refusal;  // the reason, when not ok
  std::size_t sample_count = 0;
  std::size_t samples_rejected = 0;
  std::vector<std::string> warnings;
  // Ellipsoid.
  std::optional<core::EllipsoidFitReport> ellipsoid;
  std::optional<double> field_from_gain_nT;
  std::optional<double> reference_field_nT;
  std::optional<CoverageView> coverage;
  // Turntable.
  std::optional<TurntableReadings> steps;
  std::optional<double> horizontal_field_nT;
  std::optional<core::TurntableExtremes> extremes;
  double counts_per_gauss = 1300.0;  // the gain used where no reference field was given
  // Result.
  std::optional<core::MagCalibration> calibration;
  std::string output_path;  // saved there, when set
  bool published = false;
};

std::string report_text(const CalibrationReport& report);
std::string report_json(const CalibrationReport& report);  // one object, ends with a newline

}  // namespace mwd::calibrate
