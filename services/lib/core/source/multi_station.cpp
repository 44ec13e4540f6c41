#include "mwd/core/multi_station.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

enum Parameter { kAxialBias = 0, kAxialScale = 1, kXBias = 2, kYBias = 3 };
const char* const kParameterNames[4] = {"axial_bias_nT", "axial_scale", "x_bias_nT", "y_bias_nT"};

MsaCorrection to_correction(const std::vector<int>& which, const Eigen::VectorXd& x) {
  double values[4] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < which.size(); ++i) values[which[i]] = x(static_cast<int>(i));
  return {values[kAxialBias], values[kAxialScale], values[kXBias], values[kYBias]};
}

// Residuals (2 per station) and their Jacobian for the parameters `which`.
void evaluate(const std::vector<MsaStation>& stations, const MsaReference& reference,
              const std::vector<int>& which, const Eigen::VectorXd& x, Eigen::VectorXd& r,
              Eigen::MatrixXd& jacobian) {
  const MsaCorrection c = to_correction(which, x);
  const double dip = reference.dip_deg * kRadPerDeg;
  const double vertical_ref = reference.total_field_nT * std::sin(dip);
  const double horizontal_ref = reference.total_field_nT * std::cos(dip);
  const auto n = static_cast<int>(stations.size());
  r.resize(2 * n);
  jacobian.resize(2 * n, static_cast<int>(which.size()));
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d u = stations[k].gravity.normalized();
    const Eigen::Vector3d& m = stations[k].field_nT;
    const Eigen::Vector3d b = msa_corrected_field(m, c);
    const double vertical = b.dot(u);
    const double horizontal = std::sqrt(std::max(0.0, b.squaredNorm() - vertical * vertical));
    r(2 * k) = vertical - vertical_ref;
    r(2 * k + 1) = horizontal - horizontal_ref;
    for (std::size_t j = 0; j < which.size(); ++j) {
      Eigen::Vector3d db = Eigen::Vector3d::Zero();  // d(corrected field)/d(parameter)
      switch (which[j]) {
        case kAxialBias:
          db.z() = -1.0 / (1.0 + c.axial_scale);
          break;
        case kAxialScale:
          db.z() = -(m.z() - c.axial_bias_nT) / ((1.0 + c.axial_scale) * (1.0 + c.axial_scale));
          break;
        case kXBias:
          db.x() = -1.0;
          break;
        case kYBias:
          db.y() = -1.0;
          break;
      }
      const double d_vertical = u.dot(db);
      const auto col = static_cast<int>(j);
      jacobian(2 * k, col) = d_vertical;
      jacobian(2 * k + 1, col) =
          horizontal > 0.0 ? (b.dot(db) - vertical * d_vertical) / horizontal : 0.0;
    }
  }
}

}  // namespace

Eigen::Vector3d msa_corrected_field(const Eigen::Vector3d& field_nT,
                                    const MsaCorrection& correction) {
  return {field_nT.x() - correction.x_bias_nT, field_nT.y() - correction.y_bias_nT,
          (field_nT.z() - correction.axial_bias_nT) / (1.0 + correction.axial_scale)};
}

