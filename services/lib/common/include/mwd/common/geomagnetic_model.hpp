#pragma once
// Geomagnetic models as NOAA publishes them: the World Magnetic Model's `.COF` text file (a
// header `epoch name release-date`, then one line `n m g h g_dot h_dot` per degree and order,
// ended by a line of 9s). WMM2025 and WMM2020 (deploy/wmm/) are built in; any other file of
// the same format can be read. A WMM model is valid for the five years from its epoch.

#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/geomagnetism.hpp"
#include "mwd/core/status.hpp"

namespace mwd::common {

inline constexpr double kWmmValidityYears = 5.0;

// Parses a `.COF` text; `where` names it in messages. Fails (kParseError) on an unknown header,
// a line that is not six numbers, a degree or order out of range, a coefficient given twice,
// a degree/order missing below the highest one, or no coefficients at all.
core::Result<core::GeomagneticCoefficients> parse_cof(std::string_view text,
                                                      const std::string& where);
// Reads and parses a file: kIoError when it cannot be read, else as parse_cof.
core::Result<core::GeomagneticCoefficients> load_cof_file(const std::string& path);

// The built-in models' names, the default first: "wmm2025", "wmm2020".
const std::vector<std::string>& builtin_geomagnetic_models();
// A built-in model by name (kInvalidArgument naming the known ones otherwise).
core::Result<core::GeomagneticCoefficients> builtin_geomagnetic_model(std::string_view name);

// A date as the tools take it: `YYYY-MM-DD` or a decimal year (`2027.5`). kParseError when it is
// neither, kInvalidArgument for a day that does not exist.
core::Result<double> parse_decimal_year(std::string_view text);

}  // namespace mwd::common
