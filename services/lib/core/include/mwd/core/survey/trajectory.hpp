#pragma once
// The wellbore trajectory from survey stations by minimum curvature: TVD, north, east, dogleg,
// dogleg severity, vertical section and closure, in metres or feet, with the azimuths taken from
// magnetic, true or grid north and the coordinates given in true or grid (or magnetic) north.
//
// Lengths: every length (measured depth, TVD, north, east, vertical section, closure) is in the
// unit of the measured depths; `units` only chooses the dogleg severity's course length (30 m or
// 100 ft by default) and the names printed. Nothing is converted between metres and feet.
//
// North references (docs/CONVENTIONS.md): true = magnetic + declination (east positive);
// grid = true - convergence. Station azimuths are read in `station_north`; the reported azimuth,
// north, east, vertical section azimuth and closure azimuth are in `output_north`.
//
// Grid scale factor: when output_north is grid, the horizontal offsets computed from the
// stations (the sums of the per-interval north and east displacements, which minimum curvature
// gives in true along-hole lengths) are multiplied by grid_scale_factor before they are added to
// the tie-on's north and east; so north and east are grid coordinates, and the vertical section
// and closure distance computed from them are grid distances too. Measured depth, TVD, dogleg
// and dogleg severity are never scaled. With any other output_north the factor must be 1.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::core::survey {

enum class LengthUnit { kMetres, kFeet };
enum class NorthKind { kMagnetic, kTrue, kGrid };

// "m" | "ft"; "magnetic" | "true" | "grid". Fail with kInvalidArgument naming the text.
Result<LengthUnit> parse_length_unit(std::string_view text);
Result<NorthKind> parse_north_kind(std::string_view text);
const char* to_string(LengthUnit unit);  // "m", "ft"
const char* to_string(NorthKind kind);   // "magnetic", "true", "grid"

// 30 for metres, 100 for feet: dogleg severity is deg per this many units of measured depth.
double default_dls_course_length(LengthUnit unit);

// One survey station as measured. md in the length unit, inclination [0, 180] deg, azimuth
// [0, 360] deg (360 is 0) from station_north. At inclination 0 the azimuth is ignored.
struct Station {
  double md = 0.0;
  double inc_deg = 0.0;
  double azi_deg = 0.0;
};

// A known point the first station is joined to (a sidetrack's kick-off, the last station of a
// previous survey). Its azimuth is from station_north like the stations'; tvd, north and east
// are in the output frame (grid coordinates when output_north is grid: not scaled again).
struct TieOn {
  double md = 0.0;
  double inc_deg = 0.0;
  double azi_deg = 0.0;
  double tvd = 0.0;
  double north = 0.0;
  double east = 0.0;
};

struct NorthReference {
  NorthKind station_north = NorthKind::kTrue;  // what the stations' azimuths are measured from
  NorthKind output_north = NorthKind::kTrue;   // what the results are given in
  double declination_deg = 0.0;                // true = magnetic + declination
  double convergence_deg = 0.0;                // grid = true - convergence
  double grid_scale_factor = 1.0;              // grid distance / true distance; grid output only
};

struct TrajectoryOptions {
  LengthUnit units = LengthUnit::kMetres;
  // Course length of the dogleg severity; default_dls_course_length(units) when unset.
  std::optional<double> dls_course_length;
  double vs_azimuth_deg = 0.0;  // vertical section azimuth, in output_north
  // The point vertical section and closure are measured from (the slot or wellhead), in the
  // output frame.
  double origin_north = 0.0;
  double origin_east = 0.0;
  // Without a tie-on the first station is the origin of TVD, north and east (all 0 there) and
  // has dogleg and dogleg severity 0: positions are relative to it.
  std::optional<TieOn> tie_on;
  NorthReference north;
};

struct TrajectoryPoint {
  double md = 0.0;
  double inc_deg = 0.0;
  double azi_deg = 0.0;  // in output_north, [0, 360)
  double tvd = 0.0;
  double north = 0.0;
  double east = 0.0;
  double dogleg_deg = 0.0;        // over the interval that ends here
  double dls = 0.0;               // dogleg_deg / interval length * dls course length
  double vs = 0.0;                // vertical section: horizontal offset projected on vs_azimuth_deg
  double closure_distance = 0.0;  // horizontal distance from the origin
  // Direction of the closure from the origin, [0, 360); absent at the origin itself.
  std::optional<double> closure_azimuth_deg;
};

// Checks options: finite values, a positive DLS course length, vs azimuth in [0, 360],
// declination and convergence in [-180, 180], a positive grid scale factor that is 1 unless
// output_north is grid, and a tie-on whose values are finite with inclination [0, 180] and
// azimuth [0, 360]. Fails with kInvalidArgument naming the field.
Status validate_options(const TrajectoryOptions& options);

// The streaming form: stations one at a time, as a survey grows. A refused station leaves the
// state as it was, so the next one is joined to the last accepted station (or the tie-on).
class TrajectoryBuilder {
 public:
  // Fails as validate_options does.
  static Result<TrajectoryBuilder> create(const TrajectoryOptions& options);

  // The station's point. Fails with kInvalidArgument, naming the value, when md, inclination or
  // azimuth is not finite, inclination is outside [0, 180] or azimuth outside [0, 360], the md
  // does not increase over the previous accepted station (or the tie-on), or the dogleg from
  // the previous one exceeds kMaxDoglegDeg (a U-turn: the arc's plane is undefined).
  Result<TrajectoryPoint> add(const Station& station);

  std::size_t accepted() const { return accepted_; }
  const TrajectoryOptions& options() const { return options_; }

 private:
  explicit TrajectoryBuilder(const TrajectoryOptions& options);

  TrajectoryOptions options_;
  double course_length_ = 30.0;
  std::size_t accepted_ = 0;
  bool have_previous_ = false;
  // The previous station (or the tie-on): measured values and its position.
  // Azimuth in output_north; offsets from the start (tie-on or first station) in output_north,
  // before the grid scale factor.
  double md_ = 0.0, inc_deg_ = 0.0, azi_deg_ = 0.0;
  double tvd_ = 0.0;
  double offset_north_ = 0.0, offset_east_ = 0.0;
};

// All stations at once: the points, one per station, or the first refusal with the station's
// index (0-based) in its message.
Result<std::vector<TrajectoryPoint>> compute_trajectory(const std::vector<Station>& stations,
                                                        const TrajectoryOptions& options);

// Azimuth conversions between north references (docs/CONVENTIONS.md), results in [0, 360).
double azimuth_to_true_deg(double azi_deg, NorthKind from, const NorthReference& reference);
double azimuth_from_true_deg(double azi_true_deg, NorthKind to, const NorthReference& reference);

}  // namespace mwd::core::survey
