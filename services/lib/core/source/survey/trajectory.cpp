#include "mwd/core/survey/trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "mwd/core/angles.hpp"
#include "mwd/core/survey/minimum_curvature.hpp"

namespace mwd::core::survey {
namespace {

std::string number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

Status invalid(std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(message));
}

// Inclination [0, 180] and azimuth [0, 360]; `what` names the owner in the message.
Status check_angles(double inc_deg, double azi_deg, const std::string& what) {
  if (!std::isfinite(inc_deg)) return invalid(what + " inclination is not a number");
  if (!std::isfinite(azi_deg)) return invalid(what + " azimuth is not a number");
  if (inc_deg < 0.0 || inc_deg > 180.0) {
    return invalid(what + " inclination " + number_text(inc_deg) + " deg is outside [0, 180]");
  }
  if (azi_deg < 0.0 || azi_deg > 360.0) {
    return invalid(what + " azimuth " + number_text(azi_deg) + " deg is outside [0, 360]");
  }
  return Status::ok_status();
}

double correction_to_true_deg(NorthKind kind, const NorthReference& reference) {
  switch (kind) {
    case NorthKind::kMagnetic:
      return reference.declination_deg;
    case NorthKind::kGrid:
      return reference.convergence_deg;
    case NorthKind::kTrue:
      break;
  }
  return 0.0;
}

}  // namespace

Result<LengthUnit> parse_length_unit(std::string_view text) {
  if (text == "m") return LengthUnit::kMetres;
  if (text == "ft") return LengthUnit::kFeet;
  return invalid("unknown length unit '" + std::string(text) + "' (m or ft)");
}

Result<NorthKind> parse_north_kind(std::string_view text) {
  if (text == "magnetic") return NorthKind::kMagnetic;
  if (text == "true") return NorthKind::kTrue;
  if (text == "grid") return NorthKind::kGrid;
  return invalid("unknown north reference '" + std::string(text) + "' (magnetic, true or grid)");
}

const char* to_string(LengthUnit unit) {
  return unit == LengthUnit::kFeet ? "ft" : "m";
}

const char* to_string(NorthKind kind) {
  switch (kind) {
    case NorthKind::kMagnetic:
      return "magnetic";
    case NorthKind::kGrid:
      return "grid";
    case NorthKind::kTrue:
      break;
  }
  return "true";
}

double default_dls_course_length(LengthUnit unit) {
  return unit == LengthUnit::kFeet ? 100.0 : 30.0;
}

double azimuth_to_true_deg(double azi_deg, NorthKind from, const NorthReference& reference) {
  return wrap_360_deg(azi_deg + correction_to_true_deg(from, reference));
}

double azimuth_from_true_deg(double azi_true_deg, NorthKind to, const NorthReference& reference) {
  return wrap_360_deg(azi_true_deg - correction_to_true_deg(to, reference));
}

Status validate_options(const TrajectoryOptions& options) {
  const NorthReference& north = options.north;
  if (options.dls_course_length &&
      !(std::isfinite(*options.dls_course_length) && *options.dls_course_length > 0.0)) {
    return invalid("DLS course length " + number_text(*options.dls_course_length) +
                   " is not a positive number");
  }
  if (!std::isfinite(options.vs_azimuth_deg) || options.vs_azimuth_deg < 0.0 ||
      options.vs_azimuth_deg > 360.0) {
    return invalid("vertical section azimuth " + number_text(options.vs_azimuth_deg) +
                   " deg is outside [0, 360]");
  }
  if (!std::isfinite(options.origin_north) || !std::isfinite(options.origin_east)) {
    return invalid("section origin is not a number");
  }
  if (!std::isfinite(north.declination_deg) || std::fabs(north.declination_deg) > 180.0) {
    return invalid("declination " + number_text(north.declination_deg) +
                   " deg is outside [-180, 180]");
  }
  if (!std::isfinite(north.convergence_deg) || std::fabs(north.convergence_deg) > 180.0) {
    return invalid("grid convergence " + number_text(north.convergence_deg) +
                   " deg is outside [-180, 180]");
  }
  if (!std::isfinite(north.grid_scale_factor) || !(north.grid_scale_factor > 0.0)) {
    return invalid("grid scale factor " + number_text(north.grid_scale_factor) +
                   " is not a positive number");
  }
  if (north.grid_scale_factor != 1.0 && north.output_north != NorthKind::kGrid) {
    return invalid("a grid scale factor applies to grid coordinates only; output is " +
                   std::string(to_string(north.output_north)) + " north");
  }
  if (options.tie_on) {
    const TieOn& tie = *options.tie_on;
    if (!std::isfinite(tie.md) || !std::isfinite(tie.tvd) || !std::isfinite(tie.north) ||
        !std::isfinite(tie.east)) {
      return invalid("tie-on md, tvd, north or east is not a number");
    }
    if (Status status = check_angles(tie.inc_deg, tie.azi_deg, "tie-on"); !status.ok()) {
      return status;
    }
  }
  return Status::ok_status();
}

