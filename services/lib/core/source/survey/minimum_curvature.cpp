#include "mwd/core/survey/minimum_curvature.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "mwd/core/angles.hpp"

namespace mwd::core::survey {
namespace {

std::string number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

}  // namespace

double dogleg_rad(double inc1_rad, double azi1_rad, double inc2_rad, double azi2_rad) {
  const double sin_half_di = std::sin(0.5 * (inc2_rad - inc1_rad));
  const double cos_half_di = std::cos(0.5 * (inc2_rad - inc1_rad));
  const double sin_half_si = std::sin(0.5 * (inc2_rad + inc1_rad));
  const double cos_half_si = std::cos(0.5 * (inc2_rad + inc1_rad));
  const double sin_half_da = std::sin(0.5 * (azi2_rad - azi1_rad));
  const double cos_half_da = std::cos(0.5 * (azi2_rad - azi1_rad));
  const double hav = sin_half_di * sin_half_di * cos_half_da * cos_half_da +
                     sin_half_si * sin_half_si * sin_half_da * sin_half_da;
  const double co_hav = cos_half_di * cos_half_di * cos_half_da * cos_half_da +
                        cos_half_si * cos_half_si * sin_half_da * sin_half_da;
  return 2.0 * std::atan2(std::sqrt(hav), std::sqrt(co_hav));
}

double ratio_factor(double dogleg) {
  if (dogleg < kRatioFactorSeriesBelowRad) {
    // tan(x)/x = 1 + x^2/3 + 2x^4/15 + 17x^6/315 with x = b/2; the next term is below 1e-28.
    const double b2 = dogleg * dogleg;
    return 1.0 + b2 / 12.0 + b2 * b2 / 120.0 + 17.0 * b2 * b2 * b2 / 20160.0;
  }
  return 2.0 / dogleg * std::tan(0.5 * dogleg);
}

Result<Displacement> minimum_curvature_step(double course_length, double inc1_deg, double azi1_deg,
                                            double inc2_deg, double azi2_deg) {
  if (!std::isfinite(course_length) || !std::isfinite(inc1_deg) || !std::isfinite(azi1_deg) ||
      !std::isfinite(inc2_deg) || !std::isfinite(azi2_deg)) {
    return Status(StatusCode::kInvalidArgument, "minimum curvature: a value is not finite");
  }
  if (!(course_length > 0.0)) {
    return Status(
        StatusCode::kInvalidArgument,
        "minimum curvature: course length " + number_text(course_length) + " is not positive");
  }
  const double i1 = deg_to_rad(inc1_deg), a1 = deg_to_rad(azi1_deg);
  const double i2 = deg_to_rad(inc2_deg), a2 = deg_to_rad(azi2_deg);
  const double dogleg = dogleg_rad(i1, a1, i2, a2);
  const double dogleg_deg = rad_to_deg(dogleg);
  if (dogleg_deg > kMaxDoglegDeg) {
    return Status(StatusCode::kInvalidArgument,
                  "dogleg of " + number_text(dogleg_deg) +
                      " deg between stations (a U-turn): the plane of the arc is undefined");
  }
  const double scale = 0.5 * course_length * ratio_factor(dogleg);
  Displacement d;
  d.north = scale * (std::sin(i1) * std::cos(a1) + std::sin(i2) * std::cos(a2));
  d.east = scale * (std::sin(i1) * std::sin(a1) + std::sin(i2) * std::sin(a2));
  d.tvd = scale * (std::cos(i1) + std::cos(i2));
  d.dogleg_deg = dogleg_deg;
  return d;
}

}  // namespace mwd::core::survey
