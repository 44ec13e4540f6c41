#include "mwd/core/geomagnetism.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

// WGS-84 and the model's reference sphere (WMM Technical Report, section 1.2).
constexpr double kWgs84SemiMajorAxisKm = 6378.137;
constexpr double kWgs84Flattening = 1.0 / 298.257223563;
constexpr double kWgs84EccentricitySquared = kWgs84Flattening * (2.0 - kWgs84Flattening);
constexpr double kReferenceRadiusKm = 6371.2;
// Below this cos(geocentric latitude) the point is on the pole's axis and Y takes the special
// sum (NOAA's MAG_SummationSpecial); far below any latitude a caller could mean.
constexpr double kPoleCosineLimit = 1e-10;
constexpr double kPolarGridLatitudeDeg = 55.0;
constexpr double kMinHeightKm = -10.0;
constexpr double kMaxHeightKm = 1000.0;

Status invalid(const std::string& message) {
  return {StatusCode::kInvalidArgument, message};
}

struct Spherical {
  double latitude_rad;  // geocentric
  double longitude_rad;
  double radius_km;
};

Spherical geodetic_to_spherical(const GeodeticPosition& position) {
  const double phi = deg_to_rad(position.latitude_deg);
  const double sin_phi = std::sin(phi);
  const double cos_phi = std::cos(phi);
  const double prime_vertical_km =
      kWgs84SemiMajorAxisKm / std::sqrt(1.0 - kWgs84EccentricitySquared * sin_phi * sin_phi);
  const double p = (prime_vertical_km + position.height_km) * cos_phi;
  const double z =
      (prime_vertical_km * (1.0 - kWgs84EccentricitySquared) + position.height_km) * sin_phi;
  const double r = std::hypot(p, z);
  return {std::asin(z / r), deg_to_rad(position.longitude_deg), r};
}

// Schmidt semi-normalised P_n^m(sin phi') and dP_n^m/dphi', by NOAA's recursion (MAG_PcupLow):
// Gauss-normalised functions first, then the Schmidt factors.
void schmidt_legendre(int degree, double sin_phi, double cos_phi, std::vector<double>& p,
                      std::vector<double>& dp) {
  const int count = geomagnetic_coefficient_count(degree);
  p.assign(count, 0.0);
  dp.assign(count, 0.0);
  p[0] = 1.0;
  // dp first holds d/dtheta (theta the colatitude), negated at the end.
  for (int n = 1; n <= degree; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int i = geomagnetic_index(n, m);
      if (n == m) {
        const int i1 = geomagnetic_index(n - 1, m - 1);
        p[i] = cos_phi * p[i1];
        dp[i] = cos_phi * dp[i1] + sin_phi * p[i1];
      } else if (n == 1 || m > n - 2) {
        const int i2 = geomagnetic_index(n - 1, m);
        p[i] = sin_phi * p[i2];
        dp[i] = sin_phi * dp[i2] - cos_phi * p[i2];
      } else {
        const int i1 = geomagnetic_index(n - 2, m);
        const int i2 = geomagnetic_index(n - 1, m);
        const double k = static_cast<double>((n - 1) * (n - 1) - m * m) /
                         static_cast<double>((2 * n - 1) * (2 * n - 3));
        p[i] = sin_phi * p[i2] - k * p[i1];
        dp[i] = sin_phi * dp[i2] - cos_phi * p[i2] - k * dp[i1];
      }
    }
  }
  double norm_n0 = 1.0;
  for (int n = 1; n <= degree; ++n) {
    norm_n0 *= static_cast<double>(2 * n - 1) / static_cast<double>(n);
    double norm = norm_n0;
    for (int m = 0; m <= n; ++m) {
      if (m > 0) {
        norm *= std::sqrt(static_cast<double>((n - m + 1) * (m == 1 ? 2 : 1)) /
                          static_cast<double>(n + m));
      }
      const int i = geomagnetic_index(n, m);
      p[i] *= norm;
      dp[i] = -dp[i] * norm;
    }
  }
}

