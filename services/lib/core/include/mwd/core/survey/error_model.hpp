#pragma once
// Survey uncertainty by the ISCWSA error model (SPE 67616, Williamson 2000; the ISCWSA "MWD
// Error Model" workbooks, Rev 4 and Rev 5): the position covariance, north/east/vertical, at
// every survey station, summed over the error terms of a tool model.
//
// Which terms a model has, their 1-sigma magnitudes and how each propagates are data
// (ErrorModel, read from a file above the core). What each term's weighting function is — how
// one unit of the error source moves the measured depth, inclination and azimuth at a station —
// is code here, chosen by the term's weighting-function name (is_known_weighting).
//
// The method, per term:
//  * e_k = magnitude * w_k, the error in (depth, inclination, azimuth) at station k;
//  * the station's error vector in NEV, e_nev_k = (dr_k/dp_k + dr_k+1/dp_k) e_k, by the
//    balanced-tangential derivatives of the two survey legs that meet at station k, and
//    e_nev*_k = dr_k/dp_k e_k for the position at station k itself (the leg beyond not yet
//    drilled);
//  * random terms: cov_K = sum_{k<K} e_nev_k e_nev_k^T + e_nev*_K e_nev*_K^T;
//    systematic, well-by-well and global terms (alike within one well):
//    cov_K = s s^T with s = sum_{k<K} e_nev_k + e_nev*_K.
// At a vertical station (inclination below vertical_inc_limit_deg) a term whose azimuth weight
// is singular there gives its error directly as a lateral NEV vector over half the two legs
// that meet at the station. The long-course-length terms (XCLH, XCLA) are NEV vectors per leg.
//
// The first station is the tie-on: it carries no error of its own. Stations in metres; a well
// surveyed in feet is converted first (the magnitudes are in metres), so covariances are m^2.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core::survey {

enum class ErrorPropagation {
  kRandom,      // R: independent from station to station
  kSystematic,  // S: the same at every station of one survey leg (run)
  kWellByWell,  // W: the same along a well, independent between wells
  kGlobal,      // G: the same for every well
};

// "R" | "S" | "W" | "G"; fails with kInvalidArgument naming the text.
Result<ErrorPropagation> parse_error_propagation(std::string_view text);

// One error source of a tool model.
struct ErrorTerm {
  std::string code;       // as the model names it, e.g. "ABXY-TI1S"
  std::string weighting;  // the weighting function, e.g. "ABXY-TI1" (is_known_weighting)
  // 1 sigma in the units the weighting function takes: m, m/s^2, nT, rad, rad.nT, 1/m or
  // dimensionless (magnitude_in_model_units converts the units models are written in).
  double magnitude = 0.0;
  ErrorPropagation propagation = ErrorPropagation::kSystematic;
};

struct ErrorModel {
  std::string name;  // e.g. "MWD Rev5.10"
  std::vector<ErrorTerm> terms;
  // Rev 5 takes the first station's inclination and lateral errors over the whole first leg
  // (the tie-on surveyed as the first station); Rev 4 over half of it, as at every station.
  bool first_leg_whole = true;
};

// Whether this implementation has the weighting function of that name (a model file's "wt_fn").
bool is_known_weighting(std::string_view name);

// A magnitude in a model's unit ("m", "-", "1/m", "m/s2", "nT", "deg", "deg.nT") in the units the
// weighting functions take (degrees become radians). Fails with kInvalidArgument on an unknown
// unit or a value that is not finite or negative.
Result<double> magnitude_in_model_units(double value, std::string_view unit);

// The site and the survey's reference field.
struct UncertaintyField {
  double gravity_ms2 = 9.80665;
  double total_field_nT = 50000.0;
  double dip_deg = 72.0;
  double declination_deg = 0.0;  // true = magnetic + declination
};

// One station: md in metres, azimuth from true north.
struct UncertaintyStation {
  double md_m = 0.0;
  double inc_deg = 0.0;
  double azi_true_deg = 0.0;
};

struct UncertaintyOptions {
  double vertical_inc_limit_deg = 1.0e-4;
};

// NEV covariance (m^2) at each station, in total and per term (terms in the model's order).
struct SurveyUncertainty {
  std::vector<Eigen::Matrix3d> total;
  std::vector<std::string> term_codes;
  std::vector<std::vector<Eigen::Matrix3d>> per_term;  // [term][station]
};

// Fails with kInvalidArgument when there is no station, a value is not finite, md does not
// increase, an angle is out of range, the field is not physical (gravity and total field > 0,
// |dip| < 90), a term has an unknown weighting function or a magnitude not finite, or a
// dogleg is a U-turn (minimum_curvature.hpp).
Result<SurveyUncertainty> survey_uncertainty(const std::vector<UncertaintyStation>& stations,
                                             const UncertaintyField& field, const ErrorModel& model,
                                             const UncertaintyOptions& options = {});

// The horizontal error ellipse and the vertical error at `sigma` standard deviations.
struct ErrorEllipse {
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double major_azimuth_deg = 0.0;  // direction of the major axis from north, [0, 180)
  double vertical_m = 0.0;
};

// From an NEV covariance (m^2); sigma > 0. Negative variances from rounding count as 0.
ErrorEllipse error_ellipse(const Eigen::Matrix3d& nev_covariance, double sigma);

}  // namespace mwd::core::survey
