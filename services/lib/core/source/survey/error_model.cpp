#include "mwd/core/survey/error_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "mwd/core/angles.hpp"
#include "mwd/core/survey/minimum_curvature.hpp"

namespace mwd::core::survey {
namespace {

constexpr double kDegToRad = kRadPerDeg;
// The long-course-length terms' least curvature per metre, 1 deg/100 ft (the workbooks'
// 0.0328084 deg/m).
constexpr double kXclTortuosityRadPerM = 0.0328084 * kDegToRad;

// What a weighting function sees of one station.
struct StationContext {
  double inc = 0.0;  // rad
  double azi_true = 0.0;
  double azi_magnetic = 0.0;
  double md = 0.0;  // m
  double tvd = 0.0;
  double leg_md = 0.0;  // md from the previous station
  double previous_inc = 0.0;
  double previous_azi_true = 0.0;
  bool previous_vertical = false;
  double dip = 0.0;  // rad
  double total_field_nT = 0.0;
  double gravity_ms2 = 0.0;
};

// A term's effect at one station per unit of its magnitude: either weights on (depth,
// inclination, azimuth), or (the long-course-length terms) an NEV vector for the leg that ends
// here. `vertical_lateral` is the NEV direction per metre of hole used at a vertical station
// instead of singular azimuth weights.
struct Weight {
  Eigen::Vector3d dia = Eigen::Vector3d::Zero();
  bool is_nev = false;
  Eigen::Vector3d nev = Eigen::Vector3d::Zero();
  bool has_vertical_lateral = false;
  Eigen::Vector3d vertical_lateral = Eigen::Vector3d::Zero();
};

using WeightingFunction = std::function<Weight(const StationContext&)>;

Weight dia(double d, double i, double a) {
  Weight w;
  w.dia = Eigen::Vector3d(d, i, a);
  return w;
}

Weight with_vertical(Weight w, double n, double e) {
  w.has_vertical_lateral = true;
  w.vertical_lateral = Eigen::Vector3d(n, e, 0.0);
  return w;
}

// cot I, 0 at a vertical station (where the lateral vector takes over).
double cot(double inc) {
  return std::sin(inc) == 0.0 ? 0.0 : std::cos(inc) / std::sin(inc);
}
double over_sin(double x, double inc) {
  return std::sin(inc) == 0.0 ? 0.0 : x / std::sin(inc);
}

// Course-length factor of the Rev 5 misalignment terms: stations closer than 10 m get more.
double short_leg_factor(const StationContext& s) {
  return s.leg_md > 0.0 ? std::max(1.0, std::sqrt(10.0 / s.leg_md)) : 1.0;
}

// The long-course-length angle of the leg that ends here: the larger of the measured change and
// the model's least tortuosity over the leg.
double xcl_angle(double measured_change_rad, const StationContext& s) {
  return std::max(std::abs(measured_change_rad), kXclTortuosityRadPerM * s.leg_md);
}

const std::map<std::string, WeightingFunction, std::less<>>& weighting_table() {
  static const std::map<std::string, WeightingFunction, std::less<>> table = [] {
    std::map<std::string, WeightingFunction, std::less<>> t;
    const double r2 = std::sqrt(2.0);
    // Depth.
    t["DREF"] = [](const StationContext&) { return dia(1.0, 0.0, 0.0); };
    t["DSF"] = [](const StationContext& s) { return dia(s.md, 0.0, 0.0); };
    t["DST"] = [](const StationContext& s) { return dia(s.md * s.tvd, 0.0, 0.0); };
    // Accelerometers (SPE 67616 Table 1; toolface-independent forms, SPE 63275).
    t["ABXY-TI1"] = [](const StationContext& s) {
      return dia(0.0, -std::cos(s.inc) / s.gravity_ms2,
                 std::tan(s.dip) * std::cos(s.inc) * std::sin(s.azi_magnetic) / s.gravity_ms2);
    };
    t["ABXY-TI2"] = [](const StationContext& s) {
      return with_vertical(
          dia(0.0, 0.0, (cot(s.inc) - std::tan(s.dip) * std::cos(s.azi_magnetic)) / s.gravity_ms2),
          -std::sin(s.azi_true) / s.gravity_ms2, std::cos(s.azi_true) / s.gravity_ms2);
    };
    t["ABZ"] = [](const StationContext& s) {
      return dia(0.0, -std::sin(s.inc) / s.gravity_ms2,
                 std::tan(s.dip) * std::sin(s.inc) * std::sin(s.azi_magnetic) / s.gravity_ms2);
    };
    t["ASXY-TI1"] = [r2](const StationContext& s) {
      const double sc = std::sin(s.inc) * std::cos(s.inc);
      return dia(0.0, sc / r2, -std::tan(s.dip) * sc * std::sin(s.azi_magnetic) / r2);
    };
    t["ASXY-TI2"] = [](const StationContext& s) {
      const double sc = std::sin(s.inc) * std::cos(s.inc);
      return dia(0.0, sc / 2.0, -std::tan(s.dip) * sc * std::sin(s.azi_magnetic) / 2.0);
    };
    t["ASXY-TI3"] = [](const StationContext& s) {
      return dia(
          0.0, 0.0,
          (std::tan(s.dip) * std::sin(s.inc) * std::cos(s.azi_magnetic) - std::cos(s.inc)) / 2.0);
    };
    t["ASZ"] = [](const StationContext& s) {
      const double sc = std::sin(s.inc) * std::cos(s.inc);
      return dia(0.0, -sc, std::tan(s.dip) * sc * std::sin(s.azi_magnetic));
    };
    // Magnetometers.
    t["MBXY-TI1"] = [](const StationContext& s) {
      return dia(
          0.0, 0.0,
          -std::cos(s.inc) * std::sin(s.azi_magnetic) / (s.total_field_nT * std::cos(s.dip)));
    };
    t["MBXY-TI2"] = [](const StationContext& s) {
      return dia(0.0, 0.0, std::cos(s.azi_magnetic) / (s.total_field_nT * std::cos(s.dip)));
    };
    t["MBZ"] = [](const StationContext& s) {
      return dia(
          0.0, 0.0,
          -std::sin(s.inc) * std::sin(s.azi_magnetic) / (s.total_field_nT * std::cos(s.dip)));
    };
    t["MSXY-TI1"] = [r2](const StationContext& s) {
      return dia(
          0.0, 0.0,
          std::sin(s.inc) * std::sin(s.azi_magnetic) *
              (std::tan(s.dip) * std::cos(s.inc) + std::sin(s.inc) * std::cos(s.azi_magnetic)) /
              r2);
    };
    t["MSXY-TI2"] = [](const StationContext& s) {
      const double ci = std::cos(s.inc), cm = std::cos(s.azi_magnetic);
      return dia(0.0, 0.0,
                 std::sin(s.azi_magnetic) *
                     (std::tan(s.dip) * std::sin(s.inc) * ci - ci * ci * cm - cm) / 2.0);
    };
    t["MSXY-TI3"] = [](const StationContext& s) {
      const double ci = std::cos(s.inc), cm = std::cos(s.azi_magnetic);
      const double sm = std::sin(s.azi_magnetic);
      return dia(0.0, 0.0,
                 (ci * cm * cm - ci * sm * sm - std::tan(s.dip) * std::sin(s.inc) * cm) / 2.0);
    };
    t["MSZ"] = [](const StationContext& s) {
      return dia(0.0, 0.0,
                 -(std::sin(s.inc) * std::cos(s.azi_magnetic) + std::tan(s.dip) * std::cos(s.inc)) *
                     std::sin(s.inc) * std::sin(s.azi_magnetic));
    };
    // Declination and the field.
    t["AZ"] = [](const StationContext&) { return dia(0.0, 0.0, 1.0); };
    t["DBH"] = [](const StationContext& s) {
      return dia(0.0, 0.0, 1.0 / (s.total_field_nT * std::cos(s.dip)));
    };
    t["AMIL"] = [](const StationContext& s) {
      return dia(0.0, 0.0,
                 std::sin(s.inc) * std::sin(s.azi_magnetic) / (s.total_field_nT * std::cos(s.dip)));
    };
    // Alignment (SPE 90408 Table 9, alternative 3).
    t["SAG"] = [](const StationContext& s) { return dia(0.0, std::sin(s.inc), 0.0); };
    t["SAGE"] = [](const StationContext& s) {
      return dia(0.0, std::pow(std::sin(s.inc), 0.25), 0.0);
    };
    t["XYM1"] = [](const StationContext& s) { return dia(0.0, std::abs(std::sin(s.inc)), 0.0); };
    t["XYM2"] = [](const StationContext&) { return dia(0.0, 0.0, -1.0); };
    t["XYM3"] = [](const StationContext& s) {
      const double ci = std::abs(std::cos(s.inc));
      return with_vertical(
          dia(0.0, ci * std::cos(s.azi_true), over_sin(-ci * std::sin(s.azi_true), s.inc)), 1.0,
          0.0);
    };
    t["XYM4"] = [](const StationContext& s) {
      const double ci = std::abs(std::cos(s.inc));
      return with_vertical(
          dia(0.0, ci * std::sin(s.azi_true), over_sin(ci * std::cos(s.azi_true), s.inc)), 0.0,
          1.0);
    };
    // Rev 5 misalignment with the short-leg factor (5.04 names XYM3L/XYM4L, 5.10 XYM3E/XYM4E).
    const WeightingFunction xym3e = [](const StationContext& s) {
      const double f = short_leg_factor(s);
      const double ci = std::abs(std::cos(s.inc));
      return with_vertical(dia(0.0, std::abs(std::cos(s.inc) * std::cos(s.azi_true)) * f,
                               over_sin(-ci * std::sin(s.azi_true), s.inc) * f),
                           f, 0.0);
    };
    const WeightingFunction xym4e = [](const StationContext& s) {
      const double f = short_leg_factor(s);
      const double ci = std::abs(std::cos(s.inc));
      return with_vertical(dia(0.0, ci * std::sin(s.azi_true) * f,
                               std::abs(over_sin(ci * std::cos(s.azi_true), s.inc)) * f),
                           0.0, f);
    };
    t["XYM3E"] = xym3e;
    t["XYM3L"] = xym3e;
    t["XYM4E"] = xym4e;
    t["XYM4L"] = xym4e;
    // Long course length: the error of the curvature assumed between stations, per leg.
    t["XCLH"] = [](const StationContext& s) {
      Weight w;
      w.is_nev = true;
      const double a = xcl_angle(s.inc - s.previous_inc, s) * s.leg_md;
      w.nev = a * Eigen::Vector3d(std::cos(s.inc) * std::cos(s.azi_true),
                                  std::cos(s.inc) * std::sin(s.azi_true), -std::sin(s.inc));
      return w;
    };
    t["XCLA"] = [](const StationContext& s) {
      Weight w;
      w.is_nev = true;
      // The lateral change: the azimuth change times sin I, wrapped to (-pi, pi]; none after a
      // vertical station, whose azimuth means nothing.
      double change = 0.0;
      if (!s.previous_vertical) {
        const double d = std::remainder(s.azi_true - s.previous_azi_true, 2.0 * kPi);
        change = std::sin(s.inc) * d;
      }
      const double a = xcl_angle(change, s) * s.leg_md;
      w.nev = a * Eigen::Vector3d(-std::sin(s.azi_true), std::cos(s.azi_true), 0.0);
      return w;
    };
    return t;
  }();
  return table;
}

const WeightingFunction* find_weighting(const ErrorTerm& term) {
  const auto& table = weighting_table();
  const auto it = table.find(term.weighting);
  return it == table.end() ? nullptr : &it->second;
}

bool is_finite(double x) {
  return std::isfinite(x);
}

Status check_inputs(const std::vector<UncertaintyStation>& stations, const UncertaintyField& field,
                    const ErrorModel& model) {
  auto invalid = [](std::string message) {
    return Status(StatusCode::kInvalidArgument, std::move(message));
  };
  if (stations.empty()) return invalid("no survey station");
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const auto& s = stations[i];
    const std::string where = "station " + std::to_string(i) + ": ";
    if (!is_finite(s.md_m) || !is_finite(s.inc_deg) || !is_finite(s.azi_true_deg)) {
      return invalid(where + "a value is not finite");
    }
    if (s.inc_deg < 0.0 || s.inc_deg > 180.0)
      return invalid(where + "inclination outside [0, 180]");
    if (s.azi_true_deg < 0.0 || s.azi_true_deg > 360.0) {
      return invalid(where + "azimuth outside [0, 360]");
    }
    if (i > 0 && !(s.md_m > stations[i - 1].md_m)) return invalid(where + "md does not increase");
  }
  if (!is_finite(field.gravity_ms2) || field.gravity_ms2 <= 0.0) {
    return invalid("gravity must be positive");
  }
  if (!is_finite(field.total_field_nT) || field.total_field_nT <= 0.0) {
    return invalid("total field must be positive");
  }
  if (!is_finite(field.dip_deg) || std::abs(field.dip_deg) >= 90.0) {
    return invalid("dip must be within (-90, 90) deg");
  }
  if (!is_finite(field.declination_deg) || std::abs(field.declination_deg) > 180.0) {
    return invalid("declination must be within [-180, 180] deg");
  }
  for (const auto& term : model.terms) {
    if (find_weighting(term) == nullptr) {
      return invalid("term " + term.code + ": unknown weighting function '" + term.weighting + "'");
    }
    if (!is_finite(term.magnitude)) return invalid("term " + term.code + ": magnitude not finite");
  }
  return {};
}

Eigen::Vector3d tangent(double inc, double azi) {
  return {std::sin(inc) * std::cos(azi), std::sin(inc) * std::sin(azi), std::cos(inc)};
}

// d(position)/d(inclination) and d/d(azimuth) per metre of leg, at a station's direction.
Eigen::Vector3d d_inc(double inc, double azi) {
  return {std::cos(inc) * std::cos(azi), std::cos(inc) * std::sin(azi), -std::sin(inc)};
}
Eigen::Vector3d d_azi(double inc, double azi) {
  return {-std::sin(inc) * std::sin(azi), std::sin(inc) * std::cos(azi), 0.0};
}

Eigen::Matrix3d outer(const Eigen::Vector3d& v) {
  return v * v.transpose();
}

}  // namespace