// Y' on the pole's axis, where Y'/cos(phi') is 0/0: only m = 1 terms contribute, with
// P_n^1/cos(phi') from its own recursion (NOAA's MAG_SummationSpecial).
double east_on_pole_axis(int degree, const std::vector<double>& g, const std::vector<double>& h,
                         const std::vector<double>& radius_power, double sin_phi, double sin_lambda,
                         double cos_lambda) {
  std::vector<double> p_over_cos(degree + 1, 0.0);
  p_over_cos[0] = 1.0;
  double norm_n0 = 1.0;
  double east = 0.0;
  for (int n = 1; n <= degree; ++n) {
    norm_n0 *= static_cast<double>(2 * n - 1) / static_cast<double>(n);
    const double norm_n1 = norm_n0 * std::sqrt(static_cast<double>(2 * n) / (n + 1));
    if (n == 1) {
      p_over_cos[n] = p_over_cos[n - 1];
    } else {
      const double k = static_cast<double>((n - 1) * (n - 1) - 1) /
                       static_cast<double>((2 * n - 1) * (2 * n - 3));
      p_over_cos[n] = sin_phi * p_over_cos[n - 1] - k * p_over_cos[n - 2];
    }
    const int i = geomagnetic_index(n, 1);
    east += radius_power[n] * (g[i] * sin_lambda - h[i] * cos_lambda) * p_over_cos[n] * norm_n1;
  }
  return east;
}

std::string year_text(double year) {
  std::ostringstream out;
  out.precision(10);
  out << year;
  return out.str();
}

}  // namespace

Status validate_geomagnetic_coefficients(const GeomagneticCoefficients& c) {
  if (c.degree < 1 || c.degree > kMaxGeomagneticDegree) {
    return invalid("geomagnetic model degree " + std::to_string(c.degree) + " is not in 1.." +
                   std::to_string(kMaxGeomagneticDegree));
  }
  const auto count = static_cast<std::size_t>(geomagnetic_coefficient_count(c.degree));
  for (const auto* v : {&c.g_nT, &c.h_nT, &c.g_dot_nT_per_year, &c.h_dot_nT_per_year}) {
    if (v->size() != count) {
      return invalid("geomagnetic model of degree " + std::to_string(c.degree) + " needs " +
                     std::to_string(count) + " coefficients per set, has " +
                     std::to_string(v->size()));
    }
    for (double value : *v) {
      if (!std::isfinite(value)) return invalid("geomagnetic model holds a non-finite coefficient");
    }
  }
  if (!std::isfinite(c.epoch_year) || !std::isfinite(c.valid_from_year) ||
      !std::isfinite(c.valid_until_year) || !(c.valid_from_year < c.valid_until_year)) {
    return invalid("geomagnetic model needs a finite epoch and a validity window from < until");
  }
  return {};
}

