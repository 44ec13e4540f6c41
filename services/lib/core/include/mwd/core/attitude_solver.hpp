#pragma once
// Attitude from gravity and magnetic field in the tool frame: inclination, magnetic/true/grid
// azimuth, gravity and magnetic toolface, total field and dip, with QC.
//
// Models (by name):
//  - "exact": the vector model (docs/CONVENTIONS.md); exact for any attitude.
//  - "paper": the 2010 paper: eq. 4 inclination, the best reading of eq. 14 azimuth,
//    eq. 15/16 toolface.
//  - "paper-corrected": eq. 14's structure with the terms its derivation really gives
//    (theta = asin(sin ay / cos ax), tilt term atan2(sin ay, cos I sin ax)): exact.
//  - "eq3": the earlier e-compass model the paper criticises (eq. 3, phi = ax, theta = ay),
//    with eq. 4 inclination and eq. 15/16 toolface.
// The paper models need a dual-axis inclinometer; fed an accelerometer, they use the axis
// elevations asin(-Gx/|G|), asin(-Gy/|G|).
//
// solve() never fails: every problem is a QC flag, and an angle that cannot be trusted or is
// undefined is absent (std::nullopt), never a number.

#include <cstdint>
#include <optional>
#include <string_view>

#include "mwd/core/qc_flags.hpp"
#include "mwd/core/reference_field.hpp"
#include "mwd/core/sensor_reading.hpp"
#include "mwd/core/status.hpp"

namespace mwd::core {

enum class AttitudeModel { kExact, kPaper, kPaperCorrected, kEq3 };
Result<AttitudeModel> parse_attitude_model(std::string_view name);
std::string_view to_string(AttitudeModel model);

// With two inclinometer axes the sign of Gz (inclination above or below 90 deg) is not
// observable. kFromDip picks the sign whose computed dip matches ReferenceField::dip_deg.
enum class Hemisphere { kUpper, kLower, kFromDip };
Result<Hemisphere> parse_hemisphere(std::string_view name);
std::string_view to_string(Hemisphere hemisphere);

enum class ToolfaceKind { kGravity, kMagnetic };
std::string_view to_string(ToolfaceKind kind);

struct SolverConfig {
  AttitudeModel model = AttitudeModel::kExact;
  Hemisphere hemisphere = Hemisphere::kUpper;
  double toolface_switch_deg = 2.0;  // magnetic toolface below this inclination (the paper's)
  ReferenceField reference;
  QcLimits limits;
};

struct AttitudeSolution {
  std::optional<double> inclination_deg;       // [0, 180]
  std::optional<double> azimuth_magnetic_deg;  // [0, 360)
  std::optional<double> azimuth_true_deg;
  std::optional<double> azimuth_grid_deg;
  std::optional<double> gravity_toolface_deg;
  std::optional<double> magnetic_toolface_deg;
  std::optional<double> toolface_deg;  // the one of the two that toolface_kind names
  ToolfaceKind toolface_kind = ToolfaceKind::kGravity;
  std::optional<double> total_gravity_g;
  std::optional<double> total_field_nT;
  std::optional<double> dip_deg;
  std::uint32_t qc = kQcOk;  // QcFlag bits
  AttitudeModel model = AttitudeModel::kExact;
};

// One reading, on its own: the toolface kind is chosen by the plain switch inclination.
AttitudeSolution solve_attitude(const SensorReading& reading, const SolverConfig& config);

// Chooses the toolface kind over a stream, with hysteresis so it does not flap: magnetic
// below the switch inclination, and back to gravity only above switch + hysteresis.
class ToolfaceSelector {
 public:
  explicit ToolfaceSelector(double switch_deg = 2.0, double hysteresis_deg = 0.25)
      : switch_deg_(switch_deg), hysteresis_deg_(hysteresis_deg) {}

  ToolfaceKind select(double inclination_deg);
  // Sets toolface_kind and toolface_deg of a solution from its two toolfaces.
  void apply(AttitudeSolution& solution);

 private:
  double switch_deg_;
  double hysteresis_deg_;
  ToolfaceKind current_ = ToolfaceKind::kGravity;
};

// Sets toolface_deg from toolface_kind (whichever toolface that kind names, if defined).
void select_toolface(AttitudeSolution& solution, ToolfaceKind kind);

}  // namespace mwd::core
