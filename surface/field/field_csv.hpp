#pragma once
// mwd-field's job, apart from its command line: positions and dates in (CSV), the geomagnetic
// field's elements out, one row per input row; a row that cannot be evaluated keeps its cells
// and says why in its status cell.

#include <iosfwd>
#include <vector>

#include "mwd/core/geomagnetism.hpp"

namespace mwd::field {

// The appended columns, the status last.
const std::vector<std::string>& field_output_columns();

// The cells of one evaluated point (the status "ok"), GV empty where it is undefined.
std::vector<std::string> field_cells(const core::GeomagneticField& field);

// Exit status: 0 when the input was usable (bad rows are reported on err and flagged in their
// status cell), 2 when it was not (no header, a required column missing).
int field_csv(std::istream& in, std::ostream& out, std::ostream& err,
              const core::GeomagneticCoefficients& model);

}  // namespace mwd::field
