#pragma once
// Quality-control flags of an attitude solution, a bit set.

#include <cstdint>
#include <string>
#include <string_view>

#include "mwd/core/status.hpp"

namespace mwd::core {

enum QcFlag : std::uint32_t {
  kQcOk = 0,
  // Invalidating: no angle at all is reported.
  kQcNonFinite = 1u << 0,                 // a NaN or infinite input
  kQcInclinometerInconsistent = 1u << 1,  // sin^2(ax) + sin^2(ay) > 1 beyond noise
  kQcInclinometerAlarm = 1u << 2,         // the inclinometer flagged its own reading
  kQcGravityOutOfRange = 1u << 3,         // accelerometer |G| too far from 1 g, or zero
  // Invalidating the magnetic angles only (azimuth, magnetic toolface, dip, total field).
  kQcMagnetometerSaturated = 1u << 4,  // overflow code from the sensor
  kQcFieldMissing = 1u << 5,           // |B| == 0: no magnetometer reading
  // Flags: the angles are reported, but the magnetic ones are suspect.
  kQcTotalFieldOutOfTolerance = 1u << 6,
  kQcDipOutOfTolerance = 1u << 7,
  // Informational: which angles are undefined by geometry.
  kQcAzimuthUndefined = 1u << 8,          // vertical, or no horizontal field
  kQcGravityToolfaceUndefined = 1u << 9,  // vertical: no high side
  kQcMagneticToolfaceUndefined = 1u << 10,
  kQcHemisphereAmbiguous = 1u << 11,  // two-axis inclinometer: dip could not decide I<90 or >90
  // The reference field (a geomagnetic model's) does not exist at the sample's date: the values
  // it would give are absent (no true/grid azimuth when it gives the declination, no field or
  // dip check when it gives those), never replaced by a guess.
  kQcReferenceUnavailable = 1u << 12,
};

inline constexpr std::uint32_t kQcInvalidatingMask =
    kQcNonFinite | kQcInclinometerInconsistent | kQcInclinometerAlarm | kQcGravityOutOfRange;
inline constexpr std::uint32_t kQcMagneticInvalidatingMask =
    kQcMagnetometerSaturated | kQcFieldMissing;

// "ok" or the set flags' names joined by '|', e.g. "dip_out_of_tolerance|azimuth_undefined".
std::string qc_to_string(std::uint32_t flags);
// The inverse of qc_to_string; fails on an unknown name.
Result<std::uint32_t> qc_from_string(std::string_view text);

}  // namespace mwd::core