Result<GeomagneticField> evaluate_geomagnetic_field(const GeomagneticCoefficients& c,
                                                    const GeodeticPosition& position,
                                                    double decimal_year) {
  if (Status s = validate_geomagnetic_coefficients(c); !s.ok()) return s;
  if (!std::isfinite(position.latitude_deg) || std::abs(position.latitude_deg) > 90.0) {
    return invalid("latitude must be in [-90, 90] degrees");
  }
  if (!std::isfinite(position.longitude_deg)) return invalid("longitude must be finite");
  if (!std::isfinite(position.height_km) || position.height_km < kMinHeightKm ||
      position.height_km > kMaxHeightKm) {
    return invalid("height must be in [-10, 1000] km above the WGS-84 ellipsoid");
  }
  if (!std::isfinite(decimal_year)) return invalid("date must be finite");
  if (decimal_year < c.valid_from_year || decimal_year > c.valid_until_year) {
    return invalid("date " + year_text(decimal_year) + " is outside " + c.name +
                   "'s validity window " + year_text(c.valid_from_year) + " to " +
                   year_text(c.valid_until_year));
  }

  const int degree = c.degree;
  const int count = geomagnetic_coefficient_count(degree);
  const double dt_years = decimal_year - c.epoch_year;
  std::vector<double> g(count), h(count);
  for (int i = 0; i < count; ++i) {
    g[i] = c.g_nT[i] + dt_years * c.g_dot_nT_per_year[i];
    h[i] = c.h_nT[i] + dt_years * c.h_dot_nT_per_year[i];
  }

  const Spherical s = geodetic_to_spherical(position);
  const double sin_phi = std::sin(s.latitude_rad);
  const double cos_phi = std::cos(s.latitude_rad);
  std::vector<double> p, dp;
  schmidt_legendre(degree, sin_phi, cos_phi, p, dp);

  std::vector<double> radius_power(degree + 1);  // (a/r)^(n+2)
  const double ratio = kReferenceRadiusKm / s.radius_km;
  radius_power[0] = ratio * ratio;
  for (int n = 1; n <= degree; ++n) radius_power[n] = radius_power[n - 1] * ratio;
  std::vector<double> sin_m(degree + 1), cos_m(degree + 1);
  for (int m = 0; m <= degree; ++m) {
    sin_m[m] = std::sin(m * s.longitude_rad);
    cos_m[m] = std::cos(m * s.longitude_rad);
  }

  // The spherical components (X' north, Y' east, Z' down along the geocentric radius).
  double north = 0.0, east = 0.0, down = 0.0;
  for (int n = 1; n <= degree; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int i = geomagnetic_index(n, m);
      const double cos_term = g[i] * cos_m[m] + h[i] * sin_m[m];
      const double sin_term = g[i] * sin_m[m] - h[i] * cos_m[m];
      down -= radius_power[n] * cos_term * (n + 1) * p[i];
      east += radius_power[n] * sin_term * m * p[i];
      north -= radius_power[n] * cos_term * dp[i];
    }
  }
  if (std::abs(cos_phi) > kPoleCosineLimit) {
    east /= cos_phi;
  } else {
    east = east_on_pole_axis(degree, g, h, radius_power, sin_phi, sin_m[1], cos_m[1]);
  }

  // Back to the geodetic frame: a rotation about the east axis by the latitude difference.
  const double psi = s.latitude_rad - deg_to_rad(position.latitude_deg);
  GeomagneticField field;
  field.north_nT = north * std::cos(psi) - down * std::sin(psi);
  field.east_nT = east;
  field.down_nT = north * std::sin(psi) + down * std::cos(psi);
  field.horizontal_nT = std::hypot(field.north_nT, field.east_nT);
  field.total_nT = std::hypot(field.horizontal_nT, field.down_nT);
  field.inclination_deg = rad_to_deg(std::atan2(field.down_nT, field.horizontal_nT));
  field.declination_deg = rad_to_deg(std::atan2(field.east_nT, field.north_nT));
  if (position.latitude_deg >= kPolarGridLatitudeDeg) {
    field.grid_variation_deg =
        angle_difference_deg(field.declination_deg - position.longitude_deg, 0.0);
  } else if (position.latitude_deg <= -kPolarGridLatitudeDeg) {
    field.grid_variation_deg =
        angle_difference_deg(field.declination_deg + position.longitude_deg, 0.0);
  }
  return field;
}

Result<double> decimal_year_from_date(int year, int month, int day) {
  static constexpr int kDaysBeforeMonth[12] = {0,   31,  59,  90,  120, 151,
                                               181, 212, 243, 273, 304, 334};
  static constexpr int kDaysInMonth[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < 1 || year > 9999 || month < 1 || month > 12 || day < 1) {
    return invalid("no such date");
  }
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days_in_month = kDaysInMonth[month - 1] + (month == 2 && leap ? 1 : 0);
  if (day > days_in_month) return invalid("no such date");
  const int day_of_year = kDaysBeforeMonth[month - 1] + (month > 2 && leap ? 1 : 0) + day;
  return year + (day_of_year - 1) / (leap ? 366.0 : 365.0);
}

double decimal_year_from_unix_ns(long long unix_ns) {
  constexpr long long kNsPerDay = 86'400'000'000'000LL;
  long long days = unix_ns / kNsPerDay;
  if (unix_ns % kNsPerDay < 0) --days;
  // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
  const long long z = days + 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  const int day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  const int year = static_cast<int>(yoe + era * 400 + (month <= 2 ? 1 : 0));
  const auto result = decimal_year_from_date(year, month, day);
  return result.ok() ? *result : std::nan("");
}

}  // namespace mwd::core
