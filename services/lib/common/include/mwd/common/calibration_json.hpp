#pragma once
// Text form (JSON) of a magnetometer calibration (mwd::core::MagCalibration); parse fails with
// kParseError and says what is wrong:
//   {"format":"mwd-mag-calibration","version":1,"method":"ellipsoid",
//    "offset_counts":[x,y,z],"matrix":[[m00,m01,m02],[m10,m11,m12],[m20,m21,m22]]}  (rows)
// Numbers are written in their shortest round-trip form, so a calibration survives exactly.
// Unknown keys are ignored (a later version may add some).

#include <string>

#include "mwd/core/mag_calibration.hpp"
#include "mwd/core/status.hpp"

namespace mwd::common {

inline constexpr const char* kMagCalibrationFormat = "mwd-mag-calibration";
inline constexpr int kMagCalibrationVersion = 1;
std::string to_json(const core::MagCalibration& calibration);
core::Result<core::MagCalibration> mag_calibration_from_json(const std::string& text);

}  // namespace mwd::common
