#pragma once
// Minimum curvature between two survey stations: the hole is taken as the circular arc that
// joins their tangents. Pure functions of angles and lengths; any length unit (the result is in
// the unit of the measured depths). Angles in degrees at the interface.

#include "mwd/core/status.hpp"

namespace mwd::core::survey {

// Doglegs closer to 180 deg than this (a U-turn between two stations) are refused: the plane of
// the arc, and so the direction of the displacement, is undefined at 180 deg and is lost in
// rounding next to it. 1e-4 deg leaves the displacement's direction good to about 1e-10.
inline constexpr double kMaxDoglegDeg = 180.0 - 1.0e-4;

// Ratio factors are taken from a series below this dogleg (rad), where 2/b * tan(b/2) is 0/0.
inline constexpr double kRatioFactorSeriesBelowRad = 1.0e-4;

// The dogleg (total angle change, rad) between two tangents given by inclination and azimuth
// (rad). The haversine form, 2 asin(sqrt(h)) with
//   h = sin^2(dI/2) + sin I1 sin I2 sin^2(dA/2),
// evaluated as 2 atan2(sqrt(h), sqrt(1 - h)) with both h and 1 - h written as sums of squares:
//   h     = sin^2(dI/2) cos^2(dA/2) + sin^2(sI/2) sin^2(dA/2)
//   1 - h = cos^2(dI/2) cos^2(dA/2) + cos^2(sI/2) sin^2(dA/2)        (sI = I1 + I2)
// so that it is accurate at 0 (no 1 - cos) and at 180 deg (no asin of ~1). Azimuths enter only
// through sin^2(dA/2): 359 -> 1 is the same as 1 -> 3. Never fails.
double dogleg_rad(double inc1_rad, double azi1_rad, double inc2_rad, double azi2_rad);

// RF = 2/b * tan(b/2) for a dogleg b in [0, pi): 1 at b = 0, from the series
// 1 + b^2/12 + b^4/120 + 17 b^6/20160 below kRatioFactorSeriesBelowRad. Not finite at b = pi;
// callers refuse doglegs above kMaxDoglegDeg first.
double ratio_factor(double dogleg_rad);

// The displacement along north, east and down (TVD) over one interval.
struct Displacement {
  double north = 0.0;
  double east = 0.0;
  double tvd = 0.0;
  double dogleg_deg = 0.0;
};

// Displacement from station 1 to station 2 over course length course_length (> 0):
//   d = course_length / 2 * (t1 + t2) * RF,  t = (sin I cos A, sin I sin A, cos I).
// Fails with kInvalidArgument when an input is not finite, the course length is not positive,
// or the dogleg exceeds kMaxDoglegDeg. Angles are not range-checked here (see trajectory.hpp).
Result<Displacement> minimum_curvature_step(double course_length, double inc1_deg, double azi1_deg,
                                            double inc2_deg, double azi2_deg);

}  // namespace mwd::core::survey