TrajectoryBuilder::TrajectoryBuilder(const TrajectoryOptions& options)
    : options_(options),
      course_length_(options.dls_course_length.value_or(default_dls_course_length(options.units))) {
  if (options_.tie_on) {
    const TieOn& tie = *options_.tie_on;
    have_previous_ = true;
    md_ = tie.md;
    inc_deg_ = tie.inc_deg;
    azi_deg_ = azimuth_from_true_deg(
        azimuth_to_true_deg(tie.azi_deg, options_.north.station_north, options_.north),
        options_.north.output_north, options_.north);
    tvd_ = tie.tvd;
  }
}

Result<TrajectoryBuilder> TrajectoryBuilder::create(const TrajectoryOptions& options) {
  if (Status status = validate_options(options); !status.ok()) return status;
  return TrajectoryBuilder(options);
}

Result<TrajectoryPoint> TrajectoryBuilder::add(const Station& station) {
  if (!std::isfinite(station.md)) return invalid("station md is not a number");
  if (Status status = check_angles(station.inc_deg, station.azi_deg, "station"); !status.ok()) {
    return status;
  }
  const NorthReference& north = options_.north;
  const double azi_deg = azimuth_from_true_deg(
      azimuth_to_true_deg(station.azi_deg, north.station_north, north), north.output_north, north);

  double tvd = 0.0, offset_north = 0.0, offset_east = 0.0, dogleg_deg = 0.0, dls = 0.0;
  if (have_previous_) {
    if (!(station.md > md_)) {
      return invalid("station md " + number_text(station.md) + " does not increase (previous " +
                     (accepted_ == 0 ? std::string("tie-on ") : std::string()) + "md " +
                     number_text(md_) + ")");
    }
    const double course = station.md - md_;
    auto step = minimum_curvature_step(course, inc_deg_, azi_deg_, station.inc_deg, azi_deg);
    if (!step.ok()) return step.status();
    tvd = tvd_ + step->tvd;
    offset_north = offset_north_ + step->north;
    offset_east = offset_east_ + step->east;
    dogleg_deg = step->dogleg_deg;
    dls = dogleg_deg / course * course_length_;
  }

  have_previous_ = true;
  ++accepted_;
  md_ = station.md;
  inc_deg_ = station.inc_deg;
  azi_deg_ = azi_deg;
  tvd_ = tvd;
  offset_north_ = offset_north;
  offset_east_ = offset_east;

  const double scale = north.output_north == NorthKind::kGrid ? north.grid_scale_factor : 1.0;
  TrajectoryPoint point;
  point.md = station.md;
  point.inc_deg = station.inc_deg;
  point.azi_deg = azi_deg;
  point.tvd = tvd;
  point.north = (options_.tie_on ? options_.tie_on->north : 0.0) + scale * offset_north;
  point.east = (options_.tie_on ? options_.tie_on->east : 0.0) + scale * offset_east;
  point.dogleg_deg = dogleg_deg;
  point.dls = dls;
  const double rel_north = point.north - options_.origin_north;
  const double rel_east = point.east - options_.origin_east;
  const double vs_azi = deg_to_rad(options_.vs_azimuth_deg);
  point.vs = rel_north * std::cos(vs_azi) + rel_east * std::sin(vs_azi);
  point.closure_distance = std::hypot(rel_north, rel_east);
  if (point.closure_distance > 0.0) {
    point.closure_azimuth_deg = wrap_360_deg(rad_to_deg(std::atan2(rel_east, rel_north)));
  }
  return point;
}

Result<std::vector<TrajectoryPoint>> compute_trajectory(const std::vector<Station>& stations,
                                                        const TrajectoryOptions& options) {
  auto builder = TrajectoryBuilder::create(options);
  if (!builder.ok()) return builder.status();
  std::vector<TrajectoryPoint> points;
  points.reserve(stations.size());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    auto point = builder.value().add(stations[i]);
    if (!point.ok()) {
      return Status(point.status().code(),
                    "station " + std::to_string(i) + ": " + point.status().message());
    }
    points.push_back(*point);
  }
  return points;
}

}  // namespace mwd::core::survey
