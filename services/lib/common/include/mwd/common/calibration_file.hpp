#pragma once
// Magnetometer calibration files (the JSON text form of mwd::core::MagCalibration).
// Fails with kIoError when the file cannot be read or written, kParseError on bad content.

#include <string>

#include "mwd/core/mag_calibration.hpp"
#include "mwd/core/status.hpp"

namespace mwd::common {

core::Result<core::MagCalibration> load_calibration_file(const std::string& path);
core::Status save_calibration_file(const std::string& path,
                                   const core::MagCalibration& calibration);

}  // namespace mwd::common
