#pragma once
// Shared helpers of the attitude tests: the grid of attitudes they sweep and readings made
// by the independent forward model.

#include <vector>

#include "mwd/core/sensor_simulator.hpp"

namespace mwd::core::test {

// Inclination 0..180 every 5 deg plus the edge cases (vertical, the toolface switch,
// horizontal); azimuth and toolface every 15 deg plus both sides of the 0/360 wrap.
inline std::vector<double> grid_inclinations_deg() {
  std::vector<double> values{0.5, 1.0, 1.9, 2.1, 89.9, 90.1, 179.5};
  for (int inc = 0; inc <= 180; inc += 5) values.push_back(inc);
  return values;
}
inline std::vector<double> grid_circle_deg() {
  std::vector<double> values{0.1, 359.9, 359.99};
  for (int a = 0; a < 360; a += 15) values.push_back(a);
  return values;
}

inline SensorReading inclinometer_reading(const TrueAttitude& attitude, const EarthField& earth) {
  SensorSimulator sim(earth, SensorErrorModel{});
  return sim.sample(attitude).reading();
}

inline SensorReading accelerometer_reading(const TrueAttitude& attitude, const EarthField& earth) {
  const FieldVectors v = forward_model(attitude, earth);
  SensorReading r;
  r.gravity_g = v.gravity_g;
  r.field_nT = v.field_nT;
  return r;
}

}  // namespace mwd::core::test
