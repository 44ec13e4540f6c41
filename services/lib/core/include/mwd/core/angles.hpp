#pragma once
// Degree/radian helpers. Every interface of the project speaks degrees; radians stay inside
// the math.

#include <cmath>

namespace mwd::core {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kNanoteslaPerGauss = 1.0e5;

constexpr double deg_to_rad(double deg) {
  return deg * kRadPerDeg;
}
constexpr double rad_to_deg(double rad) {
  return rad * kDegPerRad;
}

// Wraps into [0, 360). -0.0 and values that round up to 360 come back as 0.
inline double wrap_360_deg(double deg) {
  // Fast path for what atan2 and one added offset produce; fmod for the rest.
  if (deg >= 0.0 && deg < 360.0) return deg == 0.0 ? 0.0 : deg;
  if (deg < 0.0 && deg >= -360.0) {
    const double wrapped = deg + 360.0;
    return wrapped >= 360.0 ? 0.0 : wrapped;
  }
  double wrapped = std::fmod(deg, 360.0);
  if (wrapped < 0.0) wrapped += 360.0;
  if (wrapped >= 360.0 || wrapped == 0.0) wrapped = 0.0;
  return wrapped;
}

// Signed smallest difference a - b, in (-180, 180].
inline double angle_difference_deg(double a_deg, double b_deg) {
  double diff = std::fmod(a_deg - b_deg, 360.0);
  if (diff <= -180.0) diff += 360.0;
  if (diff > 180.0) diff -= 360.0;
  return diff;
}

}  // namespace mwd::core
