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
// Both fail with kInsufficientData (and the reason) instead of returning a poor calibration,
// and with kInvalidArgument on non-finite or out-of-domain inputs.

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
  std::string method = "identity";  // "identity", "gain", "turntable", "ellipsoid"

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
// Fails with kInvalidArgument on a non-finite reading, gain or field; with kInsufficientData
// when an axis has max <= min or the axes' half-ranges differ by more than kMaxTurntableAxisRatio.
inline constexpr double kMaxTurntableAxisRatio = 2.0;
Result<MagCalibration> calibrate_turntable(const TurntableExtremes& extremes,
                                           std::optional<double> horizontal_field_nT,
                                           double counts_per_gauss);

struct EllipsoidFitOptions {
  std::size_t min_samples = 30;
  double min_coverage = 0.5;  // fraction of the orientation sectors (26) that hold a sample
  std::optional<double> reference_field_nT;  // scale to this total field; else the fit's mean
  // Without a reference the ellipsoid's geometric mean radius (counts) is converted to nT with
  // this nominal gain (HMC5843 default: 1300 counts/gauss).
  double counts_per_gauss = 1300.0;
};

struct EllipsoidFitReport {
  MagCalibration calibration;
  double residual_rms_nT = 0.0;  // RMS of |corrected| - field
  double field_nT = 0.0;         // the field magnitude the calibration maps to
  double coverage = 0.0;         // share of the 26 orientation sectors holding a sample
  std::size_t sample_count = 0;
};

// Fits the quadric (x - c)^T Q (x - c) = 1 to the samples (centred and scaled first for
// conditioning), takes c as the offset and R * sqrtm(Q) as the matrix, so corrected vectors
// lie on a sphere of radius R: the reference field, or the ellipsoid's geometric mean radius
// converted to nT with counts_per_gauss. Fails with kInvalidArgument on non-finite samples or
// options; kInsufficientData when there are fewer than min_samples, the coverage is below
// min_coverage (measured from the fitted centre, or the data mean when the fit failed), the samples
// do not determine a quadric, or the quadric is not an ellipsoid.
Result<EllipsoidFitReport> fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_counts,
                                         const EllipsoidFitOptions& options);

// Share of the 26 orientation sectors (the directions of a 3x3x3 cube but its centre) that
// hold a sample; a sample belongs to the sector direction nearest to (sample - centre).
// Samples at the centre or non-finite belong to none.
double orientation_coverage(const std::vector<Eigen::Vector3d>& raw_counts,
                            const Eigen::Vector3d& centre_counts);

// The calibration's text form (a JSON file) is read and written by the layer that owns files:
// mwd/common/calibration_json.hpp.

}  // namespace mwd::core
