#include "mwd/core/attitude_solver.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

// Below this |(Gx, Gy)| / |G| the tool is vertical to double precision: no high side.
constexpr double kVerticalEpsilon = 1e-12;

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

double dip_of(const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
  const double s = g.dot(b) / (g.norm() * b.norm());
  return rad_to_deg(std::asin(std::clamp(s, -1.0, 1.0)));
}

// The paper's frame (X1 = x, Y1 = -y, Z1 = -z, uphole) and its eq. 3 / eq. 14 core:
//   atan2(Hy cos(theta) + Hz sin(theta), Hx cos(phi) + Hy sin(phi) sin(theta)
//                                        - Hz sin(phi) cos(theta))
// In that frame the paper's alpha_x is our elevation of x and its alpha_y (a depression of
// Y1) is our elevation of y; readings of the paper's equations that keep that frame
// reproduce its described behaviour (see docs/CONVENTIONS.md).
double compass_heading_rad(const Eigen::Vector3d& b, double phi_rad, double theta_rad) {
  const double hx = b.x(), hy = -b.y(), hz = -b.z();
  const double sp = std::sin(phi_rad), cp = std::cos(phi_rad);
  const double st = std::sin(theta_rad), ct = std::cos(theta_rad);
  return std::atan2(hy * ct + hz * st, hx * cp + hy * sp * st - hz * sp * ct);
}

struct GravityEstimate {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double alpha_x_rad = 0.0;  // elevations, for the paper's models
  double alpha_y_rad = 0.0;
  bool ok = false;
};

GravityEstimate gravity_from_reading(const SensorReading& reading, const SolverConfig& config,
                                     bool magnetic_ok, std::uint32_t& qc) {
  GravityEstimate est;
  if (reading.inclinometer) {
    const double ax_deg = reading.inclinometer->alpha_x_deg;
    const double ay_deg = reading.inclinometer->alpha_y_deg;
    if (!std::isfinite(ax_deg) || !std::isfinite(ay_deg)) {
      qc |= kQcNonFinite;
      return est;
    }
    if (std::abs(ax_deg) > 90.0 || std::abs(ay_deg) > 90.0) {
      qc |= kQcInclinometerInconsistent;
      return est;
    }
    est.alpha_x_rad = deg_to_rad(ax_deg);
    est.alpha_y_rad = deg_to_rad(ay_deg);
    const double sx = std::sin(est.alpha_x_rad), sy = std::sin(est.alpha_y_rad);
    const double horizontal_sq = sx * sx + sy * sy;
    if (horizontal_sq - 1.0 > config.limits.inclinometer_excess_tolerance) {
      qc |= kQcInclinometerInconsistent;
      return est;
    }
    const double gz = std::sqrt(std::max(0.0, 1.0 - horizontal_sq));
    est.g = {-sx, -sy, gz};
    bool lower = config.hemisphere == Hemisphere::kLower;
    if (config.hemisphere == Hemisphere::kFromDip) {
      if (magnetic_ok && config.reference.dip_deg && gz > 0.0) {
        const Eigen::Vector3d g_lower{-sx, -sy, -gz};
        const double miss_upper =
            std::abs(dip_of(est.g, reading.field_nT) - *config.reference.dip_deg);
        const double miss_lower =
            std::abs(dip_of(g_lower, reading.field_nT) - *config.reference.dip_deg);
        lower = miss_lower < miss_upper;
        // Neither candidate fits, or they are too close to call: the field cannot tell the
        // two apart by more than the dip tolerance.
        if (std::min(miss_upper, miss_lower) > config.limits.dip_tolerance_deg ||
            std::abs(miss_upper - miss_lower) < config.limits.dip_tolerance_deg) {
          qc |= kQcHemisphereAmbiguous;
        }
      } else if (gz > 0.0) {
        qc |= kQcHemisphereAmbiguous;
      }
    }
    if (lower) est.g.z() = -gz;
  } else if (reading.gravity_g) {
    if (!finite(*reading.gravity_g)) {
      qc |= kQcNonFinite;
      return est;
    }
    est.g = *reading.gravity_g;
    const double gt = est.g.norm();
    if (gt == 0.0 || std::abs(gt - 1.0) > config.limits.gravity_tolerance_g) {
      qc |= kQcGravityOutOfRange;
      if (gt == 0.0) return est;
    }
    est.alpha_x_rad = std::asin(std::clamp(-est.g.x() / gt, -1.0, 1.0));
    est.alpha_y_rad = std::asin(std::clamp(-est.g.y() / gt, -1.0, 1.0));
  } else {
    qc |= kQcGravityOutOfRange;  // no gravity sensor in the reading
    return est;
  }
  est.ok = true;
  return est;
}

