#pragma once
// Multi-station analysis (MSA): the drill string's axial magnetic interference estimated from
// the survey stations of one run, after Russell & Roesler (SPE 13476: a magnetised string adds a
// field along the tool axis only) and the least-squares MSA of Nyrnes et al. (SPE 125677).
//
// Model: the magnetometer reads B_m = (Bx + bx, By + by, (1 + s) Bz + bz) of the true field B
// in the tool frame, with an axial bias bz (nT) and axial scale s, and optionally transverse
// biases bx, by. The parameters are those that make every station's corrected field agree best
// with the reference: least squares over the residuals, per station,
//   B_c . g_hat - B_ref sin(dip_ref)     (vertical component, nT)
//   |B_c x g_hat| - B_ref cos(dip_ref)   (horizontal component, nT)
// with B_c = (Bx_m - bx, By_m - by, (Bz_m - bz) / (1 + s)), solved by Gauss-Newton with
// Levenberg-Marquardt damping (Eigen). Their covariance is s^2 (J^T J)^-1 at the solution, s^2
// the residuals' variance per degree of freedom.
//
// Refusal: the terms can be told apart only when the stations' attitudes spread the axial (and
// for bx, by the cross-axial) field. With the Jacobian's columns scaled to unit length, the
// estimate is refused (kInsufficientData, saying why) when any two parameters correlate beyond
// max_correlation (default 0.98: an axial bias and scale from stations of one hole direction,
// where only toolface varies, correlate at 1) or the scaled normal matrix' condition number
// exceeds max_condition (1e6), and when there are fewer than parameters + 2 stations.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core {

struct MsaStation {
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();   // any unit; only its direction is used
  Eigen::Vector3d field_nT = Eigen::Vector3d::Zero();  // as measured (after calibration)
};

struct MsaReference {
  double total_field_nT = 50000.0;
  double dip_deg = 60.0;
};

struct MsaOptions {
  bool estimate_axial_scale = true;
  bool estimate_transverse_bias = false;
  double max_correlation = 0.98;
  double max_condition = 1.0e6;
  int max_iterations = 100;
};

struct MsaCorrection {
  double axial_bias_nT = 0.0;
  double axial_scale = 0.0;  // dimensionless: 0.005 is 0.5 %
  double x_bias_nT = 0.0;
  double y_bias_nT = 0.0;
};

struct MsaResult {
  MsaCorrection correction;
  // 1 sigma of each estimated parameter (0 for one not estimated), same fields as above.
  MsaCorrection sigma;
  std::vector<std::string> parameters;  // the estimated ones: "axial_bias_nT", ...
  Eigen::MatrixXd covariance;           // in that order
  double max_correlation = 0.0;         // the largest |correlation| between two parameters
  double condition_number = 0.0;        // of the scaled normal matrix
  double residual_rms_nT = 0.0;         // at the solution, over both residuals of every station
  int iterations = 0;
};

// Fails with kInvalidArgument on a non-finite or zero vector or a reference that is not
// physical, kInsufficientData on too few stations or terms the stations cannot separate.
Result<MsaResult> multi_station_analysis(const std::vector<MsaStation>& stations,
                                         const MsaReference& reference,
                                         const MsaOptions& options = {});

// The field with the interference taken out.
Eigen::Vector3d msa_corrected_field(const Eigen::Vector3d& field_nT,
                                    const MsaCorrection& correction);

}  // namespace mwd::core
