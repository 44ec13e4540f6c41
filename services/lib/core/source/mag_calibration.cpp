#include "mwd/core/mag_calibration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

// The 9-parameter quadric needs at least 9 samples whatever the options say.
constexpr std::size_t kMinQuadricSamples = 9;
// Below this ratio of smallest to largest singular value the (normalised) design matrix does
// not determine a quadric: the samples lie on a plane, a line or a conic.
constexpr double kMinDesignConditioning = 1e-8;
// Eigenvalues of the shape matrix below this share of the largest are taken as zero.
constexpr double kMinShapeEigenRatio = 1e-12;

std::string format_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

bool is_finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

// The 26 sector directions, unit length.
const std::array<Eigen::Vector3d, 26>& sector_directions() {
  static const std::array<Eigen::Vector3d, 26> directions = [] {
    std::array<Eigen::Vector3d, 26> out;
    std::size_t n = 0;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          out[n++] = Eigen::Vector3d(i, j, k).normalized();
        }
      }
    }
    return out;
  }();
  return directions;
}

Status insufficient(std::string message) {
  return {StatusCode::kInsufficientData, std::move(message)};
}
Status invalid(std::string message) {
  return {StatusCode::kInvalidArgument, std::move(message)};
}
struct Quadric {
  Eigen::Vector3d centre;  // raw counts
  Eigen::Matrix3d shape;   // (x - centre)^T shape (x - centre) = 1
};

// Least-squares fit of u^T A u + b^T u = 1 on centred, scaled samples u = (x - mean) / scale.
// The origin of u lies inside any ellipsoid the samples cover, so fixing the constant term
// loses no ellipsoid and keeps the problem linear.
Result<Quadric> fit_quadric(const std::vector<Eigen::Vector3d>& samples) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : samples) mean += s;
  mean /= static_cast<double>(n);
  double scale = 0.0;
  for (const auto& s : samples) scale += (s - mean).squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(n));
  if (!(scale > 0.0)) return insufficient("ellipsoid fit: all samples are the same point");

  Eigen::MatrixXd design(n, 9);
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Vector3d u = (samples[static_cast<std::size_t>(r)] - mean) / scale;
    design.row(r) << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.x() * u.y(),
        2 * u.x() * u.z(), 2 * u.y() * u.z(), 2 * u.x(), 2 * u.y(), 2 * u.z();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv(8) > kMinDesignConditioning * sv(0))) {
    return insufficient(
        "ellipsoid fit: the samples do not determine a quadric (they lie on a plane or a "
        "curve); rotate the tool through more orientations");
  }
  const Eigen::VectorXd p = svd.solve(Eigen::VectorXd::Ones(n));

  Eigen::Matrix3d a;
  a << p(0), p(3), p(4), p(3), p(1), p(5), p(4), p(5), p(2);
  const Eigen::Vector3d half_b(p(6), p(7), p(8));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  if (!(lambda(0) > kMinShapeEigenRatio * std::abs(lambda(2)))) {
    return insufficient("ellipsoid fit: the fitted quadric is not an ellipsoid (eigenvalues " +
                        format_number(lambda(0)) + ", " + format_number(lambda(1)) + ", " +
                        format_number(lambda(2)) +
                        "); the samples are not a hard/soft iron "
                        "distorted sphere, or too noisy");
  }
  // u^T A u + 2 h^T u = 1  <=>  (u - c)^T A (u - c) = 1 + c^T A c,  c = -A^-1 h.
  const Eigen::Vector3d c =
      -eig.eigenvectors() * (eig.eigenvectors().transpose() * half_b).cwiseQuotient(lambda);
  const double k = 1.0 + c.dot(a * c);
  if (!(k > 0.0) || !std::isfinite(k)) {
    return insufficient("ellipsoid fit: the fitted quadric is an empty ellipsoid");
  }
  Quadric q;
  q.centre = mean + scale * c;
  q.shape = a / (k * scale * scale);
  if (!q.centre.allFinite() || !q.shape.allFinite()) {
    return insufficient("ellipsoid fit: the fit is numerically degenerate");
  }
  return q;
}

}  // namespace

MagCalibration MagCalibration::from_gain(double counts_per_gauss) {
  MagCalibration calibration;
  calibration.matrix = Eigen::Matrix3d::Identity() * (kNanoteslaPerGauss / counts_per_gauss);
  calibration.method = "gain";
  return calibration;
}

