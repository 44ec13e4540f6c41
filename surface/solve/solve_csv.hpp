#pragma once
// mwd-solve's job, apart from its command line: CSV of sensor readings in, the input columns
// plus the attitude out, one row per input row, each row solved on its own.

#include <iosfwd>
#include <optional>

#include "mwd/common/site_reference.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/axis_mounting.hpp"
#include "mwd/core/mag_calibration.hpp"

namespace mwd::solve {

struct SolveCsvOptions {
  core::SolverConfig solver;
  core::AxisMounting inclinometer_mounting;  // sensor -> tool, applied to ax/ay or gx/gy/gz
  core::AxisMounting magnetometer_mounting;
  // When set, hx, hy, hz are raw counts mapped to nT by it; otherwise they are nT.
  std::optional<core::MagCalibration> calibration;
  // With a model (SiteReference::has_model), the reference at `reference_year` (a decimal
  // year) for every row, and a last column ref_source; otherwise solver.reference as it is.
  common::SiteReference reference;
  double reference_year = 0.0;
};

// Exit status: 0 when the input was usable (bad rows are reported on err and flagged in
// their qc cell), 2 when it was not (no header, required columns missing).
int solve_csv(std::istream& in, std::ostream& out, std::ostream& err,
              const SolveCsvOptions& options);

}  // namespace mwd::solve
