#pragma once
// What the simulated rig should report: the simulator's true attitude per tool and sequence
// (mwd-acquisition --truth-csv) and the comparisons the rig tests make against it.

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "mwd/common/csv.hpp"

namespace mwd::test {

// One tool through a hold, a ramp, and a ramp below the 2 deg toolface switch, looping: the
// scenario of the rig tests on one host and over several.
inline constexpr const char* kOneTool = R"(  - id: tool-1
    at_end: loop
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: 1}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 1, hold_s: 1}
      - {inclination_deg: 1.0, azimuth_deg: 300, toolface_deg: 50, ramp_s: 1, hold_s: 1}
)";

inline double angle_error_deg(double a, double b) {
  return std::abs(std::remainder(a - b, 360.0));
}

struct Truth {
  double inclination_deg, azimuth_deg, toolface_deg;  // the simulator's gravity toolface
};

// The toolface the rig reports: magnetic (gravity toolface + azimuth) below the 2 deg switch.
// The scenarios here only cross the switch downwards, so hysteresis never holds it above.
inline double reported_toolface_deg(const Truth& t) {
  return t.inclination_deg < 2.0 ? std::fmod(t.toolface_deg + t.azimuth_deg, 360.0)
                                 : t.toolface_deg;
}

// tool -> sequence -> the simulator's true attitude, from mwd-acquisition --truth-csv.
inline std::map<std::string, std::map<std::uint64_t, Truth>> read_truth(const std::string& path) {
  std::map<std::string, std::map<std::uint64_t, Truth>> truth;
  std::ifstream in(path);
  common::CsvReader reader(in);
  const auto header = reader.next();
  if (!header) return truth;
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header->fields.size(); ++i) {
      if (header->fields[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int tool = column("tool"), seq = column("sequence"), inc = column("inclination_deg"),
            az = column("azimuth_magnetic_deg"), tf = column("toolface_deg");
  if (tool < 0 || seq < 0 || inc < 0 || az < 0 || tf < 0) return truth;
  while (auto row = reader.next()) {
    if (!row->status.ok()) continue;
    const auto& cells = row->fields;
    truth[cells[tool]][std::stoull(cells[seq])] = {std::stod(cells[inc]), std::stod(cells[az]),
                                                   std::stod(cells[tf])};
  }
  return truth;
}

// Whether a frame (0.1 deg resolution) shows one of the true attitudes.
template <typename Frame>
bool frame_matches_truth(const Frame& frame, const std::map<std::uint64_t, Truth>& truth) {
  for (const auto& [seq, t] : truth) {
    if (std::abs(frame.inclination_deg - t.inclination_deg) <= 0.0501 &&
        angle_error_deg(frame.azimuth_deg, t.azimuth_deg) <= 0.0501 &&
        angle_error_deg(frame.toolface_deg, reported_toolface_deg(t)) <= 0.0501) {
      return true;
    }
  }
  return false;
}

}  // namespace mwd::test
