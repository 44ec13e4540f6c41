#pragma once
// A survey station: the attitude of a still window's averaged reading, with the spread of
// the angles estimated from the spread of the vectors.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/survey_detector.hpp"

namespace mwd::core {

struct SurveyStation {
  AttitudeSolution attitude;  // of the window's mean gravity and field
  std::int64_t t_first_ns = 0;
  std::int64_t t_last_ns = 0;
  std::size_t sample_count = 0;
  double gravity_spread_g = 0.0;  // the window's, copied
  double field_spread_nT = 0.0;
  // Spread of one reading's angles (not the mean's uncertainty, which is smaller by about
  // sqrt(sample_count) for white noise). Absent when the angle itself is absent.
  // A vector spread s moves a direction by up to s/|V| rad; hence, with G, B the mean vectors,
  // B_h the field's horizontal component, B_v its vertical one and I the inclination:
  //   inclination:   sg/|G|
  //   azimuth:       sqrt((sb/B_h)^2 + (sg/|G|)^2 (1/sin^2 I + (B_v/B_h)^2))
  //                  (field noise in the horizontal plane; a tilt error turns the tool axis'
  //                  horizontal projection by up to tilt/sin I and leaks B_v into it)
  //   toolface:      gravity: sg/(|G| sin I); magnetic: sb/|B_xy| (cross-axial field)
  // all capped at 180 deg.
  std::optional<double> inclination_spread_deg;
  std::optional<double> azimuth_spread_deg;
  std::optional<double> toolface_spread_deg;
};

// Solves the window's mean reading (an accelerometer reading: gravity_g = mean_gravity_g,
// field_nT = mean_field_nT) with solve_attitude. Never fails; problems are QC flags of the
// attitude, as for any reading.
SurveyStation make_survey_station(const StillWindow& window, const SolverConfig& config);

}  // namespace mwd::core