// Magnetic toolface (GTF + Az) computed from the rotation itself, so it stays well
// conditioned at and near vertical where GTF and Az are not. With N, E the earth's north and
// east unit vectors in the tool frame: MTF = atan2(Nx + Ey, Ny - Ex); both sums carry a
// factor (1 + cos I), so above 90 deg the sum of the two angles is used instead.
// E = (G x B)/|G x B| and N = E x G/|G|; atan2 is scale-free, so both are scaled by
// |G x B|·|G| and no root is taken.
double magnetic_toolface_deg(const Eigen::Vector3d& g, double gt,
                             const Eigen::Vector3d& g_cross_b) {
  const Eigen::Vector3d north = g_cross_b.cross(g);  // N·|G x B|·|G|
  const Eigen::Vector3d east = g_cross_b * gt;       // E·|G x B|·|G|
  return wrap_360_deg(rad_to_deg(std::atan2(north.x() + east.y(), north.y() - east.x())));
}

}  // namespace

Result<AttitudeModel> parse_attitude_model(std::string_view name) {
  if (name == "exact") return AttitudeModel::kExact;
  if (name == "paper") return AttitudeModel::kPaper;
  if (name == "paper-corrected") return AttitudeModel::kPaperCorrected;
  if (name == "eq3") return AttitudeModel::kEq3;
  return Status{StatusCode::kInvalidArgument,
                "unknown model '" + std::string(name) + "' (exact, paper, paper-corrected, eq3)"};
}

std::string_view to_string(AttitudeModel model) {
  switch (model) {
    case AttitudeModel::kExact:
      return "exact";
    case AttitudeModel::kPaper:
      return "paper";
    case AttitudeModel::kPaperCorrected:
      return "paper-corrected";
    case AttitudeModel::kEq3:
      return "eq3";
  }
  return "unknown";
}

Result<Hemisphere> parse_hemisphere(std::string_view name) {
  if (name == "upper") return Hemisphere::kUpper;
  if (name == "lower") return Hemisphere::kLower;
  if (name == "from-dip") return Hemisphere::kFromDip;
  return Status{StatusCode::kInvalidArgument,
                "unknown hemisphere '" + std::string(name) + "' (upper, lower, from-dip)"};
}

std::string_view to_string(Hemisphere hemisphere) {
  switch (hemisphere) {
    case Hemisphere::kUpper:
      return "upper";
    case Hemisphere::kLower:
      return "lower";
    case Hemisphere::kFromDip:
      return "from-dip";
  }
  return "unknown";
}

std::string_view to_string(ToolfaceKind kind) {
  return kind == ToolfaceKind::kMagnetic ? "magnetic" : "gravity";
}

void select_toolface(AttitudeSolution& solution, ToolfaceKind kind) {
  solution.toolface_kind = kind;
  solution.toolface_deg = kind == ToolfaceKind::kMagnetic ? solution.magnetic_toolface_deg
                                                          : solution.gravity_toolface_deg;
}

ToolfaceKind ToolfaceSelector::select(double inclination_deg) {
  if (current_ == ToolfaceKind::kGravity && inclination_deg < switch_deg_) {
    current_ = ToolfaceKind::kMagnetic;
  } else if (current_ == ToolfaceKind::kMagnetic &&
             inclination_deg > switch_deg_ + hysteresis_deg_) {
    current_ = ToolfaceKind::kGravity;
  }
  return current_;
}

void ToolfaceSelector::apply(AttitudeSolution& solution) {
  if (!solution.inclination_deg) return;
  select_toolface(solution, select(*solution.inclination_deg));
}

