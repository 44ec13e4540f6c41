#pragma once
// mwd-survey msa: multi-station analysis over the stations of one run (CSV), the corrected
// azimuth written beside the raw one. Stations come either as vectors (gx,gy,gz in any unit,
// hx,hy,hz in nT, as the tool measured them after calibration) or as attitudes with their
// measured field (inc, azi, toolface, total_field_nt, dip: the log store's form), from which the
// vectors are rebuilt exactly by the core's forward model.

#include <iosfwd>
#include <string>

#include "mwd/core/multi_station.hpp"
#include "mwd/core/survey/trajectory.hpp"

namespace mwd::survey {

struct MsaRequest {
  core::MsaReference reference;
  core::MsaOptions options;
  // The north of the azi column (attitude form) and of the azimuths written; true = magnetic +
  // declination.
  core::survey::NorthKind azimuth_north = core::survey::NorthKind::kMagnetic;
  double declination_deg = 0.0;
};

// Output: the input columns, azi_raw_deg, azi_msa_deg, total_field_msa_nt, dip_msa_deg,
// status ("ok" or "skipped: why"); the estimate on err. Exit status: 0 done, 2 unusable input,
// 3 MSA refused (too few stations, or terms the attitudes cannot separate; nothing written).
int run_msa(const MsaRequest& request, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace mwd::survey
