#pragma once
// The main geomagnetic field from a spherical-harmonic model such as NOAA/BGS's World Magnetic
// Model (WMM): Gauss coefficients g, h (nT) of degree and order up to N at an epoch, with their
// secular variation (nT/year), evaluated at a geodetic (WGS-84) position and a decimal year.
// The method is the WMM Technical Report's: geodetic to geocentric spherical coordinates,
// Schmidt semi-normalised associated Legendre functions, the field's spherical components, and
// their rotation back to the geodetic frame (X north, Y east, Z down).

#include <optional>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core {

// A model's coefficients, as a plain struct (a layer above reads them from files). Index of
// degree n, order m: geomagnetic_index(n, m); entries of n = 0 are unused.
struct GeomagneticCoefficients {
  std::string name;  // e.g. "WMM-2025"
  double epoch_year = 0.0;
  // The model is used only at dates in [valid_from_year, valid_until_year].
  double valid_from_year = 0.0;
  double valid_until_year = 0.0;
  int degree = 0;
  std::vector<double> g_nT, h_nT;                            // at the epoch
  std::vector<double> g_dot_nT_per_year, h_dot_nT_per_year;  // secular variation
};

constexpr int geomagnetic_index(int n, int m) {
  return n * (n + 1) / 2 + m;
}
constexpr int geomagnetic_coefficient_count(int degree) {
  return geomagnetic_index(degree, degree) + 1;
}

// A point on or above the WGS-84 ellipsoid: geodetic latitude, longitude east (any value; 240
// is -120), height above the ellipsoid.
struct GeodeticPosition {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_km = 0.0;
};

// The field's elements in the geodetic frame.
struct GeomagneticField {
  double north_nT = 0.0;  // X
  double east_nT = 0.0;   // Y
  double down_nT = 0.0;   // Z
  double horizontal_nT = 0.0;
  double total_nT = 0.0;
  double inclination_deg = 0.0;  // dip, positive down
  double declination_deg = 0.0;  // east positive, in (-180, 180]
  // Grid variation (declination from grid north of the polar stereographic grids), defined as
  // NOAA's software defines it: only at |latitude| >= 55°, GV = D - lon (north), D + lon (south),
  // in (-180, 180].
  std::optional<double> grid_variation_deg;
};

// Checks what evaluation relies on: a degree of 1..kMaxGeomagneticDegree, coefficient vectors
// of the right length, finite values, a non-empty validity window. kInvalidArgument otherwise.
// The Legendre recursion used (unscaled, as NOAA's for low degrees) is accurate to this degree;
// WMM is of degree 12.
inline constexpr int kMaxGeomagneticDegree = 16;
Status validate_geomagnetic_coefficients(const GeomagneticCoefficients& coefficients);

// The field at `position` and `decimal_year`. Fails (kInvalidArgument) on a non-finite input,
// a latitude outside [-90, 90], a height below -10 km or above 1000 km (outside the model's
// intended use from the surface to near space), or a date outside the validity window (named
// in the message). At the geographic poles the east component follows the meridian of the given
// longitude, as NOAA's software computes it.
Result<GeomagneticField> evaluate_geomagnetic_field(const GeomagneticCoefficients& coefficients,
                                                    const GeodeticPosition& position,
                                                    double decimal_year);

// The decimal year of a calendar date as NOAA's software reckons it: year + (day of year - 1)
// / days in the year. Fails (kInvalidArgument) on a date that does not exist.
Result<double> decimal_year_from_date(int year, int month, int day);
// The decimal year of a UTC time in ns since the Unix epoch, at the start of its day (a
// reference field changes by far less than its QC tolerance within a day).
double decimal_year_from_unix_ns(long long unix_ns);

}  // namespace mwd::core