AttitudeSolution solve_attitude(const SensorReading& reading, const SolverConfig& config) {
  AttitudeSolution s;
  s.model = config.model;
  std::uint32_t qc = kQcOk;

  const Eigen::Vector3d& b = reading.field_nT;
  if (!finite(b)) qc |= kQcNonFinite;
  if (reading.sensor_status & kInclinometerAlarm) qc |= kQcInclinometerAlarm;
  if (reading.sensor_status & kMagnetometerOverflow) qc |= kQcMagnetometerSaturated;
  const double bt = b.norm();
  if (bt == 0.0) qc |= kQcFieldMissing;
  bool magnetic_ok = (qc & (kQcMagneticInvalidatingMask | kQcNonFinite)) == 0;

  const GravityEstimate est = gravity_from_reading(reading, config, magnetic_ok, qc);
  if (!est.ok || (qc & kQcInvalidatingMask) != 0) {
    s.qc = qc;
    return s;
  }
  const Eigen::Vector3d& g = est.g;
  const double gt = g.norm();
  const double g_xy = std::sqrt(g.x() * g.x() + g.y() * g.y());
  const bool vertical = g_xy <= kVerticalEpsilon * gt;
  const double inc_exact_rad = std::atan2(g_xy, g.z());
  s.total_gravity_g = gt;

  // Geometry shared by all models: dip, total field and magnetic toolface come from the
  // vectors, whatever model is chosen for the angles.
  std::optional<double> azimuth_deg;
  const Eigen::Vector3d g_cross_b = g.cross(b);
  if (magnetic_ok) {
    s.total_field_nT = bt;
    s.dip_deg = rad_to_deg(std::asin(std::clamp(g.dot(b) / (gt * bt), -1.0, 1.0)));
    // |B_horizontal| = |G x B| / |G|
    const double horizontal_field = g_cross_b.norm() / gt;
    if (horizontal_field <= config.limits.min_horizontal_field_fraction * bt) magnetic_ok = false;
  }
  const bool azimuth_defined = magnetic_ok && !vertical;

  const double ax = est.alpha_x_rad, ay = est.alpha_y_rad;
  switch (config.model) {
    case AttitudeModel::kExact: {
      s.inclination_deg = rad_to_deg(inc_exact_rad);
      if (!vertical) s.gravity_toolface_deg = wrap_360_deg(rad_to_deg(std::atan2(-g.x(), -g.y())));
      if (azimuth_defined) {
        const double num = (g.x() * b.y() - g.y() * b.x()) * gt;
        const double den = b.z() * g_xy * g_xy - g.z() * (g.x() * b.x() + g.y() * b.y());
        azimuth_deg = wrap_360_deg(rad_to_deg(std::atan2(num, den)));
      }
      break;
    }
    case AttitudeModel::kPaperCorrected: {
      s.inclination_deg = rad_to_deg(inc_exact_rad);
      if (!vertical) s.gravity_toolface_deg = wrap_360_deg(rad_to_deg(std::atan2(-g.x(), -g.y())));
      if (azimuth_defined) {
        const double sx = -g.x() / gt, sy = -g.y() / gt;
        const double cx = std::sqrt(std::max(0.0, 1.0 - sx * sx));
        const double phi = std::asin(sx);
        const double theta = cx > 0.0 ? std::asin(std::clamp(sy / cx, -1.0, 1.0)) : 0.0;
        const double tilt = std::atan2(sy, std::cos(inc_exact_rad) * sx);
        azimuth_deg = wrap_360_deg(rad_to_deg(compass_heading_rad(b, phi, theta) + tilt));
      }
      break;
    }
    case AttitudeModel::kPaper:
    case AttitudeModel::kEq3: {
      // eq. 4: I = sqrt(ax^2 + ay^2), the paper's angles in degrees.
      const double inc_paper_deg = rad_to_deg(std::sqrt(ax * ax + ay * ay));
      s.inclination_deg = g.z() < 0.0 ? 180.0 - inc_paper_deg : inc_paper_deg;
      // eq. 15: gamma = atan(ax / ay), quadrant-resolved.
      if (!vertical) s.gravity_toolface_deg = wrap_360_deg(rad_to_deg(std::atan2(ax, ay)));
      if (azimuth_defined) {
        double beta = compass_heading_rad(b, ax, ay);  // eq. 3 with phi = ax, theta = ay
        if (config.model == AttitudeModel::kPaper) beta += std::atan2(ay, ax);  // eq. 14
        azimuth_deg = wrap_360_deg(rad_to_deg(beta));
      }
      break;
    }
  }

  if (magnetic_ok) {
    if (config.model == AttitudeModel::kPaper || config.model == AttitudeModel::kEq3) {
      // eq. 16: gamma = atan(Hx / Hy), quadrant-resolved.
      if (b.x() != 0.0 || b.y() != 0.0) {
        s.magnetic_toolface_deg = wrap_360_deg(rad_to_deg(std::atan2(b.x(), b.y())));
      }
    } else if (inc_exact_rad <= kPi / 2) {
      s.magnetic_toolface_deg = magnetic_toolface_deg(g, gt, g_cross_b);
    } else if (azimuth_deg && s.gravity_toolface_deg) {
      s.magnetic_toolface_deg = wrap_360_deg(*s.gravity_toolface_deg + *azimuth_deg);
    }
  }

  if (azimuth_deg) {
    s.azimuth_magnetic_deg = azimuth_deg;
    s.azimuth_true_deg = wrap_360_deg(*azimuth_deg + config.reference.declination_deg);
    s.azimuth_grid_deg = wrap_360_deg(*s.azimuth_true_deg - config.reference.grid_convergence_deg);
  } else {
    qc |= kQcAzimuthUndefined;
  }
  if (!s.gravity_toolface_deg) qc |= kQcGravityToolfaceUndefined;
  if (!s.magnetic_toolface_deg) qc |= kQcMagneticToolfaceUndefined;

  if (s.total_field_nT && config.reference.total_field_nT &&
      std::abs(*s.total_field_nT - *config.reference.total_field_nT) >
          config.limits.total_field_tolerance_nT) {
    qc |= kQcTotalFieldOutOfTolerance;
  }
  if (s.dip_deg && config.reference.dip_deg &&
      std::abs(*s.dip_deg - *config.reference.dip_deg) > config.limits.dip_tolerance_deg) {
    qc |= kQcDipOutOfTolerance;
  }

  select_toolface(s, *s.inclination_deg < config.toolface_switch_deg ? ToolfaceKind::kMagnetic
                                                                     : ToolfaceKind::kGravity);
  s.qc = qc;
  return s;
}

}  // namespace mwd::core
