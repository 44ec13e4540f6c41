#pragma once
// mwd-survey uncertainty: each station's position covariance by an ISCWSA tool error model, and
// its error ellipse. Reads the whole survey first (a station's error depends on the legs on
// both sides), then writes every input row with the covariance columns appended.

#include <iosfwd>
#include <string>
#include <vector>

#include "mwd/core/survey/error_model.hpp"
#include "mwd/core/survey/trajectory.hpp"

namespace mwd::survey {

struct UncertaintyRequest {
  core::survey::TrajectoryOptions options;  // units and the stations' north (output true)
  core::survey::UncertaintyField field;
  core::survey::ErrorModel model;
  double sigma = 1.0;  // the ellipse's scale, in standard deviations
};

// The columns appended, in order: the NEV covariance in m^2, then the ellipse at `sigma` in m.
const std::vector<std::string>& uncertainty_columns();

// Input CSV (md,inc,azi, other columns pass through) to output CSV: the input columns,
// uncertainty_columns() and `status` ("ok", or "skipped: why" with the computed cells empty).
// Returns the exit status: 0 done (even with skipped rows), 2 unusable input.
int run_uncertainty(const UncertaintyRequest& request, std::istream& in, std::ostream& out,
                    std::ostream& err);

// The error models installed with the tool (deploy/iscwsa/model_terms.csv, compiled in).
const char* installed_error_models_csv();

}  // namespace mwd::survey
