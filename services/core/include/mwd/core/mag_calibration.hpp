#pragma once
// Magnetometer calibration: raw counts to a corrected field in nT,
//   field_nT = matrix * (raw_counts - offset_counts).
//
// Two ways to obtain one:
//  (a) the paper's turntable procedure (section 4.2.1): each axis pointed to magnetic north
//      and then south in the horizontal plane gives its max and min; the midpoint is the
//      offset and the half-range gives the scale (the axes are normalised to each other and,
//      when the horizontal field is known, to nT).
//  (b) a full hard- and soft-iron ellipsoid fit on samples taken in arbitrary orientations.
// Both fail with kInsufficientData (and the reason) instead of returning a poor calibration.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core {

struct MagCalibration {
  Eigen::Vector3d offset_counts = Eigen::Vector3d::Zero();
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  // counts -> nT, soft iron included
  std::string method = "identity";                        // "identity", "turntable", "ellipsoid"

  Eigen::Vector3d apply(const Eigen::Vector3d& raw_counts) const {
    return matrix * (raw_counts - offset_counts);
  }
  // Identity scaled by the sensor gain: what a tool with no calibration uses.
  static MagCalibration from_gain(double counts_per_gauss);
};

// The six turntable readings, in raw counts, of the axis pointing along the field's
// horizontal component (max) and against it (min).
struct TurntableExtremes {
  double x_max = 0, x_min = 0, y_max = 0, y_min = 0, z_max = 0, z_min = 0;
};

// horizontal_field_nT: the site's horizontal field (total * cos(dip)); when absent the axes
// are normalised to x and scaled with counts_per_gauss.
Result<MagCalibration> calibrate_turntable(const TurntableExtremes& extremes,
                                           std::optional<double> horizontal_field_nT,
                                           double counts_per_gauss);

struct EllipsoidFitOptions {
  std::size_t min_samples = 30;
  double min_coverage = 0.5;  // fraction of the orientation sectors (26) that hold a sample
  std::optional<double> reference_field_nT;  // scale to this total field; else the fit's mean
};

struct EllipsoidFitReport {
  MagCalibration calibration;
  double residual_rms_nT = 0.0;  // RMS of |corrected| - field
  double field_nT = 0.0;         // the field magnitude the calibration maps to
  double coverage = 0.0;         // share of the 26 orientation sectors holding a sample
  std::size_t sample_count = 0;
};

Result<EllipsoidFitReport> fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_counts,
                                         const EllipsoidFitOptions& options);

// Text form (JSON) of a calibration; parse fails with kParseError and says what is wrong.
std::string to_json(const MagCalibration& calibration);
Result<MagCalibration> mag_calibration_from_json(const std::string& text);

}  // namespace mwd::core