Result<MsaResult> multi_station_analysis(const std::vector<MsaStation>& stations,
                                         const MsaReference& reference, const MsaOptions& options) {
  if (!std::isfinite(reference.total_field_nT) || reference.total_field_nT <= 0.0 ||
      !std::isfinite(reference.dip_deg) || std::abs(reference.dip_deg) >= 90.0) {
    return Status(StatusCode::kInvalidArgument,
                  "reference total field must be > 0 and dip within (-90, 90) deg");
  }
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const auto& s = stations[k];
    if (!s.gravity.allFinite() || !s.field_nT.allFinite() || s.gravity.norm() == 0.0 ||
        s.field_nT.norm() == 0.0) {
      return Status(StatusCode::kInvalidArgument,
                    "station " + std::to_string(k) + ": gravity or field not finite or zero");
    }
  }
  std::vector<int> which{kAxialBias};
  if (options.estimate_axial_scale) which.push_back(kAxialScale);
  if (options.estimate_transverse_bias) {
    which.push_back(kXBias);
    which.push_back(kYBias);
  }
  const std::size_t needed = which.size() + 2;
  if (stations.size() < needed) {
    return Status(StatusCode::kInsufficientData,
                  "MSA needs at least " + std::to_string(needed) + " stations for " +
                      std::to_string(which.size()) + " parameters, got " +
                      std::to_string(stations.size()));
  }

  const auto p = static_cast<int>(which.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd r;
  Eigen::MatrixXd jacobian;
  evaluate(stations, reference, which, x, r, jacobian);
  double cost = r.squaredNorm();
  double lambda = 1.0e-3;
  int iteration = 0;
  for (; iteration < options.max_iterations; ++iteration) {
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    bool improved = false;
    Eigen::VectorXd step;
    while (lambda < 1.0e12) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal().cwiseMax(1e-30);
      step = -damped.ldlt().solve(gradient);
      Eigen::VectorXd r_try;
      Eigen::MatrixXd j_try;
      evaluate(stations, reference, which, x + step, r_try, j_try);
      if (r_try.allFinite() && r_try.squaredNorm() < cost) {
        x += step;
        r = r_try;
        jacobian = j_try;
        cost = r.squaredNorm();
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
    const double scale = x.cwiseAbs().maxCoeff() + 1e-9;
    if (step.cwiseAbs().maxCoeff() < 1e-12 * scale + 1e-15) break;
  }

  // Separability, from the Jacobian with unit-length columns.
  Eigen::MatrixXd scaled = jacobian;
  for (int j = 0; j < p; ++j) {
    const double norm = jacobian.col(j).norm();
    if (norm == 0.0) {
      return Status(StatusCode::kInsufficientData,
                    std::string("the stations do not constrain ") + kParameterNames[which[j]]);
    }
    scaled.col(j) /= norm;
  }
  const Eigen::MatrixXd scaled_normal = scaled.transpose() * scaled;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled_normal);
  const double smallest = eigen.eigenvalues().minCoeff();
  const double condition = smallest > 0.0 ? eigen.eigenvalues().maxCoeff() / smallest : INFINITY;
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  const Eigen::MatrixXd inverse = normal.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  double max_correlation = 0.0;
  std::string worst_pair;
  for (int i = 0; i < p; ++i) {
    for (int j = i + 1; j < p; ++j) {
      const double rho = inverse(i, j) / std::sqrt(inverse(i, i) * inverse(j, j));
      if (!(std::abs(rho) <= max_correlation)) {
        max_correlation = std::isfinite(rho) ? std::abs(rho) : 1.0;
        worst_pair = std::string(kParameterNames[which[i]]) + " and " + kParameterNames[which[j]];
      }
    }
  }
  if (!(condition <= options.max_condition) || max_correlation > options.max_correlation) {
    return Status(
        StatusCode::kInsufficientData,
        "the stations' attitudes do not separate the terms: " +
            (worst_pair.empty() ? std::string("condition number ")
                                : worst_pair + " correlate at " + std::to_string(max_correlation) +
                                      ", condition number ") +
            std::to_string(condition) + " (limits " + std::to_string(options.max_correlation) +
            ", " + std::to_string(options.max_condition) +
            "); survey more toolfaces and hole directions, or estimate fewer terms");
  }

  MsaResult result;
  const auto dof = static_cast<double>(r.size() - p);
  const double variance = cost / dof;
  result.covariance = variance * inverse;
  result.correction = to_correction(which, x);
  Eigen::VectorXd sigma(p);
  for (int j = 0; j < p; ++j) sigma(j) = std::sqrt(result.covariance(j, j));
  result.sigma = to_correction(which, sigma);
  for (int j : which) result.parameters.emplace_back(kParameterNames[j]);
  result.max_correlation = max_correlation;
  result.condition_number = condition;
  result.residual_rms_nT = std::sqrt(cost / static_cast<double>(r.size()));
  result.iterations = iteration;
  return result;
}

}  // namespace mwd::core