Result<ErrorPropagation> parse_error_propagation(std::string_view text) {
  if (text == "R") return ErrorPropagation::kRandom;
  if (text == "S") return ErrorPropagation::kSystematic;
  if (text == "W") return ErrorPropagation::kWellByWell;
  if (text == "G") return ErrorPropagation::kGlobal;
  return Status(StatusCode::kInvalidArgument,
                "unknown propagation '" + std::string(text) + "' (R, S, W or G)");
}

bool is_known_weighting(std::string_view name) {
  return weighting_table().count(name) > 0;
}

Result<double> magnitude_in_model_units(double value, std::string_view unit) {
  if (!std::isfinite(value) || value < 0.0) {
    return Status(StatusCode::kInvalidArgument, "magnitude must be finite and not negative");
  }
  if (unit == "deg" || unit == "deg.nT") return value * kDegToRad;
  if (unit == "m" || unit == "-" || unit == "1/m" || unit == "m/s2" || unit == "nT") return value;
  return Status(StatusCode::kInvalidArgument, "unknown magnitude unit '" + std::string(unit) + "'");
}

Result<SurveyUncertainty> survey_uncertainty(const std::vector<UncertaintyStation>& stations,
                                             const UncertaintyField& field, const ErrorModel& model,
                                             const UncertaintyOptions& options) {
  if (Status status = check_inputs(stations, field, model); !status.ok()) return status;
  const std::size_t n = stations.size();
  const double vertical_limit_rad = options.vertical_inc_limit_deg * kDegToRad;

  // TVD by minimum curvature, from the first station.
  std::vector<double> tvd(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const auto& a = stations[k - 1];
    const auto& b = stations[k];
    auto step = minimum_curvature_step(b.md_m - a.md_m, a.inc_deg, a.azi_true_deg, b.inc_deg,
                                       b.azi_true_deg);
    if (!step.ok()) {
      return Status(StatusCode::kInvalidArgument,
                    "station " + std::to_string(k) + ": " + step.status().message());
    }
    tvd[k] = tvd[k - 1] + step->tvd;
  }

  std::vector<StationContext> context(n);
  std::vector<bool> vertical(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& c = context[k];
    c.inc = stations[k].inc_deg * kDegToRad;
    c.azi_true = stations[k].azi_true_deg * kDegToRad;
    c.azi_magnetic = (stations[k].azi_true_deg - field.declination_deg) * kDegToRad;
    c.md = stations[k].md_m;
    c.tvd = tvd[k];
    c.dip = field.dip_deg * kDegToRad;
    c.total_field_nT = field.total_field_nT;
    c.gravity_ms2 = field.gravity_ms2;
    vertical[k] = c.inc < vertical_limit_rad;
    if (k > 0) {
      c.leg_md = c.md - context[k - 1].md;
      c.previous_inc = context[k - 1].inc;
      c.previous_azi_true = context[k - 1].azi_true;
      c.previous_vertical = vertical[k - 1];
    }
  }

  // The legs' derivatives: dr_k/dp_k (this leg) and dr_k+1/dp_k (the next), columns depth,
  // inclination, azimuth.
  std::vector<Eigen::Matrix3d> this_leg(n, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Matrix3d> next_leg(n, Eigen::Matrix3d::Zero());
  // Half the hole a vertical station's lateral error acts over: both legs (e_nev), this one
  // (e_nev*).
  std::vector<double> lateral_both(n, 0.0), lateral_this(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const auto& c = context[k];
    const double first = (k == 1 && model.first_leg_whole) ? 2.0 : 1.0;
    this_leg[k].col(0) =
        0.5 * (tangent(context[k - 1].inc, context[k - 1].azi_true) + tangent(c.inc, c.azi_true));
    this_leg[k].col(1) = 0.5 * first * c.leg_md * d_inc(c.inc, c.azi_true);
    this_leg[k].col(2) = 0.5 * first * c.leg_md * d_azi(c.inc, c.azi_true);
    lateral_this[k] = 0.5 * first * c.leg_md;
    lateral_both[k] = lateral_this[k];
    if (k + 1 < n) {
      const double next_md = context[k + 1].md - c.md;
      next_leg[k].col(0) = -0.5 * (tangent(c.inc, c.azi_true) +
                                   tangent(context[k + 1].inc, context[k + 1].azi_true));
      next_leg[k].col(1) = 0.5 * next_md * d_inc(c.inc, c.azi_true);
      next_leg[k].col(2) = 0.5 * next_md * d_azi(c.inc, c.azi_true);
      lateral_both[k] += 0.5 * next_md;
    }
  }

  SurveyUncertainty result;
  result.total.assign(n, Eigen::Matrix3d::Zero());
  for (const auto& term : model.terms) {
    const WeightingFunction& weigh = *find_weighting(term);
    std::vector<Eigen::Matrix3d> covariance(n, Eigen::Matrix3d::Zero());
    const bool random = term.propagation == ErrorPropagation::kRandom;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();        // systematic: sum of e_nev so far
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();  // random: sum of e_nev e_nev^T
    for (std::size_t k = 1; k < n; ++k) {
      const Weight w = weigh(context[k]);
      Eigen::Vector3d e_nev, e_nev_here;
      if (w.is_nev) {
        e_nev = e_nev_here = term.magnitude * w.nev;
      } else if (vertical[k] && w.has_vertical_lateral) {
        e_nev = term.magnitude * lateral_both[k] * w.vertical_lateral;
        e_nev_here = term.magnitude * lateral_this[k] * w.vertical_lateral;
      } else {
        const Eigen::Vector3d e = term.magnitude * w.dia;
        e_nev_here = this_leg[k] * e;
        e_nev = e_nev_here + next_leg[k] * e;
      }
      if (random) {
        covariance[k] = sum_outer + outer(e_nev_here);
        sum_outer += outer(e_nev);
      } else {
        covariance[k] = outer(sum + e_nev_here);
        sum += e_nev;
      }
      result.total[k] += covariance[k];
    }
    result.term_codes.push_back(term.code);
    result.per_term.push_back(std::move(covariance));
  }
  return result;
}

ErrorEllipse error_ellipse(const Eigen::Matrix3d& nev_covariance, double sigma) {
  ErrorEllipse ellipse;
  Eigen::Matrix2d horizontal = nev_covariance.topLeftCorner<2, 2>();
  horizontal(0, 1) = horizontal(1, 0) = 0.5 * (nev_covariance(0, 1) + nev_covariance(1, 0));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(horizontal);
  const Eigen::Vector2d values = solver.eigenvalues();  // ascending
  const Eigen::Vector2d major = solver.eigenvectors().col(1);
  ellipse.semi_major_m = sigma * std::sqrt(std::max(0.0, values(1)));
  ellipse.semi_minor_m = sigma * std::sqrt(std::max(0.0, values(0)));
  double azimuth = std::atan2(major(1), major(0)) / kDegToRad;
  azimuth = std::fmod(azimuth + 360.0, 180.0);
  ellipse.major_azimuth_deg = azimuth >= 180.0 ? 0.0 : azimuth;
  ellipse.vertical_m = sigma * std::sqrt(std::max(0.0, nev_covariance(2, 2)));
  return ellipse;
}

}  // namespace mwd::core::survey
