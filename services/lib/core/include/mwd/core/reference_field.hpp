#pragma once
// The site's reference geomagnetic field and the QC limits that compare readings with it.

#include <optional>

namespace mwd::core {

struct ReferenceField {
  std::optional<double> total_field_nT;  // QC on total field only when set
  std::optional<double> dip_deg;         // QC on dip, and hemisphere-from-dip, only when set
  double declination_deg = 0.0;          // east positive: true = magnetic + declination
  double grid_convergence_deg = 0.0;     // grid = true - convergence
};

struct QcLimits {
  double total_field_tolerance_nT = 300.0;
  double dip_tolerance_deg = 0.45;
  // sin^2(ax) + sin^2(ay) may exceed 1 by sensor noise near horizontal; beyond this the two
  // angles describe no physical attitude.
  double inclinometer_excess_tolerance = 0.005;
  // An accelerometer's |G| must be within this of 1 g.
  double gravity_tolerance_g = 0.05;
  // Below this horizontal share of the field (|B_h|/|B|) azimuth is undefined (near a pole).
  double min_horizontal_field_fraction = 0.02;
};

}  // namespace mwd::core