Result<MagCalibration> calibrate_turntable(const TurntableExtremes& extremes,
                                           std::optional<double> horizontal_field_nT,
                                           double counts_per_gauss) {
  const std::array<std::pair<double, double>, 3> max_min = {{{extremes.x_max, extremes.x_min},
                                                             {extremes.y_max, extremes.y_min},
                                                             {extremes.z_max, extremes.z_min}}};
  constexpr std::array<const char*, 3> kAxis = {"x", "y", "z"};

  Eigen::Vector3d offset;
  Eigen::Vector3d half_range;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto [max, min] = max_min[i];
    const std::string axis = kAxis[i];
    if (!std::isfinite(max) || !std::isfinite(min)) {
      return invalid("turntable: " + axis + " reading is not finite");
    }
    if (!(max > min)) {
      return insufficient("turntable: " + axis + "_max (" + format_number(max) + ") is not above " +
                          axis + "_min (" + format_number(min) +
                          "); the axis was not turned through north and south");
    }
    const auto e = static_cast<Eigen::Index>(i);
    offset(e) = 0.5 * (max + min);
    half_range(e) = 0.5 * (max - min);
  }
  if (horizontal_field_nT && !(std::isfinite(*horizontal_field_nT) && *horizontal_field_nT > 0)) {
    return invalid("turntable: horizontal field must be a positive number of nT");
  }
  if (!horizontal_field_nT && !(std::isfinite(counts_per_gauss) && counts_per_gauss > 0)) {
    return invalid("turntable: counts_per_gauss must be positive");
  }

  // All three axes saw the same horizontal field: a half-range far from the others means a
  // reading was taken off north/south or off level.
  Eigen::Index largest = 0;
  Eigen::Index smallest = 0;
  half_range.maxCoeff(&largest);
  half_range.minCoeff(&smallest);
  const double ratio = half_range(largest) / half_range(smallest);
  if (ratio > kMaxTurntableAxisRatio) {
    return insufficient(
        std::string("turntable: ") + kAxis[static_cast<std::size_t>(largest)] + " half-range (" +
        format_number(half_range(largest)) + " counts) is " + format_number(ratio) + " times the " +
        kAxis[static_cast<std::size_t>(smallest)] + " half-range (" +
        format_number(half_range(smallest)) + " counts); a reading was taken wrong");
  }

  // With a known field each half-range maps to it; otherwise y and z are normalised to x and
  // x keeps the nominal gain.
  const Eigen::Vector3d scale =
      horizontal_field_nT
          ? Eigen::Vector3d(half_range.cwiseInverse() * *horizontal_field_nT)
          : Eigen::Vector3d(half_range.cwiseInverse() *
                            (half_range.x() * kNanoteslaPerGauss / counts_per_gauss));
  MagCalibration calibration;
  calibration.offset_counts = offset;
  calibration.matrix = scale.asDiagonal();
  calibration.method = "turntable";
  return calibration;
}

double orientation_coverage(const std::vector<Eigen::Vector3d>& raw_counts,
                            const Eigen::Vector3d& centre_counts) {
  const auto& directions = sector_directions();
  std::array<bool, 26> hit{};
  for (const auto& sample : raw_counts) {
    const Eigen::Vector3d d = sample - centre_counts;
    if (!d.allFinite() || d.squaredNorm() == 0.0) continue;
    std::size_t best = 0;
    double best_dot = -2.0;
    for (std::size_t s = 0; s < directions.size(); ++s) {
      const double dot = directions[s].dot(d);  // d's length is common to all sectors
      if (dot > best_dot) {
        best_dot = dot;
        best = s;
      }
    }
    hit[best] = true;
  }
  return static_cast<double>(std::count(hit.begin(), hit.end(), true)) /
         static_cast<double>(hit.size());
}

Result<EllipsoidFitReport> fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_counts,
                                         const EllipsoidFitOptions& options) {
  for (std::size_t i = 0; i < raw_counts.size(); ++i) {
    if (!is_finite(raw_counts[i])) {
      return invalid("ellipsoid fit: sample " + std::to_string(i) + " is not finite");
    }
  }
  if (options.reference_field_nT &&
      !(std::isfinite(*options.reference_field_nT) && *options.reference_field_nT > 0)) {
    return invalid("ellipsoid fit: reference field must be a positive number of nT");
  }
  if (!options.reference_field_nT &&
      !(std::isfinite(options.counts_per_gauss) && options.counts_per_gauss > 0)) {
    return invalid("ellipsoid fit: counts_per_gauss must be positive");
  }
  const std::size_t needed = std::max(options.min_samples, kMinQuadricSamples);
  if (raw_counts.size() < needed) {
    return insufficient("ellipsoid fit: " + std::to_string(raw_counts.size()) +
                        " samples, at least " + std::to_string(needed) + " needed");
  }

  auto coverage_failure = [&](double coverage, const char* from) {
    return insufficient("ellipsoid fit: samples cover " + format_number(coverage * 100.0) +
                        "% of the 26 orientation sectors (seen from the " + from + "), at least " +
                        format_number(options.min_coverage * 100.0) +
                        "% needed; rotate the tool through more orientations");
  };

  auto quadric = fit_quadric(raw_counts);
  if (!quadric.ok()) {
    // Poor coverage is the usual cause and the more useful thing to tell the operator.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : raw_counts) mean += s;
    mean /= static_cast<double>(raw_counts.size());
    const double coverage = orientation_coverage(raw_counts, mean);
    if (coverage < options.min_coverage) return coverage_failure(coverage, "data mean");
    return quadric.status();
  }
  const Eigen::Vector3d centre = quadric->centre;
  const double coverage = orientation_coverage(raw_counts, centre);
  if (coverage < options.min_coverage) return coverage_failure(coverage, "fitted centre");

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(quadric->shape);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  const Eigen::Matrix3d sqrt_shape =
      eig.eigenvectors() * lambda.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  // Semi-axes are 1/sqrt(lambda); their geometric mean keeps the ellipsoid's volume.
  const double geometric_mean_radius_counts = std::pow(lambda.prod(), -1.0 / 6.0);
  const double field_nT =
      options.reference_field_nT
          ? *options.reference_field_nT
          : geometric_mean_radius_counts * kNanoteslaPerGauss / options.counts_per_gauss;

  EllipsoidFitReport report;
  report.calibration.offset_counts = centre;
  report.calibration.matrix = field_nT * sqrt_shape;
  report.calibration.method = "ellipsoid";
  report.field_nT = field_nT;
  report.coverage = coverage;
  report.sample_count = raw_counts.size();
  double sum_sq = 0.0;
  for (const auto& s : raw_counts) {
    const double r = report.calibration.apply(s).norm() - field_nT;
    sum_sq += r * r;
  }
  report.residual_rms_nT = std::sqrt(sum_sq / static_cast<double>(raw_counts.size()));
  return report;
}

}  // namespace mwd::core
